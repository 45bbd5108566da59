// Sector periodicity, pressure loads and contact (cases/verification/pressurised_ring.toml,
// contact_bars.toml) and a short cylinder collapse (cases/cylinder_collapse/sic.toml), run
// through the library, against closed forms and conservation laws.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "gransph/core/tensor.hpp"
#include "gransph/io/case_file.hpp"
#include "gransph/solver/simulation.hpp"

using namespace gransph;

namespace {

std::string source(const std::string& rel) { return std::string(GRANSPH_SOURCE_DIR) + "/" + rel; }

void run_to_end(solver::Simulation& sim) {
  while (sim.time() < sim.config().simulation.end_time * (1 - 1e-12)) sim.step();
}

/// Hoop stress of the particles with radius in [lo, hi): mean, mean radius, and the largest
/// deviation from the mean.
struct Hoop {
  double mean, radius, spread;
};
Hoop hoop_stats(const solver::Simulation& sim, double lo, double hi) {
  const auto& p = sim.particles();
  std::vector<double> st;
  double rr = 0;
  for (Index i = 0; i < p.n_real; ++i) {
    const double r = p.x[i].norm();
    if (r < lo || r >= hi) continue;
    const Vec3 t3(-p.x[i][1] / r, p.x[i][0] / r, 0.0);
    st.push_back(t3.dot(p.stress[i] * t3));
    rr += r;
  }
  REQUIRE(!st.empty());
  double m = 0;
  for (double x : st) m += x;
  m /= static_cast<double>(st.size());
  double spread = 0;
  for (double x : st) spread = std::max(spread, std::abs(x - m));
  return {m, rr / static_cast<double>(st.size()), spread};
}

std::pair<double, double> hoop(const solver::Simulation& sim, double lo, double hi) {
  const auto h = hoop_stats(sim, lo, hi);
  return {h.mean, h.radius};
}

double lame_hoop(double p, double ri, double ro, double r) {
  return -p * ro * ro / (ro * ro - ri * ri) * (1 + ri * ri / (r * r));
}

}  // namespace

TEST_CASE("sector_pressurised_ring") {
  // 30 deg sector against the full ring, both at 0.1 mm, at 20 us (the pressure held at 100 MPa
  // for 10 us after its ramp): the mean hoop stress at the inner row and at mid-wall agree
  // within 1% and lie within 3% of Lame's; the applied pressure's work equals kinetic + strain
  // + internal energy within 0.5%.
  const auto path = source("cases/verification/pressurised_ring.toml");
  io::Case sector = io::read_case(path, {"spacing=0.1e-3"});
  io::Case ring = io::read_case(path, {"spacing=0.1e-3", "periodic_sector.angle_deg=360"});
  solver::Simulation a(sector), b(ring);
  run_to_end(a);
  run_to_end(b);
  for (const auto& [lo, hi] : {std::pair{1.0e-3, 1.1e-3}, std::pair{1.45e-3, 1.55e-3}}) {
    const auto [sa, ra] = hoop(a, lo, hi);
    const auto [sb, rb] = hoop(b, lo, hi);
    const double lame = lame_hoop(1e8, 1e-3, 2e-3, ra);
    MESSAGE("r = ", ra, " m: hoop stress sector ", sa, " ring ", sb, " Lame ", lame, " Pa");
    CHECK(sa == doctest::Approx(sb).epsilon(0.01));
    CHECK(sa == doctest::Approx(lame).epsilon(0.03));
  }
  for (const auto* s : {&a, &b}) {
    const double W = s->boundary_work(), E = s->energies().total();
    MESSAGE("pressure work ", W, " J/m, energy ", E, " J/m");
    CHECK(W > 0);
    CHECK(E == doctest::Approx(W).epsilon(0.005));
  }
  CHECK(a.particles().n_real * 12 == doctest::Approx(b.particles().n_real).epsilon(0.05));
}

