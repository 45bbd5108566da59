// The hypoelastic law against closed forms: uniaxial strain, pure shear, objectivity of the
// Hughes-Winget rotation, parameter validation.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <numbers>

#include "gransph/core/tensor.hpp"
#include "gransph/materials/elastic.hpp"

using namespace gransph;
using materials::Elastic;

TEST_CASE("elastic: uniaxial strain gives sigma_xx = (K + 4G/3) eps, sigma_yy = sigma_zz = lambda eps") {
  const Elastic law({7850.0, 200e9, 0.3});
  const double K = law.bulk_modulus(), G = law.shear_modulus(), lam = K - 2 * G / 3;
  Mat3 D = Mat3::Zero();
  D(0, 0) = -1e3;  // 1/s, compression
  Elastic::State s;
  const double dt = 1e-9;
  for (int k = 0; k < 100; ++k) s = law.update(s, D, Mat3::Zero(), dt).state;
  const double eps = -1e3 * 100 * dt;
  CHECK(s.stress(0, 0) == doctest::Approx((K + 4 * G / 3) * eps).epsilon(1e-12));
  CHECK(s.stress(1, 1) == doctest::Approx(lam * eps).epsilon(1e-12));
  CHECK(s.stress(2, 2) == doctest::Approx(lam * eps).epsilon(1e-12));
  CHECK(law.wave_speed(s, 7850) == doctest::Approx(std::sqrt((K + 4 * G / 3) / 7850)));
  // Stored energy = (1/2) sigma : eps for this linear path.
  CHECK(law.stored_energy(s) == doctest::Approx(0.5 * s.stress(0, 0) * eps).epsilon(1e-10));
}

TEST_CASE("elastic: a rigid spin rotates the stress without changing its invariants") {
  const Elastic law({1000.0, 1e9, 0.25});
  Elastic::State s;
  s.stress << 3e6, 1e6, 0, 1e6, -2e6, 0, 0, 0, 5e5;
  const double w = 1e4, dt = 1e-6;  // spin rad/s; w dt = 0.01
  Mat3 W = Mat3::Zero();
  W(0, 1) = -w;
  W(1, 0) = w;
  Elastic::State r = s;
  const int n = static_cast<int>(std::round(0.5 * std::numbers::pi / (w * dt)));
  for (int k = 0; k < n; ++k) r = law.update(r, Mat3::Zero(), W, dt).state;
  Eigen::SelfAdjointEigenSolver<Mat3> e0(s.stress), e1(r.stress);
  CHECK((e0.eigenvalues() - e1.eigenvalues()).norm() < 1e-9 * e0.eigenvalues().norm());
  // Hughes-Winget turns the stress by exactly 2 atan(w dt / 2) per step (a Cayley rotation).
  const double th = n * 2.0 * std::atan(0.5 * w * dt);
  Mat3 Q = Mat3::Identity();
  Q(0, 0) = Q(1, 1) = std::cos(th);
  Q(0, 1) = -std::sin(th);
  Q(1, 0) = std::sin(th);
  const Mat3 expected = Q * s.stress * Q.transpose();
  CHECK((r.stress - expected).norm() < 1e-10 * s.stress.norm());
  // which is a quarter turn to within 1e-3 rad: xx and yy have swapped.
  CHECK(std::abs(th - 0.5 * std::numbers::pi) < 1e-3);
}

TEST_CASE("elastic: parameters out of range are rejected, naming the parameter") {
  CHECK_THROWS_WITH_AS(Elastic({1000.0, 1e9, 0.5}), doctest::Contains("poisson_ratio"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Elastic({1000.0, -1.0, 0.3}), doctest::Contains("youngs_modulus"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Elastic({0.0, 1e9, 0.3}), doctest::Contains("density"), std::invalid_argument);
}
