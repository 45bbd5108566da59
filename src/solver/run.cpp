#include "gransph/solver/run.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>

#include "gransph/core/error.hpp"
#include "gransph/core/thread_governor.hpp"
#include "gransph/io/binary.hpp"
#include "gransph/io/checkpoint_file.hpp"
#include "gransph/io/csv.hpp"
#include "gransph/io/json.hpp"
#include "gransph/io/progress.hpp"
#include "gransph/io/run_dir.hpp"
#include "gransph/io/toml_writer.hpp"
#include "gransph/io/vtk_writer.hpp"
#include "gransph/solver/simulation.hpp"

namespace fs = std::filesystem;

namespace gransph::solver {
namespace {

/// The next time of an output schedule of period `interval` once time t is served: `next`
/// advanced by whole periods until it lies beyond t (1 + slack). A period that would take more
/// than a thousand additions, or that no longer moves `next` in floating point, jumps past t at
/// once: a period far below the step then serves every step, and the schedule never loops
/// without the run advancing (outputs.history_interval = 1e-30 hung at 100% CPU).
double advance_schedule(double next, double interval, double t, double slack) {
  const double past = t * (1.0 + slack);
  if (next > past) return next;
  if ((past - next) / interval > 1000.0 || !(next + interval > next)) return std::nextafter(past, HUGE_VAL);
  while (next <= past) next += interval;
  return next;
}

/// The process's peak resident set size (getrusage), bytes.
long peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;  // Linux reports kilobytes
}

/// setup.toml: what a post-processor (gransph bands) needs to know of the run beyond the frames:
/// the bodies' names, ids, materials and spacings, and the axis of a rotational periodicity.
void write_setup(const fs::path& dir, const io::Case& c, const Simulation& sim) {
  std::ostringstream s;
  s << std::setprecision(17) << "# written by gransph run: the run's bodies and symmetry (SI units)\n"
    << "case = " << io::toml_quote(c.name) << "\n"
    << "case_file = " << io::toml_quote(fs::absolute(c.path).string()) << "\n"
    << "sector_copies = " << c.sector.copies << "   # 1: no rotational periodicity\n"
    << "axis = [" << c.sector.center[0] << ", " << c.sector.center[1] << "]\n";
  if constexpr (dim == 3) s << "dimension = 3\n";
  for (std::size_t k = 0; k < c.bodies.size(); ++k) {
    const auto& b = c.bodies[k];
    const auto& pb = sim.particles().bodies[k];
    s << "\n[[bodies]]\nname = " << io::toml_quote(b.name) << "\nid = " << k
      << "\nmaterial = " << io::toml_quote(b.material)
      << "\nmodel = " << io::toml_quote(c.materials[static_cast<std::size_t>(b.material_index)].model_name())
      << "\ndx = " << b.dx << "\nfirst_particle = " << pb.begin << "\nparticles = " << pb.size() << "\n";
  }
  io::write_atomically((dir / "setup.toml").string(), s.str());
}

// ---- Interruption (SIGINT, SIGTERM): the loop checks the flag after every step. ----

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

/// Installs the handlers for the life of a run and puts the previous ones back.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// Steps between the in-memory copies of the state a failed step falls back to. The copy is
/// serial: every 10 steps it cost the rings 4% of the step at 2 threads (tools/README.md).
constexpr long kSnapshotEvery = 50;

/// One run in one directory: its output streams, its output schedule and its checkpoints.
class Runner {
 public:
  /// inputs: the case's files and their hashes, recorded in every checkpoint.
  Runner(const io::Case& c, const RunOptions& o, fs::path dir, std::vector<io::InputFile> inputs, io::DirLock lock)
      : o_(o),
        dir_(std::move(dir)),
        inputs_(std::move(inputs)),
        lock_(std::move(lock)),
        sim_(c),
        c_(sim_.config()),
        pvd_((dir_ / (c.name + ".pvd")).string()),
        progress_(c.simulation.end_time, c.outputs.progress_interval) {}

