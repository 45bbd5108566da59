// gransph: the command-line program. Subcommands: run, check, point, render, profile, bands,
// discover, synthesize, detectability. Built twice from this source: gransph (2D) and gransph3
// (3D, without the discrepancy workflow's three commands); a case or run directory of the other
// dimension is handed to the other program (hand_over).
#include <omp.h>
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "gransph/analysis/bands.hpp"
#include "gransph/core/cpus.hpp"
#include "gransph/core/error.hpp"
#if GRANSPH_DIM == 2
#include "gransph/discovery/report.hpp"
#include "gransph/discovery/workflow.hpp"
#endif
#include "gransph/io/case_file.hpp"
#include "gransph/io/files.hpp"
#include "gransph/io/render.hpp"
#include "gransph/io/templates.hpp"
#include "gransph/io/vtk_writer.hpp"
#include "gransph/materials/material.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/solver/point_run.hpp"
#include "gransph/solver/run.hpp"
#include "gransph/solver/simulation.hpp"

using namespace gransph;

namespace {

/// Create the directory a file is to be written in (as `run` creates its output directory).
void make_parent(const std::string& file) {
  const auto dir = std::filesystem::path(file).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create the directory " + dir.string() + " for " + file + ": " + ec.message());
}

int check(const std::string& path, const std::vector<std::string>& sets) {
  const io::Case c = io::read_case(path, sets);
  // The whole set-up a run does (particles, overlaps, surfaces, loads, faces), writing nothing.
  const solver::Simulation sim(c);
  const auto& p = sim.particles();
  for (std::size_t k = 0; k < c.bodies.size(); ++k) {
    const auto& b = c.bodies[k];
    std::printf("body %-16s material %-12s dx %.3e m  %ld particles\n", b.name.c_str(), b.material.c_str(), b.dx,
                static_cast<long>(p.bodies[k].size()));
  }
  for (const auto& w : solver::interval_warnings(c, sim.next_dt())) std::printf("warning: %s\n", w.c_str());
  std::printf("%s: valid (%zu materials, %zu bodies, %ld particles, end time %.4e s, first step %.3e s)\n",
              path.c_str(), c.materials.size(), c.bodies.size(), static_cast<long>(p.n_real), c.simulation.end_time,
              sim.next_dt());
  return 0;
}

struct RenderArgs {
  std::string run_dir, field = "pressure", frames = "last";
  int component = -1, width = 1000;
  std::string section = "z";
  std::vector<double> range;
};

/// A field along one axis for every frame of a run: CSV rows time,position,value (particles
/// without the field, NaN in the frame, are left out), e.g. eta through a layer against time.
int profile(const std::string& run_dir, std::string field, int axis, const std::string& out_path) {
  const auto series = io::read_series(run_dir);
  if (series.empty()) throw InputError("profile: the series in " + run_dir + " lists no frame");
  // Default: the relative density eta of a powder run, else the pressure every frame has.
  if (field.empty()) field = io::frame_has_field(series.front().second, "eta") ? "eta" : "pressure";
  std::ostringstream csv;
  csv << "time,position,value\n" << std::setprecision(10);
  long rows = 0;
  for (const auto& [t, path] : series) {
    const auto pts = io::read_frame_field(path, field);
    for (std::size_t i = 0; i < pts.x.size(); ++i) {
      if (!std::isfinite(pts.value[i])) continue;
      csv << t << ',' << pts.x[i][axis] << ',' << pts.value[i] << '\n';
      ++rows;
    }
  }
  const std::string out =
      out_path.empty() ? (std::filesystem::path(run_dir) / (field + "_profile.csv")).string() : out_path;
  make_parent(out);
  io::write_atomically(out, csv.str());
  std::printf("%s: %ld rows of %s from %zu frames\n", out.c_str(), rows, field.c_str(), series.size());
  return 0;
}

int render(const RenderArgs& a) {
  namespace fs = std::filesystem;
  const auto series = io::read_series(a.run_dir);
  if (series.empty()) throw InputError("render: the series in " + a.run_dir + " lists no frame");
  std::vector<std::size_t> pick;
  if (a.frames == "last") {
    pick.push_back(series.size() - 1);
  } else if (a.frames == "all") {
    for (std::size_t k = 0; k < series.size(); ++k) pick.push_back(k);
  } else {
    std::stringstream ss(a.frames);
    for (std::string tok; std::getline(ss, tok, ',');) {
      std::size_t k;
      if (tok == "last") {
        pick.push_back(series.size() - 1);
        continue;
      }
      try {
        std::size_t used = 0;
        k = std::stoul(tok, &used);
        if (used != tok.size()) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        throw InputError(
            "render: --frames expects last, all or frame numbers like 0,10,50 (last may be one of them); got '" +
            a.frames + "'");
      }
      if (k >= series.size())
        throw InputError("render: frame " + tok + " does not exist (" + std::to_string(series.size()) + " frames)");
      pick.push_back(k);
    }
  }
  io::RenderOptions o;
  o.width = a.width;
  if (!a.range.empty()) {
    if (a.range.size() != 2 || !(a.range[1] > a.range[0]))
      throw InputError("render: --range expects MIN,MAX with MAX > MIN");
    o.range = std::make_pair(a.range[0], a.range[1]);
  }
  const fs::path out = fs::path(a.run_dir) / "png";
  fs::create_directories(out);
  for (const auto k : pick) {
    const auto pts = io::read_frame_field(series[k].second, a.field, a.component, a.section[0] - 'x');
    char name[128];
    std::snprintf(name, sizeof name, "%s%s_%06zu.png", a.field.c_str(),
                  a.component >= 0 ? ("_" + std::to_string(a.component)).c_str() : "", k);
    const auto [lo, hi] = io::render_png(pts, o, (out / name).string());
    std::printf("%s  t = %.4e s  %s in [%.4e, %.4e]\n", (out / name).string().c_str(), series[k].first, a.field.c_str(),
                lo, hi);
  }
  return 0;
}

struct BandArgs {
  std::string run_dir, body, reference, out;
  int circles = 8;
  double min_prominence = 0.02;
  double until = std::numeric_limits<double>::infinity();
};

int bands(const BandArgs& a) {
  namespace fs = std::filesystem;
  analysis::BandSettings s;
  s.circles = a.circles;
  s.min_prominence = a.min_prominence;
  s.until = a.until;
  const auto rep = analysis::analyse_run(a.run_dir, a.body, s);
  std::string ref = a.reference;
  if (ref.empty()) ref = (fs::path(rep.case_file).parent_path() / "tables_6_7.csv").string();
  if (!fs::exists(ref)) throw InputError("bands: no reference table " + ref + "; give one with --reference");
  const std::string out = a.out.empty() ? a.run_dir : a.out;
  make_parent((fs::path(out) / "bands.json").string());
  analysis::write_band_report(rep, out, ref);
  std::printf("%s: %zu frames, layer '%s'\n", a.run_dir.c_str(), rep.times.size(), rep.body.c_str());
  std::printf(
      "  bands (full circle) %.1f, spacing %.3f mm (pooled %.3f mm), FWHM %.0f um, 95%% width %.0f um, peak gamma1 "
      "%.3f\n",
      rep.last.count_full_circle, rep.last.spacing_m * 1e3, rep.last.spacing_pooled_m * 1e3, rep.last.fwhm_m * 1e6,
      rep.last.width95_m * 1e6, rep.last.peak_gamma1);
  std::printf("  global tangential strain %.4f (localized %.4f, homogeneous %.4f)\n", rep.global_tangential_strain,
              rep.localized_strain, rep.homogeneous_strain);
  std::printf(
      "  written: bands.json, bands_circles.csv, band_angles.csv, band_history.csv, bands_comparison.{csv,md} in %s\n",
      out.c_str());
  return 0;
}

#if GRANSPH_DIM == 2
/// "a,b,,c" -> {a, b, c}.
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// --truth name=value options.
discovery::Values parse_values(const std::vector<std::string>& items) {
  discovery::Values v;
  for (const auto& t : items) {
    const auto eq = t.find('=');
    if (eq == std::string::npos) throw InputError("--truth " + t + ": expected name=value");
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(t.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != t.size() - eq - 1 || !std::isfinite(x))
      throw InputError("--truth " + t + ": not a finite number");
    v[t.substr(0, eq)] = x;
  }
  return v;
}

/// `gransph detectability`: a Markdown table of each candidate (or each --truth value): the
/// expected chi2 excess it adds and the chance the analysis flags the misfit.
int detectability(const discovery::Problem& prob, const std::vector<std::string>& cands, const discovery::Values& truth,
                  int draws) {
  const auto pool = discovery::candidate_pool(prob, cands);
  std::vector<std::pair<std::string, discovery::Values>> rows;  // effect, its parameters' values
  for (const auto& [param, value] : truth) {
    const auto e = std::find_if(pool.begin(), pool.end(), [&](const discovery::Effect* x) {
      return std::any_of(x->parameters.begin(), x->parameters.end(),
                         [&](const discovery::EffectParameter& q) { return q.fit.name == param; });
    });
    if (e == pool.end()) throw InputError("--truth " + param + ": not a parameter of a candidate of this analysis");
    rows.push_back({(*e)->name, {{param, value}}});
  }
  if (truth.empty())
    for (const auto* e : pool)
      for (const double z : {0.2, 0.5, 0.8, 1.0}) rows.emplace_back(e->name, discovery::at_probe(*e, z));
  std::printf("%zu points, significance %g, %d noise draws a value\n\n", prob.points(), prob.experiment().significance,
              draws);
  std::printf("| effect | parameters | expected chi2 excess | chance the misfit is flagged |\n|---|---|---|---|\n");
  int failed = 0;
  for (const auto& [name, at] : rows) {
    // A model that cannot run at a value (a law with no admissible state) is a row of the answer,
    // not the end of the table.
    try {
      const auto d = discovery::detectability(prob, pool, name, at, draws);
      std::printf("| %s | %s | %.1f | %.3f |\n", name.c_str(), discovery::describe(at).c_str(), d.lambda, d.power);
    } catch (const NumericalError& e) {
      ++failed;
      std::printf("| %s | %s | the model run failed: %s | - |\n", name.c_str(), discovery::describe(at).c_str(),
                  e.what());
    }
    std::fflush(stdout);
  }
  // Above which value the path cannot measure each candidate's main parameter (its term at the
  // value against the range's end: an expected chi2 below 1 from there up).
  if (truth.empty()) {
    std::printf(
        "\n| effect | what this path can measure (the term at the value against the range's end: expected chi2) "
        "|\n|---|---|\n");
    for (const auto* e : pool) {
      discovery::Resolution res;
      try {
        res = discovery::resolution(prob, pool, e->name);
      } catch (const NumericalError& err) {
        std::printf("| %s | the model run failed: %s |\n", e->name.c_str(), err.what());
        continue;
      }
      const auto& q = e->parameters.front();
      const std::string u = q.unit == "1" ? "" : " " + q.unit;
      std::string lam;
      for (const auto& [x, l] : res.lambda) {
        char b[64];
        std::snprintf(b, sizeof b, "%s%.3g: %.3g", lam.empty() ? "" : ", ", x, l);
        lam += b;
      }
      char line[256];
      if (res.top_vs_off < 1.0)
        std::snprintf(line, sizeof line, "this path cannot see %s at all (its range's end changes chi2 by %.3g)",
                      q.fit.name.c_str(), res.top_vs_off);
      else if (std::isnan(res.above))
        std::snprintf(line, sizeof line, "%s measurable up to the range's end %g%s", q.fit.name.c_str(), q.fit.upper,
                      u.c_str());
      else
        std::snprintf(line, sizeof line,
                      "this path cannot measure %s above %.3g%s (flat within 1 to the range's end %g)",
                      q.fit.name.c_str(), res.above, u.c_str(), q.fit.upper);
      std::printf("| %s | %s (%s) |\n", e->name.c_str(), line, lam.c_str());
      std::fflush(stdout);
    }
  }
  return failed > 0 ? 3 : 0;
}
#endif

/// libgomp reads its wait policy when the program is loaded, before main: by default a thread
/// that reaches a barrier first spins up to 300,000 times (milliseconds) before it sleeps, and on
/// a machine with other work the spinning thread holds the core the late one needs (the rings, 200
/// steps at 2 threads beside two busy processes: 20-22 s, against 3.7-4.3 s at 1 thread and
/// 4.5-5.0 s with a spin of 10,000; 2026-12-17). Unless the user chose (OMP_WAIT_POLICY or
/// GOMP_SPINCOUNT in the environment), the program runs itself again, once, with a bounded spin.
constexpr const char* kSpinCount = "10000";
void bound_openmp_spin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (::setenv("GOMP_SPINCOUNT", kSpinCount, 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only if it failed: go on with OpenMP's default
}

/// A case (or run directory) of the other dimension: run the other program, beside this one,
/// with the same arguments. Returns only if it cannot (an input error saying why).
int hand_over(char** argv, const OtherDimension& e) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path other = self.parent_path() / (e.dimension == 3 ? "gransph3" : "gransph");
  if (!ec && fs::exists(other)) {
    const std::string path = other.string();
    argv[0] = const_cast<char*>(path.c_str());
    ::execv(path.c_str(), argv);
  }
  std::fprintf(stderr, "gransph: input error: %s; %s is not there (it is built with the CMake option GRANSPH_3D)\n",
               e.what(), other.string().c_str());
  return 2;
}

/// The thread count: --threads if given, else OMP_NUM_THREADS if set, else OpenMP's default
/// bounded by the CPUs the process may use (its affinity and cgroup quota, core/cpus.hpp).
void set_threads(int threads) {
  if (threads > 0)
    omp_set_num_threads(threads);
  else if (!std::getenv("OMP_NUM_THREADS"))
    omp_set_num_threads(std::min(omp_get_max_threads(), available_cpus()));
}

/// `gransph init [KIND] [--out FILE]`: the list of templates, or one of them.
int init(const std::string& kind, const std::string& out, bool force) {
  if (kind.empty()) {
    std::printf("gransph init KIND [--out FILE]: a complete, commented file to start from. KIND is one of\n");
    for (const auto& k : io::template_kinds())
      std::printf("  %-18s %s (from %s)\n", std::string(k.name).c_str(), std::string(k.what).c_str(),
                  std::string(k.source).c_str());
    return 0;
  }
  const std::string text = io::template_text(kind);
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  if (std::filesystem::exists(out) && !force)
    throw InputError("gransph init: " + out + " exists (--force replaces it)");
  make_parent(out);
  io::write_atomically(out, text);
  std::printf("%s: the %s template\n", out.c_str(), kind.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bound_openmp_spin(argv);
  CLI::App app{"gransph: meshless (SPH) solver for ceramic powders under impact and explosive loading"};
  app.set_version_flag("--version", std::string("gransph ") + GRANSPH_VERSION + " (commit " + GRANSPH_COMMIT + ")");
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, no_frames = false;

  auto* run = app.add_subcommand("run", "Run a case file to its end time");
  std::string restart_dir;
  long stop_at_step = -1;
  run->add_option("case", case_path, "Case file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--restart", restart_dir, "Continue the run in this directory from its checkpoint")
      ->check(CLI::ExistingDirectory);
  run->add_option("--stop-at-step", stop_at_step, "Checkpoint and stop after this step, as on SIGTERM (tests)");
  run->add_option("--out", out_dir, "Output directory (default: output/<case name>)");
  run->add_option("--threads", threads,
                  "OpenMP threads, fixed (default: up to the CPUs the process may use, the count chosen by "
                  "timing the steps, so that a busy machine does not slow the run)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--set", sets, "Override a case value: dotted.key=value (repeatable)");
  run->add_flag("--force", force, "Replace a previous run in the output directory");
  run->add_flag("--no-frames", no_frames, "Write no VTK frames (benchmarks)");

  auto* chk = app.add_subcommand("check", "Validate a case file without running it");
  chk->add_option("case", case_path, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  chk->add_option("--set", sets, "Override a case value: dotted.key=value (repeatable)");

  std::string point_out;
  auto* pnt = app.add_subcommand("point", "Drive one material point along an imposed path (writes a CSV)");
  pnt->add_option("case", case_path, "Material-point case file (TOML)")->required()->check(CLI::ExistingFile);
  pnt->add_option("--out", point_out, "CSV file (default: <case name>.csv in the current directory)");
  pnt->add_option("--set", sets, "Override a case value: dotted.key=value (repeatable)");

  auto* lws = app.add_subcommand("laws", "Print every law's parameter table and state variables (Markdown)");

  std::string init_kind, init_out;
  auto* ini = app.add_subcommand("init", "Print a complete, commented material or case file to start from");
  ini->add_option("kind", init_kind,
                  "A law (anand_gu, copper, ...) or a case (plate, cylinder, point); none: the list");
  ini->add_option("--out", init_out, "Write it to this file instead (refused if it exists, unless --force)");
  ini->add_flag("--force", force, "Replace an existing --out file");

  RenderArgs ra;
  auto* ren = app.add_subcommand("render", "Draw PNG pictures of a run's frames coloured by a field");
  ren->add_option("run_dir", ra.run_dir, "Run directory (holding the .pvd series)")
      ->required()
      ->check(CLI::ExistingDirectory);
  ren->add_option("--field", ra.field, "Point array to colour by (default: pressure; vectors: magnitude)");
  ren->add_option("--component", ra.component, "Component of a vector or tensor field (0-based)");
  ren->add_option("--frames", ra.frames, "last (default), all, or frame numbers: 0,10,50,last");
  ren->add_option("--width", ra.width, "Image width in pixels")->check(CLI::Range(200, 8000));
  ren->add_option("--range", ra.range, "Colour range MIN,MAX (default: the frame's)")->delimiter(',');
  ren->add_option("--section", ra.section,
                  "3D frames: the section drawn, normal to x, y or z (default z), through the middle of the particles")
      ->check(CLI::IsMember({"x", "y", "z"}));

  std::string prof_dir, prof_field, prof_out;
  int prof_axis = 1;
  auto* prof = app.add_subcommand("profile", "Write a field along one axis for every frame (CSV: time,position,value)");
  prof->add_option("run_dir", prof_dir, "Run directory (holding the .pvd series)")
      ->required()
      ->check(CLI::ExistingDirectory);
  prof->add_option("--field", prof_field, "Scalar point array (default: eta if the frames have it, else pressure)");
  prof->add_option("--axis", prof_axis, "0 = x, 1 = y (default)")->check(CLI::Range(0, 1));
  prof->add_option("--out", prof_out, "CSV file (default: RUN_DIR/<field>_profile.csv)");

  BandArgs ba;
  auto* bnd = app.add_subcommand(
      "bands", "Shear-band statistics of a cylinder-collapse run (bands.json, CSV, comparison table)");
  bnd->add_option("run_dir", ba.run_dir, "Run directory (setup.toml and the .pvd series)")
      ->required()
      ->check(CLI::ExistingDirectory);
  bnd->add_option("--body", ba.body, "The granular layer's body (default: the only anand_gu body)");
  bnd->add_option("--reference", ba.reference, "Tables 6-7 CSV (default: tables_6_7.csv beside the case file)");
  bnd->add_option("--circles", ba.circles, "Circles through the layer (default 8)")->check(CLI::Range(2, 100));
  bnd->add_option("--min-prominence", ba.min_prominence, "Smallest band prominence in gamma1 (default 0.02)")
      ->check(CLI::NonNegativeNumber);
  bnd->add_option("--until", ba.until,
                  "The report as of this time, s: the frames up to the one nearest it (default: every frame)")
      ->check(CLI::NonNegativeNumber);
  bnd->add_option("--out", ba.out, "Output directory (default: the run directory)");

#if GRANSPH_DIM == 2
  std::string exp_path, disc_out, candidates_list;
  auto* dis =
      app.add_subcommand("discover", "Find where simulation and measurement disagree, name the missing effect, add it");
  dis->add_option("--experiment", exp_path, "Experiment TOML (case, data, channels, windows)")
      ->required()
      ->check(CLI::ExistingFile);
  dis->add_option("--candidates", candidates_list,
                  "Comma-separated effect names (default: the experiment's, else all of its law)");
  dis->add_option("--out", disc_out, "Report directory (default: output/discover/<experiment name>)");
  bool with_profiles = false;
  dis->add_flag("--profile", with_profiles,
                "Profile-likelihood intervals of the final fit in the report (always at the point tier; "
                "hundreds of model runs in an SPH one)");
  int model_threads = 0;
  dis->add_option("--threads", model_threads,
                  "OpenMP threads: SPH-tier model runs at once, one thread each (default: OpenMP's)")
      ->check(CLI::Range(1, 1024));

  std::string syn_out;
  std::vector<std::string> truth;
  unsigned long seed = 1;
  auto* syn = app.add_subcommand(
      "synthesize",
      "Synthetic measurements: the experiment's model with parameters set, plus Gaussian noise of its data's sigma");
  syn->add_option("--experiment", exp_path, "Experiment TOML (its data file gives the times and sigma)")
      ->required()
      ->check(CLI::ExistingFile);
  syn->add_option("--truth", truth, "A law parameter of the hidden model: name=value (repeatable)");
  syn->add_option("--seed", seed, "Noise seed (default 1)");
  syn->add_option("--out", syn_out, "CSV file to write")->required();
  syn->add_option("--threads", model_threads, "OpenMP threads (an SPH-tier model run takes one; kept for scripts)")
      ->check(CLI::Range(1, 1024));

  int draws = 1000;
  auto* det = app.add_subcommand(
      "detectability",
      "Which candidate effects an experiment can see: the chance its misfit is flagged, before any data");
  det->add_option("--experiment", exp_path, "Experiment TOML")->required()->check(CLI::ExistingFile);
  det->add_option("--candidates", candidates_list,
                  "Comma-separated effect names (default: the experiment's, else all of its law)");
  det->add_option("--truth", truth,
                  "An effect's parameter at a value: name=value (repeatable; default: each candidate at 0.2, 0.5, 0.8 "
                  "and 1 of its range)");
  det->add_option("--draws", draws, "Noise draws per value (default 1000)")->check(CLI::Range(1, 100000000));
  det->add_option("--threads", model_threads, "OpenMP threads (an SPH-tier model run takes one; kept for scripts)")
      ->check(CLI::Range(1, 1024));
#endif

  // A command line that cannot be parsed is an input error (exit 2), as a bad case file is;
  // --help and --version exit 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "gransph: input error: %s (gransph --help lists the commands and options)\n", e.what());
    return 2;
  }
  try {
    if (lws->parsed()) {
      std::fputs(materials::law_tables_markdown().c_str(), stdout);
      return 0;
    }
    if (ini->parsed()) return init(init_kind, init_out, force);
    if (bnd->parsed()) return bands(ba);
    if (chk->parsed()) return check(case_path, sets);
    if (ren->parsed()) return render(ra);
    if (prof->parsed()) return profile(prof_dir, prof_field, prof_axis, prof_out);
#if GRANSPH_DIM == 2
    if (dis->parsed() || syn->parsed() || det->parsed()) {
      set_threads(model_threads);
      const discovery::Problem prob = discovery::load_problem(exp_path);
      if (det->parsed()) return detectability(prob, split_list(candidates_list), parse_values(truth), draws);
      if (syn->parsed()) {
        discovery::write_measurements(syn_out, discovery::synthesize(prob, parse_values(truth), seed));
        std::printf("%s: %zu points\n", syn_out.c_str(), prob.points());
        return 0;
      }
      const auto r = discovery::discover(prob, split_list(candidates_list), stderr);
      const std::string dir =
          disc_out.empty() ? "output/discover/" + std::filesystem::path(exp_path).stem().string() : disc_out;
      discovery::write_report(prob, r, dir, with_profiles || prob.experiment().tier == discovery::Tier::point);
      std::printf("%s: outcome %s", dir.c_str(), r.outcome.c_str());
      for (const auto& a : r.added) std::printf(", added %s", a.c_str());
      if (!r.ambiguous.empty()) std::printf(", ambiguous %s / %s", r.ambiguous[0].c_str(), r.ambiguous[1].c_str());
      if (!r.whiteness.empty())
        std::printf(" (only the Ljung-Box test fails, p %.2g, above the whiteness floor: report.md says why)",
                    r.final_detection.ljung_box.p_value);
      std::printf("; chi2/dof %.3f -> %.3f; %ld model evaluations in %.1f s\n",
                  r.iterations.front().detection.chi2_per_dof(), r.final_detection.chi2_per_dof(), r.evaluations,
                  r.wall_time);
      return 0;
    }
#endif
    if (pnt->parsed()) {
      const auto pc = io::read_point_case(case_path, sets);
      const std::string csv = point_out.empty() ? pc.name + ".csv" : point_out;
      make_parent(csv);
      const long n = solver::run_point(pc, csv);
      std::printf("%s: %ld rows (material %s)\n", csv.c_str(), n, pc.material.name.c_str());
      return 0;
    }
    // The program's thread count (the library leaves OpenMP's setting to its caller).
    set_threads(threads);
    solver::RunOptions o;
    o.out_dir = out_dir;
    o.force = force;
    o.write_frames = !no_frames;
    o.overrides = sets;
    o.stop_at_step = stop_at_step;
    o.adaptive_threads = threads == 0 && !std::getenv("OMP_NUM_THREADS");
    if (restart_dir.empty() == case_path.empty())
      throw InputError("gransph run: give either a case file or --restart RUN_DIR");
    if (!restart_dir.empty() && (!sets.empty() || !out_dir.empty() || force))
      throw InputError(
          "gransph run --restart: the case, its --set overrides and the output directory come from "
          "the checkpoint; --set, --out and --force cannot be given");
    const auto s =
        restart_dir.empty() ? solver::run_case(io::read_case(case_path, sets), o) : solver::restart_run(restart_dir, o);
    std::string counts;  // "2 threads" or, when the count was chosen, the steps at each
    for (std::size_t k = 1; k < s.steps_by_threads.size(); ++k)
      if (o.adaptive_threads && s.steps_by_threads[k] > 0)
        counts +=
            (counts.empty() ? "" : ", ") + std::to_string(s.steps_by_threads[k]) + " steps at " + std::to_string(k);
    counts = counts.empty() ? std::to_string(s.threads) + (s.threads == 1 ? " thread" : " threads")
                            : "threads chosen: " + counts;
    std::printf("done: %ld particles, %ld steps to t = %.4e s in %.2f s wall (%.3e particle-steps/s, %s), %d frames\n",
                s.particles, s.steps, s.simulated_time, s.wall_time, s.particle_steps_per_second, counts.c_str(),
                s.frames);
    return 0;
  } catch (const OtherDimension& e) {
    return hand_over(argv, e);
  } catch (const InputError& e) {
    std::fprintf(stderr, "gransph: input error: %s\n", e.what());
    return 2;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "gransph: run stopped: %s\n", e.what());
    return 3;
  } catch (const IoError& e) {
    std::fprintf(stderr, "gransph: output error: %s\n", e.what());
    return 5;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "gransph: output error: %s\n", e.what());
    return 5;
  } catch (const solver::Interrupted& e) {
    std::fprintf(stderr, "gransph: interrupted%s: %s\n",
                 e.signal == SIGINT    ? " (SIGINT)"
                 : e.signal == SIGTERM ? " (SIGTERM)"
                                       : "",
                 e.what());
    return e.signal != 0 ? 128 + e.signal : 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gransph: error: %s\n", e.what());
    return 1;
  }
}
