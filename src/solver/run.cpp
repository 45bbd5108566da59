#include "gransph/solver/run.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "gransph/core/error.hpp"
#include "gransph/io/vtk_writer.hpp"
#include "gransph/solver/simulation.hpp"

namespace fs = std::filesystem;

namespace gransph::solver {
namespace {

void prepare_dir(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir)) throw InputError("output path " + dir.string() + " exists and is not a directory");
    if (!fs::is_empty(dir)) {
      if (!force)
        throw InputError("output directory " + dir.string() +
                         " holds a previous run; choose another --out or pass --force to replace it");
      fs::remove_all(dir, ec);
      if (ec) throw InputError("cannot clear output directory " + dir.string() + ": " + ec.message());
    }
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw InputError("cannot create output directory " + dir.string() + ": " + ec.message());
  const fs::path probe = dir / ".write_test";
  std::ofstream f(probe);
  if (!f) throw InputError("output directory " + dir.string() + " is not writable");
  f.close();
  fs::remove(probe, ec);
}

/// The process's peak resident set size (getrusage), bytes.
long peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;  // Linux reports kilobytes
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o;
}

class Progress {
 public:
  Progress(double end_time, double interval) : end_(end_time), interval_(interval),
    tty_(isatty(STDERR_FILENO) != 0), start_(clock::now()), last_(start_) {}
  void update(double t, long step, bool final = false) {
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.25 : interval_)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double frac = std::min(1.0, t / end_);
    const double rate = wall > 0 ? static_cast<double>(step) / wall : 0.0;
    const double eta = frac > 0 ? wall * (1.0 - frac) / frac : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "[%5.1f%%] t = %.4e s  step %ld  %.0f steps/s  ETA %.0f s", 100.0 * frac, t,
                  step, rate, eta);
    if (tty_) std::fprintf(stderr, "\r%s   %s", line, final ? "\n" : "");
    else std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }
 private:
  using clock = std::chrono::steady_clock;
  double end_, interval_;
  bool tty_;
  clock::time_point start_, last_;
};

/// setup.toml: what a post-processor (gransph bands) needs to know of the run beyond the frames:
/// the bodies' names, ids, materials and spacings, and the axis of a rotational periodicity.
void write_setup(const fs::path& dir, const io::Case& c, const Simulation& sim) {
  std::ostringstream s;
  s << std::setprecision(17) << "# written by gransph run: the run's bodies and symmetry (SI units)\n"
    << "case = \"" << json_escape(c.name) << "\"\n"
    << "case_file = \"" << json_escape(fs::absolute(c.path).string()) << "\"\n"
    << "sector_copies = " << c.sector.copies << "   # 1: no rotational periodicity\n"
    << "axis = [" << c.sector.center[0] << ", " << c.sector.center[1] << "]\n";
  for (std::size_t k = 0; k < c.bodies.size(); ++k) {
    const auto& b = c.bodies[k];
    const auto& pb = sim.particles().bodies[k];
    s << "\n[[bodies]]\nname = \"" << json_escape(b.name) << "\"\nid = " << k << "\nmaterial = \""
      << json_escape(b.material) << "\"\nmodel = \"" << c.materials[static_cast<std::size_t>(b.material_index)].model_name()
      << "\"\ndx = " << b.dx << "\nfirst_particle = " << pb.begin << "\nparticles = " << pb.size() << "\n";
  }
  io::write_atomically((dir / "setup.toml").string(), s.str());
}

}  // namespace