  /// A fresh run: the directory emptied, setup.toml, the opening rows and frame.
  void start() {
    io::create_run_dir(dir_, lock_);
    write_setup(dir_, c_, sim_);
    open_streams(false);
    hist_.append(dim == 2 ? "time,step,dt,kinetic,strain,internal,total,boundary_work,momentum_x,momentum_y,"
                            "contact_work,angular_momentum,closest_contact\n"
                          : "time,step,dt,kinetic,strain,internal,total,boundary_work,momentum_x,momentum_y,"
                            "momentum_z,contact_work,angular_momentum_x,angular_momentum_y,angular_momentum_z,"
                            "closest_contact\n");
    for (auto& p : probes_) p.append("time,normal_stress,shear_stress,normal_velocity,shear_velocity\n");
    next_probe_.assign(c_.impedance_faces.size(), 0.0);
    write_history(0.0);
    write_probes();
    write_frame();
    next_frame_ = c_.outputs.vtk_interval > 0 ? c_.outputs.vtk_interval : c_.simulation.end_time;
    next_hist_ = c_.outputs.history_interval;
    next_checkpoint_ = c_.outputs.checkpoint_interval;
  }

  /// Continue from the checkpoint's reader: outputs cut back to what they were when it was
  /// written, frames written after it removed.
  void resume(io::BinaryReader& r) {
    read_run_state(r);
    sim_.restore(r);
    checkpoint_step_ = sim_.steps();
    std::error_code ec;
    check_outputs();
    fs::remove(dir_ / "failure.txt", ec);
    for (const auto& e : fs::directory_iterator(dir_ / "frames")) {
      const std::string name = "frames/" + e.path().filename().string();
      bool kept = false;
      for (const auto& f : pvd_frames_) kept = kept || f.second == name;
      if (!kept) fs::remove(e.path(), ec);
    }
    pvd_.reset(pvd_frames_);
    frames_ = static_cast<int>(pvd_frames_.size());
    fs::resize_file(dir_ / "histories.csv", hist_bytes_);
    for (std::size_t k = 0; k < c_.impedance_faces.size(); ++k) fs::resize_file(probe_path(k), probe_bytes_[k]);
    open_streams(true);
  }

  /// Before a restart touches anything: the files it appends to reach at least where the
  /// checkpoint says and hold a complete row there, and every frame the checkpoint lists exists
  /// (a histories.csv cut short was padded with NUL bytes and the restart exited 0).
  void check_outputs() const {
    const auto refuse = [&](const std::string& why) {
      throw InputError(dir_.string() + ": " + why + "; the run cannot be continued from " +
                       (dir_ / "checkpoint.bin").string() + " (start it again with --force)");
    };
    const auto appended = [&](const fs::path& f, std::uint64_t bytes) {
      std::error_code ec;
      if (!fs::is_regular_file(f, ec)) refuse(f.string() + " is missing");
      const auto have = fs::file_size(f, ec);
      if (ec || have < bytes)
        refuse(f.string() + " holds " + std::to_string(have) + " bytes, its checkpoint says " + std::to_string(bytes) +
               ": it was cut short or edited");
      if (bytes > 0) {
        std::ifstream in(f, std::ios::binary);
        in.seekg(static_cast<std::streamoff>(bytes - 1));
        if (in.get() != '\n')
          refuse(f.string() + " does not end a row at byte " + std::to_string(bytes) + ": it was edited");
      }
    };
    appended(dir_ / "histories.csv", hist_bytes_);
    for (std::size_t k = 0; k < c_.impedance_faces.size(); ++k) appended(probe_path(k), probe_bytes_[k]);
    std::error_code ec;
    if (!fs::is_directory(dir_ / "frames", ec)) refuse((dir_ / "frames").string() + " is missing");
    for (const auto& f : pvd_frames_)
      if (!fs::is_regular_file(dir_ / f.second, ec))
        refuse("frame " + (dir_ / f.second).string() + ", listed at t = " + num(f.first) + " s, is missing");
  }

