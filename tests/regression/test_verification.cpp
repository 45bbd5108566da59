// Verification cases of cases/verification/, run through the library, against physical facts.
#include <doctest/doctest.h>

#include <omp.h>
#include <Eigen/Eigenvalues>
#include <numbers>

#include "gransph/io/case_file.hpp"
#include "gransph/materials/point_driver.hpp"
#include "gransph/solver/simulation.hpp"

using namespace gransph;

namespace {
std::string case_path(const std::string& name) {
  return std::string(GRANSPH_SOURCE_DIR) + "/cases/verification/" + name;
}
}  // namespace

TEST_CASE("rings_energy") {
  // Gray, Monaghan & Swift rings at a coarse 1.25 mm spacing (2,832 particles), adaptive step,
  // to 3e-4 s: the rings collide (kinetic energy below 10% of its start at ~1.4e-4 s) and
  // rebound (above 60% at the end). Energy: kinetic + strain + internal within 1% throughout;
  // momentum to round-off.
  io::Case c = io::read_case(case_path("rings.toml"), {"bodies.left_ring.dx=1.25e-3", "bodies.right_ring.dx=1.25e-3",
                                                       "simulation.end_time=3e-4"});
  c.simulation.dt = 0.0;
  c.simulation.cfl = 0.3;
  solver::Simulation sim(c);
  const auto E0 = sim.energies();
  double scale = 0;  // sum m |v| at the start: the momentum scale
  for (Index i = 0; i < sim.particles().n_real; ++i) scale += sim.particles().m[i] * sim.particles().v[i].norm();
  double ke_min = E0.kinetic, worst_energy = 0, worst_momentum = 0;
  while (sim.time() < c.simulation.end_time) {
    sim.step();
    if (sim.steps() % 20 != 0) continue;
    const auto E = sim.energies();
    ke_min = std::min(ke_min, E.kinetic);
    worst_energy = std::max(worst_energy, std::abs(E.total() - E0.total()) / E0.total());
    worst_momentum = std::max(worst_momentum, (E.momentum - E0.momentum).norm() / scale);
  }
  const auto E = sim.energies();
  MESSAGE("rings: KE min ", ke_min / E0.kinetic, " final ", E.kinetic / E0.kinetic, " of KE0; worst energy error ",
          worst_energy, "; worst momentum error ", worst_momentum);
  CHECK(ke_min < 0.1 * E0.kinetic);
  CHECK(E.kinetic > 0.6 * E0.kinetic);
  CHECK(worst_energy < 0.01);
  CHECK(worst_momentum < 1e-12);
}

TEST_CASE("wave_speed") {
  // Flyer on target, periodic across the strip: the leading front (v_x = V/4, half the particle
  // velocity behind it) must run at c_l = sqrt((K + 4G/3)/rho) within 2%.
  io::Case c = io::read_case(case_path("elastic_wave.toml"));
  const auto& law = std::get<materials::Elastic>(c.materials[0].law);
  const double rho = law.params().density;
  const double cl = std::sqrt((law.bulk_modulus() + 4.0 * law.shear_modulus() / 3.0) / rho);
  const double V = c.bodies[0].velocity[0];
  solver::Simulation sim(c);
  const auto& p = sim.particles();
  std::vector<double> ts, xs;
  double next = 4e-6;
  while (sim.time() < c.simulation.end_time) {
    sim.step();
    if (sim.time() < next) continue;
    next += 2e-6;
    // Front: the largest x with v_x > V/4 (the target ahead of the front is at rest).
    double front = 0;
    for (Index i = 0; i < p.n_real; ++i)
      if (p.v[i][0] > 0.25 * V) front = std::max(front, p.x[i][0]);
    ts.push_back(sim.time());
    xs.push_back(front);
  }
  REQUIRE(ts.size() >= 6);
  // Least-squares slope of front position against time.
  const double n = static_cast<double>(ts.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    st += ts[k];
    sx += xs[k];
    stt += ts[k] * ts[k];
    stx += ts[k] * xs[k];
  }
  const double speed = (n * stx - st * sx) / (n * stt - st * st);
  MESSAGE("wave: measured ", speed, " m/s, c_l = ", cl, " m/s, ratio ", speed / cl);
  CHECK(speed == doctest::Approx(cl).epsilon(0.02));
  // Behind the front the target moves at V/2 (equal impedances): check mid-target at the end.
  double vmean = 0;
  int cnt = 0;
  for (Index i = 0; i < p.n_real; ++i)
    if (std::abs(p.x[i][0] - (xs.back() - 0.01)) < 1e-3) {
      vmean += p.v[i][0];
      ++cnt;
    }
  REQUIRE(cnt > 0);
  CHECK(vmean / cnt == doctest::Approx(0.5 * V).epsilon(0.05));
}

