#pragma once
// A smooth random field of the position, the same at every particle spacing: the imperfection a
// band nucleates from when the law has a length (cases/README.md "Internal length"). Without one,
// bands start from the lattice's own irregularity, which lives at the particle spacing and so
// changes with it: a run and its refinement then start from different imperfections.
//
// Random Fourier modes (Rahimi & Recht 2007; Shinozuka & Deodatis 1991 for the spectral sum):
//   F(x) = sqrt(2/N) sum_n cos(k_n . x + phi_n),  k_n ~ Normal(0, I / L^2),  phi_n ~ U[0, 2 pi),
// a field of zero mean and unit variance whose covariance tends, as N grows, to the Gaussian
// exp(-|x - y|^2 / (2 L^2)), L the correlation length. The modes are drawn from std::mt19937_64
// (its sequence is fixed by the C++ standard) by a transform written here, so a seed gives the same
// field on every platform and build.
//
// In a periodic sector (rotation about z, opening Theta) the field is written in the polar
// coordinates (r, theta) about its axis: k_n . x becomes k_r r + m_n theta with m_n an integer
// multiple of 2 pi / Theta, the one nearest k_t r_ref (k_t the mode's tangential wavenumber, r_ref
// a radius the case gives), so that F is periodic over the sector and smooth across its faces,
// with the correlation length L along the arc at r = r_ref.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles {

class RandomField {
 public:
  struct Polar {
    Vec center = Vec::Zero();  ///< the sector's axis (along z), m
    double start = 0.0;        ///< the angle of its first face, rad
    double opening = 0.0;      ///< Theta, rad
    double radius = 0.0;       ///< r_ref, m
  };
  /// Cartesian modes.
  RandomField(double correlation_length, std::uint64_t seed, int modes) { draw(correlation_length, seed, modes); }
  /// Polar modes, periodic over the sector.
  RandomField(double correlation_length, std::uint64_t seed, int modes, const Polar& polar) : polar_(polar) {
    draw(correlation_length, seed, modes);
    for (auto& m : modes_) {
      // The tangential component becomes an integer number of periods over the opening.
      const double periods = std::round(m.k[1] * polar.radius * polar.opening / (2 * std::numbers::pi));
      m.k[1] = periods * 2 * std::numbers::pi / polar.opening;  // rad of theta per rad
    }
    polar_on_ = true;
  }

  /// F(x), zero mean and unit variance over realisations.
  double operator()(const Vec& x) const {
    Vec y = x;
    if (polar_on_) {
      const Vec d = x - polar_.center;
      y[0] = std::hypot(d[0], d[1]);
      y[1] = std::atan2(d[1], d[0]) - polar_.start;  // any branch: the modes are periodic in it
    }
    double s = 0.0;
    for (const auto& m : modes_) s += std::cos(m.k.dot(y) + m.phase);
    return std::sqrt(2.0 / static_cast<double>(modes_.size())) * s;
  }

 private:
  struct Mode {
    Vec k;
    double phase;
  };
  void draw(double L, std::uint64_t seed, int modes) {
    std::mt19937_64 rng(seed);
    auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };  // (0, 1)
    auto normal = [&] {                                                                   // Box-Muller
      const double u = uniform(), v = uniform();
      return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
    };
    modes_.resize(static_cast<std::size_t>(modes));
    for (auto& m : modes_) {
      for (int a = 0; a < Vec::RowsAtCompileTime; ++a) m.k[a] = normal() / L;
      m.phase = 2 * std::numbers::pi * uniform();
    }
  }
  std::vector<Mode> modes_;
  Polar polar_;
  bool polar_on_ = false;
};

}  // namespace gransph::particles