  /// The run to its end; an output that cannot be written stops it (IoError) with what is kept.
  RunSummary loop() {
    try {
      return advance();
    } catch (const IoError& e) {
      std::ostringstream m;
      m << e.what() << "; the run stopped at step " << sim_.steps() << ". Kept: the frames the .pvd lists and "
        << (checkpoint_step_ >= 0 ? "checkpoint.bin (step " + std::to_string(checkpoint_step_) + ")"
                                  : std::string("no checkpoint"))
        << "; free space and continue with gransph run --restart " << dir_.string();
      throw IoError(m.str());
    }
  }

  RunSummary advance() {
    const SignalGuard signals;
    const auto t_loop = std::chrono::steady_clock::now();
    auto last_checkpoint = t_loop;
    const long steps0 = sim_.steps();
    bool last_frame_written = true;
    double dt = 0.0;
    take_snapshot();
    // A run always has a checkpoint to continue from, however early its output fails.
    if (checkpoint_step_ < 0) write_checkpoint(snapshot_, sim_.steps());
    // The thread count of each step: OpenMP's maximum, or the governor's choice up to it.
    const int max_threads = omp_get_max_threads();
    std::optional<ThreadGovernor> governor;
    if (o_.adaptive_threads && max_threads > 1) governor.emplace(ThreadGovernor::Settings{.max_threads = max_threads});
    struct RestoreThreads {  // the caller's count again, however the loop ends
      int n;
      ~RestoreThreads() { omp_set_num_threads(n); }
    } restore{max_threads};
    std::vector<long> by_threads(static_cast<std::size_t>(max_threads) + 1, 0);
    for (long k = 0; !sim_.finished(); ++k) {
      const int nt = governor ? governor->threads_for(k) : max_threads;
      if (governor) omp_set_num_threads(nt);
      const auto t_step = std::chrono::steady_clock::now();
      try {
        dt = sim_.step();
      } catch (const NumericalError& e) {
        fail(e.what());
      }
      if (governor)
        governor->record(k, std::chrono::duration<double>(std::chrono::steady_clock::now() - t_step).count());
      ++by_threads[static_cast<std::size_t>(nt)];
      last_frame_written = false;
      write_probes();
      const auto& out = c_.outputs;
      if (sim_.time() >= next_hist_ * (1.0 - 1e-12)) {
        write_history(dt);
        next_hist_ += out.history_interval;
        if (out.history_interval > 0) next_hist_ = advance_schedule(next_hist_, out.history_interval, sim_.time(), 0.0);
      }
      if (out.vtk_interval > 0 && sim_.time() >= next_frame_ * (1.0 - 1e-12)) {
        write_frame();
        last_frame_written = true;
        next_frame_ = advance_schedule(next_frame_, out.vtk_interval, sim_.time(), 1e-12);
      }
      progress_.update(sim_.time(), sim_.steps());
      const auto now = std::chrono::steady_clock::now();
      bool due = out.checkpoint_interval > 0 && sim_.time() >= next_checkpoint_ * (1.0 - 1e-12);
      if (due) next_checkpoint_ = advance_schedule(next_checkpoint_, out.checkpoint_interval, sim_.time(), 1e-12);
      due = due || (out.checkpoint_wall_interval > 0 &&
                    std::chrono::duration<double>(now - last_checkpoint).count() >= out.checkpoint_wall_interval);
      const bool stop_here = o_.stop_at_step >= 0 && sim_.steps() >= o_.stop_at_step;
      const bool stop = g_signal != 0 || stop_here;
      // One serialisation serves the snapshot, a due checkpoint and the one a stop writes.
      if (due || stop || sim_.steps() % kSnapshotEvery == 0) {
        take_snapshot();
        if (due || stop) write_checkpoint(snapshot_, sim_.steps());
        if (due) last_checkpoint = now;
      }
      if (stop) {
        progress_.update(sim_.time(), sim_.steps(), true);
        throw Interrupted(g_signal != 0 ? static_cast<int>(g_signal) : 0,
                          "step " + std::to_string(sim_.steps()) + ", t = " + num(sim_.time()) +
                              " s: checkpoint written to " + (dir_ / "checkpoint.bin").string() +
                              "; continue with gransph run --restart " + dir_.string());
      }
    }
    if (!last_frame_written) write_frame();
    write_history(dt);  // the final state (once)
    progress_.update(sim_.time(), sim_.steps(), true);
    take_snapshot();
    write_checkpoint(snapshot_, sim_.steps());  // a finished run's state (its end can be extended)
    const double loop_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_loop).count();
    RunSummary s;
    s.steps = sim_.steps();
    s.particles = sim_.particles().n_real;
    s.rebuilds = sim_.rebuilds();
    s.simulated_time = sim_.time();
    s.step_wall_time = loop_wall;
    s.particle_steps_per_second =
        loop_wall > 0 ? static_cast<double>(s.particles) * static_cast<double>(s.steps - steps0) / loop_wall : 0;
    s.threads = max_threads;
    s.steps_by_threads = by_threads;
    s.frames = frames_;
    return s;
  }

