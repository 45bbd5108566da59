// The internal length's second kernel sum (cases/materials/README.md "Internal length"): a law
// with a nonlocal radius R > 0 (AnandGu::nonlocal_radius) has its variable (gamma1) averaged
// over a disc of radius R by sph::bell_average; a law with a gradient length l > 0
// (AnandGu::gradient_length) has its laplacian estimated by sph::bell_laplacian over the SPH
// kernel's support (2h: the resolution, not a length of the law). Both among the particles of
// its SPH group whose laws have one; the law reads the excess (gamma1 - gamma1_bar, or -l^2
// laplacian(gamma1)) from its state.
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
/// A law's internal length: the integral form's radius R, or the gradient form's length l (0: none).
struct Length {
  double radius = 0.0, gradient = 0.0;
  bool any() const { return radius > 0 || gradient > 0; }
};
template <class Law>
Length length_of(const Law& law) {
  Length l;
  if constexpr (requires { law.nonlocal_radius(); }) l.radius = law.nonlocal_radius();
  if constexpr (requires { law.gradient_length(); }) l.gradient = law.gradient_length();
  return l;
}
}  // namespace

double Simulation::kernel_support() const {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::support; }, sph_.kernel);
}

double Simulation::nonlocal_reach(double h_max) const {
  double r = 0.0;
  for (const auto& m : case_.materials) {
    const Length l = std::visit([](const auto& law) { return length_of(law); }, m.law);
    r = std::max({r, l.radius, l.gradient > 0 ? kernel_support() * h_max : 0.0});
  }
  return r;
}

void Simulation::build_nonlocal() {
  std::vector<Length> by_material(case_.materials.size());
  for (std::size_t k = 0; k < by_material.size(); ++k)
    by_material[k] = std::visit([](const auto& l) { return length_of(l); }, case_.materials[k].law);
  if (std::none_of(by_material.begin(), by_material.end(), [](const Length& l) { return l.any(); })) return;
  // The disc of each particle: R, or the kernel's support at its own h (ghosts: their source's).
  const double support = kernel_support();
  nonlocal_radius_.resize(static_cast<std::size_t>(p_.size()));
  nonlocal_gradient_.assign(static_cast<std::size_t>(p_.size()), 0.0);
  for (Index i = 0; i < p_.size(); ++i) {
    const Length& l = by_material[static_cast<std::size_t>(p_.material[i])];
    nonlocal_radius_[i] = l.radius > 0 ? l.radius : l.gradient > 0 ? support * p_.h[i] : 0.0;
    nonlocal_gradient_[i] = l.gradient;
  }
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
      if (!length_of(law).any()) return;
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
    const double R = nonlocal_radius_[i], l = nonlocal_gradient_[i];
    if (!(R > 0)) return;
    const auto b = static_cast<std::size_t>(p_.body[i]);
    const auto row = nonlocal_nl_.of(i);
    fields[b].excess[i - p_.bodies[b].begin] =
        l > 0 ? -l * l * sph::bell_laplacian(p_, i, row, R, nonlocal_value_)
              : nonlocal_value_[i] - sph::bell_average(p_, i, row, R, nonlocal_value_);
  });
  nonlocal_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace gransph::solver
