// The internal length's second kernel sum (cases/materials/README.md "Internal length"): a law
// with a nonlocal radius R > 0 (AnandGu::nonlocal_radius) has its variable (gamma1) averaged
// over a disc of radius R by sph::bell_average, among the particles of its SPH group whose laws
// have one; the law reads the excess gamma1 - gamma1_bar from its state.
#include <algorithm>
#include <chrono>
#include <string>

#include "gransph/core/parallel.hpp"
#include "gransph/solver/simulation.hpp"
#include "gransph/sph/nonlocal.hpp"

#include "by_law.hpp"

namespace gransph::solver {
using namespace detail;

namespace {
template <class Law>
double radius_of(const Law& law) {
  if constexpr (requires { law.nonlocal_radius(); })
    return law.nonlocal_radius();
  else
    return 0.0;
}
}  // namespace

double Simulation::nonlocal_reach() const {
  double r = 0.0;
  for (const auto& m : case_.materials) r = std::max(r, std::visit([](const auto& l) { return radius_of(l); }, m.law));
  return r;
}

void Simulation::build_nonlocal() {
  if (!(nonlocal_reach() > 0)) return;
  std::vector<double> by_material(case_.materials.size());
  for (std::size_t k = 0; k < by_material.size(); ++k)
    by_material[k] = std::visit([](const auto& l) { return radius_of(l); }, case_.materials[k].law);
  nonlocal_radius_.resize(static_cast<std::size_t>(p_.size()));
  for (Index i = 0; i < p_.size(); ++i) nonlocal_radius_[i] = by_material[static_cast<std::size_t>(p_.material[i])];
  neighbors::build_within(p_, nonlocal_radius_, skin_, nonlocal_nl_);
}

void Simulation::nonlocal_averages() {
  if (nonlocal_nl_.offsets.empty()) return;
  const auto t0 = std::chrono::steady_clock::now();
  // The variable of every particle (a ghost's from its source), and where each body keeps it.
  struct Fields {
    double* value = nullptr;
    double* excess = nullptr;
  };
  std::vector<Fields> fields(p_.bodies.size());
  for_body_law(p_, case_.materials, [&](const particles::Body& b, const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    if constexpr (requires { Law::nonlocal_variable; }) {
      if (!(radius_of(law) > 0)) return;
      auto& blk = p_.state[static_cast<std::size_t>(&b - p_.bodies.data())];
      fields[static_cast<std::size_t>(&b - p_.bodies.data())] = {blk.field(std::string(Law::nonlocal_variable)),
                                                                 blk.field(std::string(Law::nonlocal_excess))};
    }
  });
  const Index n = p_.n_real, total = p_.size();
  nonlocal_value_.resize(static_cast<std::size_t>(total));
  parallel_for(total, [&](Index i) {
    const Index s = i < n ? i : p_.ghost_source[static_cast<std::size_t>(i - n)];
    const auto b = static_cast<std::size_t>(p_.body[s]);
    nonlocal_value_[i] = fields[b].value ? fields[b].value[s - p_.bodies[b].begin] : 0.0;
  });
  parallel_for(n, [&](Index i) {
    const double R = nonlocal_radius_[i];
    if (!(R > 0)) return;
    const auto b = static_cast<std::size_t>(p_.body[i]);
    fields[b].excess[i - p_.bodies[b].begin] =
        nonlocal_value_[i] - sph::bell_average(p_, i, nonlocal_nl_.of(i), R, nonlocal_value_);
  });
  nonlocal_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace gransph::solver