  const Simulation& sim() const { return sim_; }

 private:
  static std::string num(double x) {
    std::ostringstream s;
    s << std::setprecision(6) << x;
    return s.str();
  }
  fs::path probe_path(std::size_t k) const { return dir_ / "probes" / (c_.impedance_faces[k].name + ".csv"); }

  void open_streams(bool append) {
    hist_ = io::AppendFile((dir_ / "histories.csv").string(), !append);
    if (!c_.impedance_faces.empty() && !append) {
      std::error_code ec;
      fs::create_directories(dir_ / "probes", ec);
      if (ec) throw IoError("cannot create " + (dir_ / "probes").string() + ": " + ec.message());
    }
    probes_.clear();
    for (std::size_t k = 0; k < c_.impedance_faces.size(); ++k) probes_.emplace_back(probe_path(k).string(), !append);
  }

  void write_history(double dt) {
    if (sim_.steps() == history_step_) return;
    history_step_ = sim_.steps();
    const auto E = sim_.energies();
    // A vector quantity as one cell per component (the angular momentum is one number in 2D).
    io::CsvRow row(12);
    auto components = [&row](const auto& v) {
      if constexpr (std::is_arithmetic_v<std::decay_t<decltype(v)>>) {
        row.cell(static_cast<double>(v));
      } else {
        for (Index k = 0; k < v.size(); ++k) row.cell(static_cast<double>(v[k]));
      }
    };
    row.cells(sim_.time(), sim_.steps(), dt, E.kinetic, E.strain, E.internal, E.total(), sim_.boundary_work());
    components(E.momentum);
    row.cell(sim_.contact_work());
    components(sim_.angular_momentum());
    row.cell(std::isfinite(sim_.closest_contact()) ? sim_.closest_contact() : -1.0);
    hist_.append(row.str());
  }

  // Probes: one CSV per impedance face, a row every probe_interval (0: every step).
  void write_probes() {
    const auto& faces = c_.impedance_faces;
    for (std::size_t k = 0; k < faces.size(); ++k) {
      if (sim_.time() < next_probe_[k] * (1.0 - 1e-12)) continue;
      const auto r = sim_.face_reading(k);
      probes_[k].append(io::CsvRow(10)
                            .cells(sim_.time(), r.normal_stress, r.shear_stress, r.normal_velocity, r.shear_velocity)
                            .str());
      next_probe_[k] += faces[k].probe_interval;
      if (faces[k].probe_interval > 0)
        next_probe_[k] = advance_schedule(next_probe_[k], faces[k].probe_interval, sim_.time(), 0.0);
    }
  }

  void write_frame() {
    if (!o_.write_frames) return;
    sim_.derive_outputs();
    const double t = sim_.time();
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%06d.vtp", frames_);
    io::write_vtp((dir_ / name).string(), sim_.particles());
    pvd_.add(t, name);
    ++frames_;
  }