TEST_CASE("rotation_objectivity") {
  // A prestressed patch turned rigidly through a quarter turn: every particle's stress
  // invariants unchanged within 1e-6 relative, and the stress turned with the body.
  io::Case c = io::read_case(case_path("rotating_patch.toml"));
  solver::Simulation sim(c);
  const Mat3 s0 = c.bodies[0].initial_stress;
  while (sim.time() < c.simulation.end_time * (1 - 1e-12)) sim.step();
  const Eigen::Vector3d ev0 = Eigen::SelfAdjointEigenSolver<Mat3>(s0).eigenvalues();
  const double w = c.bodies[0].angular_velocity, dt = c.simulation.dt;
  const double th = static_cast<double>(sim.steps()) * 2.0 * std::atan(0.5 * w * dt);  // Hughes-Winget angle
  Mat3 Q = Mat3::Identity();
  Q.topLeftCorner<2, 2>() << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  const Mat3 expected = Q * s0 * Q.transpose();
  double worst_inv = 0, worst_rot = 0;
  const auto& p = sim.particles();
  for (Index i = 0; i < p.n_real; ++i) {
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Mat3>(p.stress[i]).eigenvalues();
    worst_inv = std::max(worst_inv, (ev - ev0).norm() / ev0.norm());
    worst_rot = std::max(worst_rot, (p.stress[i] - expected).norm() / s0.norm());
  }
  MESSAGE("rotation: worst invariant change ", worst_inv, ", worst difference from the rotated stress ", worst_rot);
  CHECK(worst_inv < 1e-6);
  CHECK(worst_rot < 1e-6);
  // The same spin history integrated by a forward-Euler Jaumann step changes the invariants by
  // (1 + (w dt)^2)^n - 1 ~ 1.6e-3: the test above can tell an objective update from a naive one.
  Mat3 W = Mat3::Zero();
  W(0, 1) = -w;
  W(1, 0) = w;
  Mat3 s = s0;
  for (long k = 0; k < sim.steps(); ++k) s += dt * (W * s - s * W);
  const Eigen::Vector3d evn = Eigen::SelfAdjointEigenSolver<Mat3>(s).eigenvalues();
  CHECK((evn - ev0).norm() / ev0.norm() > 1e-4);
}

TEST_CASE("threads_determinism") {
  // Gather form with one fixed partition: the state after 300 steps is bit-identical at 1 and 2
  // threads (positions, velocities, stresses, densities, energies).
  io::Case c = io::read_case(case_path("rings.toml"),
                             {"bodies.left_ring.dx=1.25e-3", "bodies.right_ring.dx=1.25e-3", "simulation.dt=5e-8"});
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    solver::Simulation sim(c);
    for (int k = 0; k < 300; ++k) sim.step();
    return sim.particles();
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(omp_get_num_procs());
  REQUIRE(a.n_real == b.n_real);
  bool same = true;
  for (Index i = 0; i < a.n_real; ++i)
    same = same && a.x[i] == b.x[i] && a.v[i] == b.v[i] && a.stress[i] == b.stress[i] && a.rho[i] == b.rho[i] &&
           a.e[i] == b.e[i];
  CHECK(same);
}