TEST_CASE("sector_spinning_ring") {
  // The ring spinning freely at 1e5 rad/s (200 m/s at the rim) for 10.5 us: it turns 60 deg, so
  // every particle of the 30 deg sector crosses the radial faces twice. A rigid spin strains
  // nothing; the only stress is the centrifugal one (rho w^2 ro^2 = 312 MPa is its scale),
  // suddenly applied, so the ring breathes about its static state.
  // 1. The sector's faces add nothing: a 30 deg sector is the full ring whose lattice is twelve
  //    copies of the sector's (lattice_symmetry = 12). On the golden-phase lattice (chiral in a
  //    wedge, cases/README.md "Particle lattices") the two runs' angular momenta agree within 1e-9 of
  //    its size (round-off in a different summation order) and the mid-wall hoop stress's
  //    mean and spread within 1e-6, while the lattice's own torque moves both by ~1e-4.
  // 2. On the mirror-symmetric aligned and mirrored lattices there is no torque: the sector
  //    keeps its angular momentum within 1e-6; so does the full ring with its own (not tiled)
  //    golden lattice, whose row offsets vary round the circle.
  const auto path = source("cases/verification/pressurised_ring.toml");
  const std::vector<std::string> spin = {"spacing=0.1e-3", "simulation.end_time=1.05e-5",
                                         "pressure_loads.outside.pressure=[0.0, 0.0]",
                                         "bodies.ring.angular_velocity=1e5", "bodies.ring.rotation_center=[0.0, 0.0]"};
  auto with = [&](std::vector<std::string> extra) {
    auto s = spin;
    s.insert(s.end(), extra.begin(), extra.end());
    return io::read_case(path, s);
  };
  const std::string golden = "bodies.ring.row_phase=\"golden\"", ring = "periodic_sector.angle_deg=360";
  solver::Simulation sector(with({golden})), tiled(with({golden, ring, "bodies.ring.lattice_symmetry=12"}));
  solver::Simulation aligned(with({})), full(with({golden, ring})),
      mirrored(with({"bodies.ring.row_phase=\"mirrored\""}));
  REQUIRE(tiled.particles().n_real == 12 * sector.particles().n_real);
  std::vector<double> L0;
  for (auto* s : {&sector, &tiled, &aligned, &full, &mirrored}) L0.push_back(s->angular_momentum());
  for (auto* s : {&sector, &tiled, &aligned, &full, &mirrored}) run_to_end(*s);
  const auto hs = hoop_stats(sector, 1.45e-3, 1.55e-3), ht = hoop_stats(tiled, 1.45e-3, 1.55e-3);
  const double Ls = sector.angular_momentum(), Lt = tiled.angular_momentum();
  MESSAGE("golden sector: angular momentum drift ", (Ls - L0[0]) / L0[0], ", tiled ring ", (Lt - L0[1]) / L0[1],
          "; mid-wall hoop stress sector ", hs.mean, " (spread ", hs.spread, ") tiled ring ", ht.mean, " (spread ",
          ht.spread, ")");
  CHECK(std::abs(12 * Ls - Lt) < 1e-9 * std::abs(Lt));
  CHECK(hs.mean == doctest::Approx(ht.mean).epsilon(1e-6));
  CHECK(hs.spread == doctest::Approx(ht.spread).epsilon(1e-6));
  CHECK(std::abs(hs.mean) < 7800.0 * 1e10 * 4e-6);
  const double da = (aligned.angular_momentum() - L0[2]) / L0[2], df = (full.angular_momentum() - L0[3]) / L0[3];
  const double dm = (mirrored.angular_momentum() - L0[4]) / L0[4];
  MESSAGE("aligned sector: angular momentum drift ", da, "; mirrored sector ", dm, "; golden full ring ", df);
  CHECK(std::abs(da) < 1e-6);
  CHECK(std::abs(dm) < 1e-6);
  CHECK(std::abs(df) < 1e-6);
}

TEST_CASE("contact_bars") {
  // Two steel bars, separate SPH groups, meet at 20 m/s: the stress behind the contact is
  // rho c_l V/2 (equal impedances) within 1.5% (measured 1.0% low: -453.6 against -458.3 MPa);
  // momentum is exchanged exactly (the total stays zero to round-off); no particle comes within
  // 0.99 spacings of the other bar (measured 0.9973); after 1.2 us
  // the bars have parted with their velocities reversed (mean within 10%).
  io::Case c = io::read_case(source("cases/verification/contact_bars.toml"));
  solver::Simulation sim(c);
  const auto& p = sim.particles();
  const double cl = std::sqrt(269.23e9 / 7800.0), expected = -7800.0 * cl * 10.0;
  double scale = 0;
  for (Index i = 0; i < p.n_real; ++i) scale += p.m[i] * p.v[i].norm();
  double worst_momentum = 0, sxx = 0;
  while (sim.time() < c.simulation.end_time) {
    sim.step();
    worst_momentum = std::max(worst_momentum, sim.energies().momentum.norm() / scale);
    if (sim.time() > 0.25e-6 && sxx == 0) {  // both waves 1.5 mm from the interface
      int n = 0;
      for (Index i = 0; i < p.n_real; ++i)
        if (std::abs(p.x[i][0] - 2e-3) < 0.8e-3 && std::abs(p.x[i][0] - 2e-3) > 0.1e-3) {
          sxx += p.stress[i](0, 0);
          ++n;
        }
      sxx /= n;
    }
  }
  double v_left = 0, m_left = 0;
  for (Index i = p.bodies[0].begin; i < p.bodies[0].end; ++i) {
    v_left += p.m[i] * p.v[i][0];
    m_left += p.m[i];
  }
  v_left /= m_left;
  MESSAGE("stress behind the contact ", sxx, " Pa (rho c V/2 = ", expected, "); worst momentum ", worst_momentum,
          "; closest approach ", sim.closest_contact(), " spacings; left bar's final velocity ", v_left, " m/s");
  CHECK(sxx == doctest::Approx(expected).epsilon(0.015));
  CHECK(worst_momentum < 1e-12);
  CHECK(sim.closest_contact() > 0.99);
  CHECK(v_left == doctest::Approx(-10.0).epsilon(0.1));
}