  /// The state as checkpoint payload into snapshot_, whose buffer is reused: no allocation and
  /// no hash per snapshot (the hash is the file's, taken when one is written).
  void take_snapshot() {
    io::BinaryWriter& w = snapshot_;
    w.clear();
    io::put_checkpoint_header(w, {inputs_, o_.overrides});
    // The run's own state: output schedule, written frames, file lengths.
    w.put<std::int32_t>(frames_);
    w.put(next_frame_);
    w.put(next_hist_);
    w.put(next_checkpoint_);
    w.put<std::int64_t>(history_step_);
    w.put(next_probe_);
    w.put<std::uint64_t>(pvd_.frames().size());
    for (const auto& [t, f] : pvd_.frames()) {
      w.put(t);
      w.put(f);
    }
    w.put<std::uint64_t>(hist_.size());
    w.put<std::uint64_t>(probes_.size());
    for (auto& p : probes_) w.put<std::uint64_t>(p.size());
    sim_.save(w);
  }

  void read_run_state(io::BinaryReader& r) {
    frames_ = r.get<std::int32_t>("frames");
    next_frame_ = r.get<double>("next_frame");
    next_hist_ = r.get<double>("next_history");
    next_checkpoint_ = r.get<double>("next_checkpoint");
    history_step_ = r.get<std::int64_t>("history_step");
    next_probe_ = r.get_vector<double>("next_probe");
    if (next_probe_.size() != c_.impedance_faces.size()) r.fail("next_probe", "does not match the case's faces");
    const auto n = r.get<std::uint64_t>("pvd frames");
    pvd_frames_.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = r.get<double>("pvd time");
      pvd_frames_.emplace_back(t, r.get_string("pvd frame"));
    }
    hist_bytes_ = r.get<std::uint64_t>("histories bytes");
    const auto np = r.get<std::uint64_t>("probes");
    if (np != c_.impedance_faces.size()) r.fail("probes", "do not match the case's faces");
    probe_bytes_.clear();
    for (std::uint64_t k = 0; k < np; ++k) probe_bytes_.push_back(r.get<std::uint64_t>("probe bytes"));
  }

  /// The checkpoint file, with the state of `step` (for the message of a failed write later).
  void write_checkpoint(const io::BinaryWriter& payload, long step) {
    io::write_durably((dir_ / "checkpoint.bin").string(), io::seal_checkpoint(payload));
    checkpoint_step_ = step;
  }

  /// A step failed: the last good state (at most kSnapshotEvery steps back) becomes the
  /// checkpoint and the series' last frame; failure.txt holds the message; no summary.json.
  [[noreturn]] void fail(const std::string& what) {
    std::string msg = what;
    try {
      write_checkpoint(snapshot_, -1);
      // The run ends here: its own Simulation and schedule go back to the last good state. A
      // frame is written only if none came after that state, and then the frame count read
      // back is the series' own.
      io::CheckpointHeader h;
      io::BinaryReader r = io::open_checkpoint((dir_ / "checkpoint.bin").string(), h);
      read_run_state(r);
      sim_.restore(r);
      checkpoint_step_ = sim_.steps();
      // Its frame joins the series unless a later (good) frame is already there.
      const bool newer = pvd_.frames().empty() || sim_.time() > pvd_.frames().back().first;
      if (newer) write_frame();
      std::ostringstream m;
      m << what << "; the last good state (step " << sim_.steps() << ", t = " << num(sim_.time())
        << " s) is written as " << (o_.write_frames && newer ? "the series' last frame and " : "")
        << (dir_ / "checkpoint.bin").string();
      msg = m.str();
    } catch (const std::exception& e) {
      msg += std::string("; writing the last good state failed too: ") + e.what();
    }
    io::write_atomically((dir_ / "failure.txt").string(), msg + "\n");
    throw NumericalError(msg);
  }

  const RunOptions& o_;
  fs::path dir_;
  std::vector<io::InputFile> inputs_;
  io::DirLock lock_;  ///< held for the life of the run
  Simulation sim_;
  const io::Case& c_;  ///< the Simulation's configuration (the run's one copy of the case)
  io::PvdSeries pvd_;
  io::Progress progress_;
  io::AppendFile hist_;
  std::vector<io::AppendFile> probes_;
  std::vector<double> next_probe_;
  std::vector<std::pair<double, std::string>> pvd_frames_;  ///< read from a checkpoint
  std::uint64_t hist_bytes_ = 0;
  std::vector<std::uint64_t> probe_bytes_;
  int frames_ = 0;
  long history_step_ = -1;  ///< the step of the last history row
  double next_frame_ = 0, next_hist_ = 0, next_checkpoint_ = 0;
  io::BinaryWriter snapshot_;  ///< checkpoint payload of the last good state (unsealed)
  long checkpoint_step_ = -1;  ///< the step checkpoint.bin holds (-1: none written by this process)
};

