#include "gransph/discovery/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <omp.h>

#include "gransph/core/error.hpp"
#include "gransph/solver/point_run.hpp"
#include "gransph/solver/run.hpp"

namespace gransph::discovery {

namespace {

using Segments = std::vector<materials::PathSegment>;

/// The rate scale of a segment: |rate|, or the largest |L_ij| of a velocity gradient.
double rate_scale(const materials::PathSegment& s) {
  return s.kind == materials::PathKind::velocity_gradient ? s.L.cwiseAbs().maxCoeff() : std::abs(s.rate);
}

std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

/// A segment of the point driver's list appended to the path: its name with its parameters.
std::pair<std::string, Segments> appended(Segments s, const materials::PathSegment& h, const std::string& what) {
  s.push_back(h);
  if (h.kind != materials::PathKind::hydrostatic) return {what, s};
  return {what + " (path \"hydrostatic\", rate " + g(h.rate) + " /s, duration " + g(h.duration) +
              " s, after the experiment's path)",
          s};
}

/// The point tier's default loadings, each appended to the experiment's path: the last segment
/// held, repeated ten times faster, reversed; and two paths of the point driver's list the
/// shipped experiments do not run: a hydrostatic compaction (D = rate I, the last segment's
/// rate scale over 3) and a hydrostatic unloading (a tenth of that rate and of the duration:
/// an elastic unload, where the bulk modulus K(eta) shows alone).
const std::vector<std::pair<std::string, Segments> (*)(Segments)>& point_loadings() {
  using Out = std::pair<std::string, Segments>;
  static const std::vector<Out (*)(Segments)> all = {
      [](Segments s) -> Out {
        auto h = s.back();
        h.rate = 0.0;
        h.L = Mat3::Zero();
        return appended(s, h, "hold: the last segment held for its own duration (relaxation)");
      },
      [](Segments s) -> Out {
        auto h = s.back();
        h.rate *= 10.0;
        h.L *= 10.0;
        h.duration /= 10.0;
        return appended(s, h, "rate jump: the last segment repeated at 10 times its rate");
      },
      [](Segments s) -> Out {
        auto h = s.back();
        h.rate = -h.rate;
        h.L = -h.L;
        return appended(s, h, "reversal: the last segment run backwards (unloading)");
      },
      [](Segments s) -> Out {
        materials::PathSegment h;
        h.kind = materials::PathKind::hydrostatic;
        h.rate = -rate_scale(s.back()) / 3.0;
        h.duration = s.back().duration;
        return appended(s, h, "hydrostatic compaction");
      },
      [](Segments s) -> Out {
        materials::PathSegment h;
        h.kind = materials::PathKind::hydrostatic;
        h.rate = rate_scale(s.back()) / 30.0;
        h.duration = s.back().duration / 10.0;
        return appended(s, h, "hydrostatic unloading");
      },
  };
  return all;
}

/// The experiment's overrides, then loading k's.
std::vector<std::string> loading_overrides(const Experiment& e, std::size_t k) {
  auto o = e.overrides;
  const auto& extra = e.loadings[k].overrides;
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

// ---- Setting a law's parameters by name: the one place the discovery model does it, through
// the laws' parameter tables (materials::set_parameter, get_parameter). ----

/// `what` with the file it concerns in front.
InputError at(const std::string& where, const InputError& e) { return InputError(where + ": " + e.what()); }

/// The material with the values v put in, as the case reader would have built it with them in
/// its table: the law is validated with every value set. set_parameter validates after each
/// one, so a relation between two of them (cohesion_a < s_star) can fail half way through a
/// change that ends valid; such a value is set again after the others, and only a round that
/// sets none of the remaining ones is an error. A parameter that moves the material's density
/// is refused: the case's bodies (and a point case's density) took that density when the case
/// was read, and a fit must not leave them behind.
void put(materials::Material& m, const Values& v, const std::string& where) {
  const double rho = m.density();
  std::vector<std::pair<std::string, double>> left;
  for (const auto& [name, x] : v) {
    // The fit stays inside finite bounds: a value that is not finite is a defect upstream.
    if (!std::isfinite(x)) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", x);
      throw NumericalError("parameter value " + std::string(buf) + " is not finite");
    }
    left.emplace_back(name, x);
  }
  while (!left.empty()) {
    std::vector<std::pair<std::string, double>> failed;
    std::optional<InputError> last;
    for (const auto& [name, x] : left) {
      try {
        materials::set_parameter(m, name, x);
      } catch (const InputError& e) {
        failed.emplace_back(name, x);
        last = e;
        continue;
      }
      if (m.density() != rho)
        throw InputError(where + ": parameter '" + name +
                         "' changes the material's density, which the case's bodies "
                         "took when it was read: it cannot be fitted");
    }
    if (failed.size() == left.size()) throw at(where, *last);
    left = std::move(failed);
  }
}

}  // namespace

double law_parameter(const materials::Material& m, const std::string& name, const std::string& where) {
  try {
    return materials::get_parameter(m, name);
  } catch (const InputError& e) {
    throw at(where, e);
  }
}

PointModel::PointModel(const Experiment& e) : experiment_path_(e.path) {
  const io::PointCase pc = io::read_point_case(e.case_path, e.overrides);
  cases_.push_back(pc);
  if (!e.material.empty() && e.material != pc.material.name)
    throw InputError(e.path + ": key 'experiment.material': the case's material is '" + pc.material.name + "', not '" +
                     e.material + "'");
  if (e.loadings.empty()) {
    for (const auto& transform : point_loadings()) {
      auto c = pc;
      auto [name, segments] = transform(c.segments);
      c.segments = std::move(segments);
      cases_.push_back(std::move(c));
      loading_names_.push_back(name);
    }
  } else {
    for (std::size_t k = 0; k < e.loadings.size(); ++k) {
      cases_.push_back(io::read_point_case(e.case_path, loading_overrides(e, k)));
      loading_names_.push_back(e.loadings[k].name);
    }
  }
}

solver::Table PointModel::evaluate(const Values& v, int k) const {
  io::PointCase c = cases_[static_cast<std::size_t>(k + 1)];
  put(c.material, v, experiment_path_);
  return solver::point_table(c);
}

SphModel::SphModel(const Experiment& e) : experiment_path_(e.path) {
  cases_.push_back(io::read_case(e.case_path, e.overrides));
  const auto& ms = cases_.front().materials;
  const auto it =
      std::find_if(ms.begin(), ms.end(), [&](const materials::Material& m) { return m.name == e.material; });
  if (it == ms.end())
    throw InputError(e.path + ": key 'experiment.material': the case has no material '" + e.material + "'");
  material_ = static_cast<std::size_t>(it - ms.begin());
  for (std::size_t k = 0; k < e.loadings.size(); ++k) {
    cases_.push_back(io::read_case(e.case_path, loading_overrides(e, k)));
    loading_names_.push_back(e.loadings[k].name);
  }
}

solver::Table SphModel::evaluate(const Values& v, int k) const {
  io::Case c = cases_[static_cast<std::size_t>(k + 1)];
  put(c.materials[material_], v, experiment_path_);
  // One thread a run: the experiment's cells are small (70 particles), where a barrier every pass
  // costs more than a second thread gains, and on a loaded machine a team of threads waits at each
  // barrier for a descheduled one (measured: one run took 470 s at --threads 2 beside other jobs,
  // against 1.5 s alone). The threads run whole evaluations at once instead (fit.cpp's Jacobian,
  // the scores). The calling thread's setting is restored.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{threads};
  return solver::face_table(c);
}

Model make_model(const Experiment& e) {
  if (e.tier == Tier::sph) return SphModel(e);
  return PointModel(e);
}

}  // namespace gransph::discovery