RunSummary run_case(const io::Case& c, const RunOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const fs::path dir = o.out_dir.empty() ? fs::path("output") / c.name : fs::path(o.out_dir);
  prepare_dir(dir, o.force);

  const auto t_start = std::chrono::steady_clock::now();
  Simulation sim(c);
  const auto& out = c.outputs;
  write_setup(dir, c, sim);

  std::ofstream hist(dir / "histories.csv");
  hist << "time,step,dt,kinetic,strain,internal,total,boundary_work,momentum_x,momentum_y,contact_work,"
          "angular_momentum,closest_contact\n" << std::setprecision(12);
  long history_step = -1;  // the step of the last row written
  auto write_history = [&](double dt) {
    if (sim.steps() == history_step) return;
    history_step = sim.steps();
    const auto E = sim.energies();
    hist << sim.time() << ',' << sim.steps() << ',' << dt << ',' << E.kinetic << ',' << E.strain << ','
         << E.internal << ',' << E.total() << ',' << sim.boundary_work() << ',' << E.momentum[0] << ','
         << E.momentum[1] << ',' << sim.contact_work() << ',' << sim.angular_momentum() << ','
         << (std::isfinite(sim.closest_contact()) ? sim.closest_contact() : -1.0) << '\n';
    hist.flush();
  };

  // Probes: one CSV per impedance face, a row every probe_interval (0: every step).
  const auto& faces = c.impedance_faces;
  std::vector<std::ofstream> probes;
  std::vector<double> next_probe(faces.size(), 0.0);
  if (!faces.empty()) fs::create_directories(dir / "probes");
  for (const auto& f : faces) {
    probes.emplace_back(dir / "probes" / (f.name + ".csv"));
    probes.back() << "time,normal_stress,shear_stress,normal_velocity,shear_velocity\n" << std::setprecision(10);
  }
  auto write_probes = [&]() {
    for (std::size_t k = 0; k < faces.size(); ++k) {
      if (sim.time() < next_probe[k] * (1.0 - 1e-12)) continue;
      const auto r = sim.face_reading(k);
      probes[k] << sim.time() << ',' << r.normal_stress << ',' << r.shear_stress << ',' << r.normal_velocity << ','
                << r.shear_velocity << '\n';
      next_probe[k] += faces[k].probe_interval;
      while (faces[k].probe_interval > 0 && next_probe[k] <= sim.time()) next_probe[k] += faces[k].probe_interval;
    }
  };

  io::PvdSeries pvd((dir / (c.name + ".pvd")).string());
  int frames = 0;
  auto write_frame = [&]() {
    if (!o.write_frames) return;
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%06d.vtp", frames);
    io::write_vtp((dir / name).string(), sim.particles());
    pvd.add(sim.time(), name);
    ++frames;
  };

  write_history(0.0);
  write_probes();
  write_frame();
  double next_frame = out.vtk_interval > 0 ? out.vtk_interval : c.simulation.end_time;
  double next_hist = out.history_interval;
  Progress progress(c.simulation.end_time, out.progress_interval);
  const auto t_loop = std::chrono::steady_clock::now();
  const double end = c.simulation.end_time;
  bool last_frame_written = true;
  double dt = 0.0;
  while (sim.time() < end * (1.0 - 1e-12) &&
         (c.simulation.max_steps < 0 || sim.steps() < c.simulation.max_steps)) {
    dt = sim.step();
    last_frame_written = false;
    write_probes();
    if (sim.time() >= next_hist * (1.0 - 1e-12)) {
      write_history(dt);
      next_hist += out.history_interval;
      while (out.history_interval > 0 && next_hist <= sim.time()) next_hist += out.history_interval;
    }
    if (out.vtk_interval > 0 && sim.time() >= next_frame * (1.0 - 1e-12)) {
      write_frame();
      last_frame_written = true;
      while (next_frame <= sim.time() * (1.0 + 1e-12)) next_frame += out.vtk_interval;
    }
    progress.update(sim.time(), sim.steps());
  }
  if (!last_frame_written) write_frame();
  write_history(dt);  // the final state (once)
  progress.update(sim.time(), sim.steps(), true);
  const auto t_end = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(t_end - t_start).count();
  const double loop_wall = std::chrono::duration<double>(t_end - t_loop).count();

  RunSummary s;
  s.steps = sim.steps();
  s.particles = sim.particles().n_real;
  s.rebuilds = sim.rebuilds();
  s.simulated_time = sim.time();
  s.wall_time = wall;
  s.step_wall_time = loop_wall;
  s.particle_steps_per_second =
      loop_wall > 0 ? static_cast<double>(s.particles) * static_cast<double>(s.steps) / loop_wall : 0;
  s.threads = omp_get_max_threads();
  s.frames = frames;

  const auto E = sim.energies();
  std::ostringstream j;
  j << std::setprecision(12) << "{\n"
    << "  \"case\": \"" << json_escape(c.name) << "\",\n"
    << "  \"case_file\": \"" << json_escape(c.path) << "\",\n"
    << "  \"overrides\": [";
  for (std::size_t k = 0; k < o.overrides.size(); ++k)
    j << (k ? ", " : "") << '"' << json_escape(o.overrides[k]) << '"';
  j << "],\n"
    << "  \"version\": \"" << GRANSPH_VERSION << "\",\n"
    << "  \"threads\": " << s.threads << ",\n"
    << "  \"particles\": " << s.particles << ",\n"
    << "  \"steps\": " << s.steps << ",\n"
    << "  \"simulated_time_s\": " << s.simulated_time << ",\n"
    << "  \"wall_time_s\": " << s.wall_time << ",\n"
    << "  \"step_loop_wall_time_s\": " << s.step_wall_time << ",\n"
    << "  \"material_update_wall_time_s\": " << sim.material_seconds() << ",\n"
    << "  \"particle_steps_per_second\": " << s.particle_steps_per_second << ",\n"
    << "  \"neighbor_rebuilds\": " << s.rebuilds << ",\n"
    << "  \"peak_memory_bytes\": " << peak_memory_bytes() << ",\n"
    << "  \"frames\": " << s.frames << ",\n"
    << "  \"final_energy_J\": {\"kinetic\": " << E.kinetic << ", \"strain\": " << E.strain
    << ", \"internal\": " << E.internal << ", \"total\": " << E.total() << ", \"boundary_work\": " << sim.boundary_work()
    << ", \"contact_work\": " << sim.contact_work() << "},\n"
    << "  \"closest_contact_over_spacing\": " << (std::isfinite(sim.closest_contact()) ? sim.closest_contact() : -1.0)
    << "\n"
    << "}\n";
  io::write_atomically((dir / "summary.json").string(), j.str());
  return s;
}

}  // namespace gransph::solver