/// summary.json, written last: its presence marks a finished run.
void write_summary(const fs::path& dir, const io::Case& c, const RunOptions& o, const Simulation& sim,
                   const RunSummary& s) {
  const auto E = sim.energies();
  io::JsonWriter j(12);
  j.begin_object();
  j.line(2).key("case").string(c.name);
  j.line(2).key("case_file").string(fs::absolute(c.path).string());
  j.line(2).key("overrides").begin_array();
  for (const auto& x : o.overrides) j.string(x);
  j.end_array();
  j.line(2).key("version").string(GRANSPH_VERSION);
  j.line(2).key("restarted").boolean(o.restart);
  j.line(2).key("threads").integer(s.threads);
  j.line(2).key("adaptive_threads").boolean(o.adaptive_threads && s.threads > 1);
  j.line(2).key("steps_by_threads").begin_object();
  for (std::size_t k = 1; k < s.steps_by_threads.size(); ++k) j.key(std::to_string(k)).integer(s.steps_by_threads[k]);
  j.end_object();
  j.line(2).key("particles").integer(s.particles);
  j.line(2).key("steps").integer(s.steps);
  j.line(2).key("simulated_time_s").number(s.simulated_time);
  j.line(2).key("wall_time_s").number(s.wall_time);
  j.line(2).key("step_loop_wall_time_s").number(s.step_wall_time);
  j.line(2).key("material_update_wall_time_s").number(sim.material_seconds());
  j.line(2).key("nonlocal_average_wall_time_s").number(sim.nonlocal_seconds());
  j.line(2).key("particle_steps_per_second").number(s.particle_steps_per_second);
  j.line(2).key("neighbor_rebuilds").integer(s.rebuilds);
  j.line(2).key("peak_memory_bytes").integer(peak_memory_bytes());
  j.line(2).key("frames").integer(s.frames);
  j.line(2).key("final_energy_J_per_m").begin_object();
  j.key("kinetic").number(E.kinetic).key("strain").number(E.strain).key("internal").number(E.internal);
  j.key("total").number(E.total()).key("boundary_work").number(sim.boundary_work());
  j.key("contact_work").number(sim.contact_work());
  j.end_object();
  j.line(2)
      .key("closest_contact_over_spacing")
      .number(std::isfinite(sim.closest_contact()) ? sim.closest_contact() : -1.0);
  j.line(2).key("guards_worst").begin_object();
  j.key("speed_over_reference").number(sim.plausibility().speed);
  j.key("specific_energy_over_c_ref_squared")
      .number(std::isfinite(sim.plausibility().energy) ? sim.plausibility().energy : 0.0);
  j.key("energy_balance_error");
  if (sim.energy_balance_closed())
    j.number(sim.plausibility().energy_balance);
  else
    j.null();  // a rigid body in a deformable body's SPH group: not closed, not checked
  j.end_object();
  j.line(0).end_object();
  io::write_atomically((dir / "summary.json").string(), j.str() + "\n");
}

