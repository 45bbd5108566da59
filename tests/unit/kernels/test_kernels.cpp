// Kernel properties: normalisation, zero gradient sum on a lattice, gradient against finite
// differences, compact support. Every kernel type is tested by the same cases.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "gransph/kernels/kernels.hpp"

using namespace gransph;

namespace {

template <class K>
void check_kernel() {
  const K k;
  const double h = 0.37e-3;
  // Normalisation: int W dA = 2 pi int_0^{2h} W(r) r dr = 1 (Simpson, 4000 intervals: error ~1e-12).
  const int n = 4000;
  const double rmax = K::support * h, dr = rmax / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * dr;
    const double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += wgt * k.w(r, h) * r;
  }
  s *= 2 * std::numbers::pi * dr / 3;
  CHECK(s == doctest::Approx(1.0).epsilon(1e-9));

  // Compact support and a smooth tail.
  CHECK(k.w(K::support * h, h) == 0.0);
  CHECK(k.w(1.01 * K::support * h, h) == 0.0);
  CHECK(k.dw_dr(0.0, h) == doctest::Approx(0.0).epsilon(1e-14));

  // dW/dr against central differences (relative 1e-6 where |dW/dr| is not tiny).
  for (double q = 0.05; q < K::support - 0.05; q += 0.05) {
    const double r = q * h, e = 1e-7 * h;
    const double fd = (k.w(r + e, h) - k.w(r - e, h)) / (2 * e);
    CHECK(k.dw_dr(r, h) == doctest::Approx(fd).epsilon(1e-6).scale(k.norm(h) / h));
  }

  // Zero gradient sum on a square lattice (h = 1.5 dx): sum_j grad W(x_i - x_j) = 0 by symmetry,
  // to round-off relative to the sum of magnitudes.
  const double dx = h / 1.5;
  double gx = 0, gy = 0, mag = 0, wsum = 0;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) {
      const double x = -i * dx + 0.0, y = -j * dx;  // x_i - x_j with x_i at the origin
      const double r = std::hypot(x, y);
      wsum += k.w(r, h) * dx * dx;
      if (r == 0) continue;
      const double f = k.dw_dr(r, h) / r;
      gx += f * x;
      gy += f * y;
      mag += std::abs(f) * r;
    }
  CHECK(std::abs(gx) < 1e-12 * mag);
  CHECK(std::abs(gy) < 1e-12 * mag);
  // Partition of unity on the lattice: sum_j V_j W_ij = 1 to within 1% at h = 1.5 dx.
  CHECK(wsum == doctest::Approx(1.0).epsilon(0.01));

  // norm_inv(1/h) equals norm(h).
  CHECK(K::norm_inv(1.0 / h) == doctest::Approx(K::norm(h)).epsilon(1e-14));
}

}  // namespace

TEST_CASE("cubic spline kernel properties") { check_kernel<kernels::CubicSpline>(); }
TEST_CASE("Wendland C2 kernel properties") { check_kernel<kernels::WendlandC2>(); }

TEST_CASE("kernels are chosen by name") {
  kernels::Kernel k;
  CHECK(kernels::kernel_from_name("wendland_c2", k));
  CHECK(std::holds_alternative<kernels::WendlandC2>(k));
  CHECK(kernels::kernel_name(k) == "wendland_c2");
  CHECK_FALSE(kernels::kernel_from_name("gaussian", k));
}