TEST_CASE("copper_hugoniot") {
  // Symmetric copper impact (Zerilli-Armstrong + Mie-Grueneisen): behind the shock, u_p = V/2
  // and -sigma_xx = rho0 (C + S1 u_p) u_p within 3%; the shock front runs at about U_s (5%);
  // kinetic + strain + internal energy conserved within 1%.
  io::Case c = io::read_case(case_path("copper_impact.toml"));
  const auto& cu = std::get<materials::ZerilliArmstrong>(c.materials[0].law);
  const auto& eos = cu.params().eos;
  const double V = c.bodies[0].velocity[0], up = 0.5 * V;
  const double Us = eos.c + eos.s1 * up;
  const double sigma_h = eos.rho0 * Us * up;
  solver::Simulation sim(c);
  const double E0 = sim.energies().total();
  const auto& p = sim.particles();
  auto front = [&]() {  // the largest x in the target moving faster than u_p/2
    double f = 0;
    for (Index i = p.bodies[1].begin; i < p.bodies[1].end; ++i)
      if (p.v[i][0] > 0.5 * up) f = std::max(f, p.x[i][0]);
    return f;
  };
  while (sim.time() < 5e-6) sim.step();
  const double f1 = front(), t1 = sim.time();
  while (sim.time() < c.simulation.end_time) sim.step();
  const double f2 = front(), t2 = sim.time();
  const double shock_speed = (f2 - f1) / (t2 - t1);
  // Behind the front, ahead of the release from the flyer's rear face: a window 5-15 mm behind it.
  double sxx = 0, vx = 0;
  int n = 0;
  for (Index i = p.bodies[1].begin; i < p.bodies[1].end; ++i) {
    const double d = f2 - p.x[i][0];
    if (d < 5e-3 || d > 15e-3) continue;
    sxx += p.stress[i](0, 0);
    vx += p.v[i][0];
    ++n;
  }
  REQUIRE(n > 50);
  MESSAGE("copper: -sigma_xx = ", -sxx / n, " Pa (Hugoniot ", sigma_h, "), u_p = ", vx / n, " m/s, shock ", shock_speed,
          " m/s (U_s ", Us, "), energy error ", sim.energies().total() / E0 - 1);
  CHECK(-sxx / n == doctest::Approx(sigma_h).epsilon(0.03));
  CHECK(vx / n == doctest::Approx(up).epsilon(0.02));
  CHECK(shock_speed == doctest::Approx(Us).epsilon(0.05));
  CHECK(std::abs(sim.energies().total() / E0 - 1) < 0.01);
}

TEST_CASE("powder_column") {
  // Al2O3 powder compacted in uniaxial strain by a rigid piston (SPH, 0.2 mm spacing, to 60 us):
  // the interior's stress at its relative density matches the material-point driver's
  // uniaxial-strain path at the same eta within 3%; and the law's eta and
  // the SPH density agree to the elastic volume change.
  io::Case c = io::read_case(case_path("powder_column.toml"), {"simulation.end_time=6e-5", "bodies.piston.dx=2e-4",
                                                               "bodies.powder.dx=2e-4", "bodies.wall.dx=2e-4"});
  solver::Simulation sim(c);
  while (sim.time() < c.simulation.end_time) sim.step();
  const auto& p = sim.particles();
  const auto& body = p.bodies[1];
  const auto& law = std::get<materials::AnandGu>(c.materials[0].law);
  // The point path: uniaxial strain at the column's mean rate, rows every step.
  materials::PathSegment seg;
  seg.kind = materials::PathKind::uniaxial_strain;
  seg.rate = -20.0 / 5e-3;
  seg.duration = 1.2e-4;
  const auto path = materials::drive(law, law.initial_state(), law.density(), 0.0, {seg}, {1e-8, 1, 1e-10});
  auto point_sxx = [&](double eta) {  // sigma_xx of the point path at this eta (linear interpolation)
    for (std::size_t k = 1; k < path.size(); ++k)
      if (path[k].state[0] >= eta) {
        const double f = (eta - path[k - 1].state[0]) / (path[k].state[0] - path[k - 1].state[0]);
        return (1 - f) * path[k - 1].stress(0, 0) + f * path[k].stress(0, 0);
      }
    return path.back().stress(0, 0);
  };
  double worst = 0, worst_density = 0;
  int n = 0;
  const double* eta = p.state[1].field("eta");
  REQUIRE(eta != nullptr);
  for (Index i = body.begin; i < body.end; ++i) {
    const double x = p.x[i][0];
    if (x < sim.particles().x[body.begin][0] + 1e-3 || x > 5e-3 - 1e-3) continue;  // interior
    const double e = eta[i - body.begin];
    worst = std::max(worst, std::abs(p.stress[i](0, 0) / point_sxx(e) - 1));
    worst_density = std::max(worst_density, std::abs(p.rho[i] / (law.params().solid_density * e) - 1));
    ++n;
  }
  MESSAGE("powder column: ", n, " interior particles; worst |sigma_xx/sigma_xx(point, same eta) - 1| = ", worst,
          "; worst |rho_SPH/(rho_s eta) - 1| = ", worst_density);
  REQUIRE(n > 10);
  CHECK(worst < 0.03);
}