RunSummary finish(Runner& r, const fs::path& dir, const io::Case& c, const RunOptions& o,
                  std::chrono::steady_clock::time_point t_start) {
  RunSummary s = r.loop();
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_summary(dir, c, o, r.sim(), s);
  return s;
}

}  // namespace

std::vector<std::string> interval_warnings(const io::Case& c, double dt) {
  std::vector<std::pair<std::string, double>> intervals = {
      {"outputs.history_interval", c.outputs.history_interval},
      {"outputs.vtk_interval", c.outputs.vtk_interval},
      {"outputs.checkpoint_interval", c.outputs.checkpoint_interval}};
  for (const auto& f : c.impedance_faces)
    intervals.push_back({"impedance_faces." + f.name + ".probe_interval", f.probe_interval});
  std::vector<std::string> out;
  for (const auto& [key, v] : intervals)
    if (v > 0 && v < dt) {
      std::ostringstream m;
      m << c.path << ": key '" << key << "' = " << v << " s is below the step (" << dt << " s): served every step";
      out.push_back(m.str());
    }
  return out;
}

RunSummary run_case(const io::Case& c, const RunOptions& o) {
  const fs::path dir = o.out_dir.empty() ? fs::path("output") / c.name : fs::path(o.out_dir);
  // An existing directory is locked before it is judged (a run still writing it refuses this
  // one, --force or not); a new one when it is made (Runner::start).
  io::DirLock lock;
  std::error_code ec;
  if (fs::is_directory(dir, ec) && ::access(dir.c_str(), W_OK) == 0) lock = io::DirLock(dir);
  io::check_run_dir(dir, o.force);
  const auto t_start = std::chrono::steady_clock::now();
  // The case's particles, bodies, surfaces and loads are built before anything is written: a
  // case that cannot be set up leaves no directory behind.
  Runner r(c, o, dir, io::hash_inputs(c.inputs), std::move(lock));
  for (const auto& w : interval_warnings(c, r.sim().next_dt()))
    std::fprintf(stderr, "gransph: warning: %s\n", w.c_str());
  r.start();
  return finish(r, dir, c, o, t_start);
}

RunSummary restart_run(const std::string& run_dir, RunOptions o) {
  const fs::path dir(run_dir);
  const auto t_start = std::chrono::steady_clock::now();
  const std::string ck = (dir / "checkpoint.bin").string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(run_dir + ": not a run directory");
  io::DirLock lock(dir);  // before anything is read: the run may still be writing it
  if (!fs::exists(ck)) throw InputError(run_dir + ": no checkpoint.bin to restart from");
  if (fs::exists(dir / "summary.json"))
    throw InputError(run_dir + ": the run finished (summary.json); nothing to restart");
  io::CheckpointHeader h;
  io::BinaryReader reader = io::open_checkpoint(ck, h);
  // Every file the case read, by the absolute path it had (a restart from another directory
  // finds them), unchanged (a review found a run that went on with an edited material file:
  // 1,288 steps where the case takes 1,218).
  for (std::size_t k = 0; k < h.inputs.size(); ++k) {
    const auto& f = h.inputs[k];
    const std::string what = k == 0 ? "its case file " : "the case's material file ";
    if (!fs::is_regular_file(f.path, ec)) throw InputError(ck + ": " + what + f.path + " no longer exists");
    if (io::file_hash(f.path) != f.hash)
      throw InputError(ck + ": " + what + f.path + " changed since the checkpoint; a restart needs the same inputs");
  }
  const io::Case c = io::read_case(h.inputs[0].path, h.overrides);
  o.overrides = h.overrides;
  o.restart = true;
  // The inputs just checked are the case's (read_case lists the same files): not hashed again.
  Runner r(c, o, dir, std::move(h.inputs), std::move(lock));
  r.resume(reader);
  return finish(r, dir, c, o, t_start);
}

}  // namespace gransph::solver
