// One Anand-Gu update through the installed gransph::core: from a hydrostatic 200 MPa at
// eta = 0.9 (inside both yield surfaces: no deviator, and below the cap, as the Duvaut-Lions
// overstress unit test uses it), a
// uniaxial-strain step D = diag(d, 0, 0), W = 0, is elastic, so the stress increment is the
// elastic law's with the moduli of eq. 3 at eta (fully dense reading):
//   E = E_dense exp(e2 (eta - 1)), nu = nu_dense exp(-nu2 (eta - 1)),
//   K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)),
//   dsigma_xx = (K + 4G/3) d dt, dsigma_yy = dsigma_zz = (K - 2G/3) d dt.
// The moduli are written out here, not taken from anand_gu_functions, so the check does not
// use the code it checks. Tolerance 1e-9 relative to the increment: the update adds the
// increment to -200 MPa and the test subtracts it again, so round-off is of order
// 1e-16 * 200 MPa / 0.3 MPa ~ 1e-13 relative; 1e-9 leaves room for a different evaluation
// order of the moduli and catches any wrong modulus (they differ by tens of percent).
// Exit code 0 when every component agrees, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gransph/materials/anand_gu.hpp"

int main() {
  using gransph::Mat3;
  using gransph::materials::AnandGu;
  AnandGu::Params p;  // Table 3 (Al2O3)
  const double eta = 0.9, p0 = 200e6, d = 1e3, dt = 1e-9;
  const AnandGu law(p, eta);
  AnandGu::State s0 = law.initial_state();
  s0.stress = -p0 * Mat3::Identity();
  Mat3 D = Mat3::Zero();
  D(0, 0) = d;
  const auto r = law.update(s0, D, Mat3::Zero(), dt);
  const AnandGu::State& s1 = r.state;

  const double E = p.dense_youngs_modulus * std::exp(p.e2 * (eta - 1.0));
  const double nu = p.dense_poisson_ratio * std::exp(-p.nu2 * (eta - 1.0));
  const double K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
  const double expected[3] = {(K + 4.0 * G / 3.0) * d * dt, (K - 2.0 * G / 3.0) * d * dt, (K - 2.0 * G / 3.0) * d * dt};
  const double tolerance = 1e-9;
  bool ok = r.ok() && s1.active == AnandGu::elastic;
  std::printf("status %s, active set %d (elastic = 0)\n", r.ok() ? "ok" : "failed", static_cast<int>(s1.active));
  for (int k = 0; k < 3; ++k) {
    const double got = s1.stress(k, k) - s0.stress(k, k);
    const double rel = std::abs(got - expected[k]) / std::abs(expected[k]);
    std::printf("dsigma_%d%d: got %.17g Pa, closed form %.17g Pa, relative difference %.3g (tolerance %g)\n", k, k, got,
                expected[k], rel, tolerance);
    ok = ok && rel <= tolerance;
  }
  double off = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) off = std::max(off, std::abs(s1.stress(i, j)));
  std::printf("largest shear component %g Pa (must be 0)\n", off);
  ok = ok && off == 0.0;
  std::printf("%s\n", ok ? "anand_gu_step: ok" : "anand_gu_step: FAILED");
  return ok ? 0 : 1;
}