TEST_CASE("contact_rigid_anvil") {
  // An elastic bar onto a fixed rigid anvil, frictionless, XSPH on (cases/verification/
  // rigid_anvil.toml), head-on and landing obliquely (sliding 200 m/s along the anvil, two spacings over
  // the contact). A fixed frictionless wall can only store energy and give it back: the contact's
  // work on the bar stays <= 0 at every step and is back to 0 once the bar has left, both within
  // 1e-4 of the largest energy it stored (velocity Verlet's error on the contact spring), and
  // the bar never comes closer than 0.99 spacings. (Measured before the contact was made the
  // gradient of a potential of the positions, with the rigid side's particles' own kicks counted
  // as work: +11.4 J/m here against a kinetic energy of 4.7 J/m.)
  for (const std::string velocity : {"bodies.bar.velocity=[0.0, -20.0]", "bodies.bar.velocity=[200.0, -20.0]"}) {
    CAPTURE(velocity);
    io::Case c = io::read_case(source("cases/verification/rigid_anvil.toml"), {velocity});
    solver::Simulation sim(c);
    const double ke0 = sim.energies().kinetic;
    double ke_normal = 0;  // of the motion towards the anvil
    for (Index i = 0; i < sim.particles().n_real; ++i)
      ke_normal += 0.5 * sim.particles().m[i] * sim.particles().v[i][1] * sim.particles().v[i][1];
    std::vector<double> work;
    bool left = false;
    while (sim.time() < c.simulation.end_time) {
      sim.step();
      work.push_back(sim.contact_work());
      left = left || (work.size() > 10 && sim.closest_contact() < 1.5 && work.back() == work[work.size() - 2]);
    }
    const double stored = -*std::min_element(work.begin(), work.end());
    const double worst = *std::max_element(work.begin(), work.end());
    MESSAGE("KE0 ", ke0, " J/m; largest stored ", stored, "; largest contact work ", worst, "; final ", work.back(),
            "; closest ", sim.closest_contact());
    CHECK(stored > 0.02 * ke_normal);  // the contact carried the impact
    CHECK(left);                       // and the bar has left the anvil
    CHECK(worst <= 1e-4 * stored);
    CHECK(std::abs(work.back()) <= 1e-4 * stored);
    CHECK(std::abs(work.back()) <= 1e-3 * ke0);
    CHECK(sim.closest_contact() >= 0.99);
  }
}

TEST_CASE("cylinder_short") {
  // The SiC cylinder collapse, 15 deg sector at 100 um, through the pressure ramp (6 us): the
  // layer's inner boundary moves in, no particle of one body comes within half a spacing of
  // another's, and the applied pressure's work = kinetic + strain + internal energy - contact
  // work within 2% (the contact work itself under 1% of it).
  io::Case c =
      io::read_case(source("cases/cylinder_collapse/sic.toml"), {"spacing=100e-6", "simulation.end_time=6e-6"});
  solver::Simulation sim(c);
  const auto& layer = sim.particles().bodies[1];
  auto inner_radius = [&]() {
    double r = 1e9;
    for (Index i = layer.begin; i < layer.end; ++i) r = std::min(r, sim.particles().x[i].norm());
    return r;
  };
  const double r0 = inner_radius();
  run_to_end(sim);
  const double W = sim.boundary_work(), E = sim.energies().total(), Wc = sim.contact_work();
  MESSAGE("pressure work ", W, " J/m; energy ", E, "; contact work ", Wc, "; closest ", sim.closest_contact(),
          "; layer inner radius ", r0, " -> ", inner_radius(), " m");
  CHECK(inner_radius() < r0 - 50e-6);
  CHECK(sim.closest_contact() > 0.5);
  CHECK(E == doctest::Approx(W + Wc).epsilon(0.02));
  CHECK(std::abs(Wc) < 0.01 * W);
}
