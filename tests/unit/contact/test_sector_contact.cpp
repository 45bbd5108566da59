// Rotational periodicity, contact between groups, free-surface normals and areas, the pressure
// table: against geometry and exact identities.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "gransph/boundary/periodic.hpp"
#include "gransph/boundary/pressure_load.hpp"
#include "gransph/contact/contact.hpp"
#include "gransph/neighbors/neighbor_list.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/particles/particle_set.hpp"
#include "gransph/sph/passes.hpp"

using namespace gransph;

namespace {

constexpr double kPi = std::numbers::pi;

boundary::Sector sector(double deg, double start_deg = 0.0) {
  boundary::Sector s;
  s.copies = static_cast<int>(std::lround(360.0 / deg));
  s.start = start_deg * kPi / 180.0;
  s.center = Vec(1e-3, -2e-3);
  return s;
}

particles::ParticleSet annulus(double ri, double ro, double dx, const particles::Shape& shape, int group = 0) {
  particles::ParticleSet p;
  for (const auto& q : particles::fill(shape, dx, particles::Lattice::polar))
    p.add(q.x, 1000.0 * q.area, 1000.0, 1.5 * dx, 0, 0, group);
  (void)ri;
  (void)ro;
  return p;
}

}  // namespace

TEST_CASE("sector geometry: turns, distance to the wedge, rotations") {
  const auto s = sector(30.0, 10.0);
  CHECK(s.copies == 12);
  CHECK(s.angle() == doctest::Approx(kPi / 6));
  auto at = [&](double deg, double r) {
    const double a = deg * kPi / 180.0;
    return Vec(s.center + r * Vec(std::cos(a), std::sin(a)));
  };
  CHECK(s.turns(at(20.0, 1.0)) == 0);
  CHECK(s.turns(at(45.0, 1.0)) == 1);
  CHECK(s.turns(at(5.0, 1.0)) == 11);  // just clockwise of the first face: the last copy
  CHECK(s.turns(at(-170.0, 1.0)) == 6);
  CHECK(s.distance(at(20.0, 1.0)) == 0.0);
  // 5 deg past the upper face (40 deg) at radius 1: distance sin(5 deg) to that face.
  CHECK(s.distance(at(45.0, 1.0)) == doctest::Approx(std::sin(5.0 * kPi / 180.0)));
  // Behind the axis: the distance is to the axis itself.
  CHECK(s.distance(at(205.0, 0.3)) == doctest::Approx(0.3));
  const MatD R = s.rotation(3);
  CHECK((R * Vec(1, 0) - Vec(0, 1)).norm() < 1e-15);
  CHECK((s.rotation(12) - MatD::Identity()).norm() < 1e-14);
}

TEST_CASE("sector wrap rotates a particle back with its velocity and stress (R v, R sigma R^T)") {
  const auto s = sector(15.0);
  particles::ParticleSet p;
  const double a = 40.0 * kPi / 180.0;  // two sector angles (30 deg) past the first face, + 10 deg
  p.add(s.center + 0.01 * Vec(std::cos(a), std::sin(a)), 1.0, 1.0, 1e-4, 0, 0, 0);
  p.v[0] = Vec(3.0, -1.0);
  p.a[0] = Vec(0.5, 2.0);
  Mat3 sig = Mat3::Zero();
  sig(0, 0) = -2e8;
  sig(1, 1) = 5e7;
  sig(0, 1) = sig(1, 0) = 3e7;
  sig(2, 2) = -1e8;
  p.stress[0] = sig;
  std::vector<Vec> xsph = {Vec(1.0, 0.0)};
  boundary::wrap_sector(p, s, {&xsph});
  const MatD R = s.rotation(-2);
  const double back = 10.0 * kPi / 180.0;
  CHECK((p.x[0] - (s.center + 0.01 * Vec(std::cos(back), std::sin(back)))).norm() < 1e-15);
  CHECK((p.v[0] - R * Vec(3.0, -1.0)).norm() < 1e-14);
  CHECK((p.a[0] - R * Vec(0.5, 2.0)).norm() < 1e-14);
  CHECK((xsph[0] - R * Vec(1.0, 0.0)).norm() < 1e-15);
  const Mat3 R3 = embed_rotation(R);
  CHECK((p.stress[0] - R3 * sig * R3.transpose()).norm() < 1e-6);
  CHECK(p.stress[0](2, 2) == -1e8);
  // Invariants survive: the trace and the von Mises stress.
  CHECK(p.stress[0].trace() == doctest::Approx(sig.trace()));
}

TEST_CASE("sector ghosts: lists equal brute force, and a particle near the axis sees every image") {
  const auto s = sector(15.0);
  const double dx = 1e-4;
  auto p = annulus(0.0, 2e-3, dx, particles::AnnularSector{s.center, 1e-4, 2e-3, s.start, s.start + s.angle()});
  const double h = 1.5 * dx, band = 2.0 * h + 1e-5;
  boundary::make_sector_ghosts(p, s, band);
  REQUIRE(p.n_ghost() > 0);
  // Every ghost lies within the band of the wedge and is its source rotated by a multiple of 15 deg.
  for (Index k = 0; k < p.n_ghost(); ++k) {
    const Index g = p.n_real + k;
    CHECK(s.distance(p.x[g]) < band);
    CHECK((p.x[g] - s.center).norm() == doctest::Approx((p.x[p.ghost_source[k]] - s.center).norm()));
  }
  const neighbors::SearchRadius r{2.0, 1e-5};
  const auto kd = neighbors::build_kdtree(p, r);
  const auto bf = neighbors::build_brute_force(p, r);
  CHECK(kd.offsets == bf.offsets);
  CHECK(kd.index == bf.index);
  // The innermost ring (radius 1.5e-4 < band / sin(15 deg)) has images all round the axis: the
  // particle there sees all 23 images of itself.
  Index inner = 0;
  for (Index i = 0; i < p.n_real; ++i)
    if ((p.x[i] - s.center).norm() < (p.x[inner] - s.center).norm()) inner = i;
  int images = 0;
  for (Index k = 0; k < p.n_ghost(); ++k) images += p.ghost_source[k] == inner;
  CHECK(images == s.copies - 1);
  // With the images, an interior particle next to a radial face has as many neighbours as one
  // in the middle of the wedge at the same radius (the full ring is reconstructed).
  Index face = -1, mid = -1;
  for (Index i = 0; i < p.n_real; ++i) {
    const Vec d = p.x[i] - s.center;
    if (std::abs(d.norm() - 1.05e-3) > 0.5 * dx) continue;
    const double th = std::atan2(d[1], d[0]) - s.start;
    if (th < 0.6 * dx / 1.05e-3) face = i;
    if (std::abs(th - 0.5 * s.angle()) < 0.6 * dx / 1.05e-3) mid = i;
  }
  REQUIRE(face >= 0);
  REQUIRE(mid >= 0);
  CHECK(std::abs(static_cast<long>(kd.of(face).size()) - static_cast<long>(kd.of(mid).size())) <= 2);
}

TEST_CASE("contact pair force: exactly opposite, a flat face carries k (l - g) whatever the rows' offset") {
  contact::Side a{Vec(0, 0), Vec(0, 0), Vec(0, 1), 1e-4, 2e11};
  contact::Side b{Vec(0.3e-4, 0.97e-4), Vec(0, 0), Vec(0, -1), 1e-4, 1e11};
  const Vec fab = contact::pair_force(a, b, 0.0), fba = contact::pair_force(b, a, 0.0);
  CHECK(fab[1] < 0);  // a pushed away from b
  CHECK((fab + fba).norm() == 0.0);
  // The stiffness is the series value 2 M_a M_b / (M_a + M_b).
  const double k = 2 * 2e11 * 1e11 / 3e11, l = 1e-4;
  const double w = 1 - 3 * 0.09 + 2 * 0.027;                 // the smoothstep at u = 0.3
  CHECK(-fab[1] == doctest::Approx(k * w * (l - 0.97e-4)));  // the normal part
  // Two flat rows of spacing l at gap g, offset u: the total on one particle of the lower row.
  for (const double u : {0.0, 0.13, 0.5, 0.77}) {
    const double g = 0.98e-4;
    Vec total = Vec::Zero();
    for (int j = -3; j <= 3; ++j) {
      contact::Side bj{Vec((j + u) * l, g), Vec(0, 0), Vec(0, -1), l, 1e11};
      contact::Side ai{Vec(0, 0), Vec(0, 0), Vec(0, 1), l, 1e11};
      total += contact::pair_force(ai, bj, 0.0);
    }
    CAPTURE(u);
    CHECK(total[1] == doctest::Approx(-1e11 * (l - g)).epsilon(1e-12));
    CHECK(std::abs(total[0]) < 1e-9 * std::abs(total[1]));  // no lateral force: no numerical friction
  }
  // Beyond one spacing along the normal, or one spacing aside: nothing.
  contact::Side far{Vec(0, 1.01e-4), Vec(0, 0), Vec(0, -1), 1e-4, 1e11};
  CHECK(contact::pair_force(a, far, 0.0).norm() == 0.0);
  contact::Side aside{Vec(1.0e-4, 0.5e-4), Vec(0, 0), Vec(0, -1), 1e-4, 1e11};
  CHECK(contact::pair_force(a, aside, 0.0).norm() == 0.0);
  // Friction mu F_n along the sliding of b relative to a.
  contact::Side slide = b;
  slide.v = Vec(5.0, 0.0);
  const Vec ff = contact::pair_force(a, slide, 0.4);
  CHECK((ff - fab)[0] == doctest::Approx(0.4 * std::abs(fab.dot(Vec(0, 1).normalized())) * 1.0).epsilon(0.02));
}

TEST_CASE("contact pair force: minus the gradient of U = (k/2) w (l - g)^2, so frictionless contact is conservative") {
  // A straightforward re-implementation of the potential (cases/README.md "Contact and surface loads"),
  // differentiated by central differences in x_a, against pair_force. With one rigid side the
  // normal is that side's own; otherwise (n_a - n_b)/|n_a - n_b|.
  const double l = 1e-4, Ma = 2e11, Mb = 1e11, k = 2 * Ma * Mb / (Ma + Mb);
  for (const bool rigid_b : {false, true}) {
    const Vec na(0.2, 1.0), nb(0.0, -1.0);
    const Vec n = rigid_b ? Vec(-nb.normalized()) : Vec((na - nb).normalized());
    const Vec xb(0.31e-4, 0.95e-4);
    auto U = [&](const Vec& xa) {
      const Vec d = xb - xa;
      const double g = d.dot(n), u = (d - g * n).norm() / l, w = 1 - 3 * u * u + 2 * u * u * u;
      return (u < 1 && g < l) ? 0.5 * k * w * (l - g) * (l - g) : 0.0;
    };
    for (const Vec& xa : {Vec(0, 0), Vec(0.2e-4, 0.03e-4), Vec(-0.4e-4, 0.1e-4)}) {
      CAPTURE(rigid_b);
      CAPTURE(xa[0]);
      const contact::Side a{xa, Vec(0, 0), na, l, Ma, false}, b{xb, Vec(0, 0), nb, l, Mb, rigid_b};
      const Vec f = contact::pair_force(a, b, 0.0);
      const double h = 1e-10;
      const Vec grad((U(xa + Vec(h, 0)) - U(xa - Vec(h, 0))) / (2 * h),
                     (U(xa + Vec(0, h)) - U(xa - Vec(0, h))) / (2 * h));
      REQUIRE(grad.norm() > 0);
      CHECK((f + grad).norm() < 1e-6 * grad.norm());
      CHECK((f + contact::pair_force(b, a, 0.0)).norm() == 0.0);  // action and reaction
    }
  }
  // Facing particles (offset of round-off): no lateral force, whatever the offset's direction.
  for (const double e : {1e-20, -1e-20, 0.0}) {
    const contact::Side a{Vec(0, 0), Vec(0, 0), Vec(0, 1), l, Ma, false},
        b{Vec(e, 0.97e-4), Vec(0, 0), Vec(0, -1), l, Mb, false};
    const Vec f = contact::pair_force(a, b, 0.0);
    CHECK(std::abs(f[0]) < 1e-12 * std::abs(f[1]));
  }
}

TEST_CASE("free surface of a ring: the outer and inner rows, normals outward, polygon areas") {
  const double ri = 2e-3, ro = 4e-3, dx = 1e-4;
  auto p = annulus(ri, ro, dx, particles::Annulus{Vec::Zero(), ri, ro});
  const neighbors::SearchRadius r{2.0, 0.0};
  const auto nl = neighbors::build_kdtree(p, r);
  sph::Settings st;
  st.surface_normals = true;
  st.h_over_dx = 1.5;
  sph::KinematicRates kin;
  sph::kinematics_pass(p, nl, st, kin);
  const auto surf = boundary::find_surface(p, nl, kin.normal);
  // The polar lattice's outer ring (radius 3.95 mm) and inner ring (2.05 mm), nothing else.
  const auto n_outer = std::llround(2 * kPi * 3.95e-3 / dx), n_inner = std::llround(2 * kPi * 2.05e-3 / dx);
  CHECK(static_cast<long long>(surf.size()) == n_outer + n_inner);
  double perimeter = 0;
  Vec sum = Vec::Zero();
  for (const Index i : surf) {
    const double rad = p.x[i].norm();
    const bool outer = rad > 3.9e-3;
    CHECK((outer || rad < 2.1e-3));
    CHECK(kin.normal[i].dot(p.x[i]) * (outer ? 1.0 : -1.0) > 0);  // outward of the body
    if (!outer) continue;
    const Vec a = boundary::surface_area_vector(p, nl, i, kin.normal[i]);
    perimeter += a.norm();
    sum += a;
    CHECK(a.normalized().dot(p.x[i].normalized()) > 0.999);
  }
  // The vertex shares of the regular polygon through the outer ring: its perimeter, closed.
  const double polygon = 2.0 * n_outer * 3.95e-3 * std::sin(kPi / n_outer) * std::cos(kPi / n_outer);
  CHECK(perimeter == doctest::Approx(polygon).epsilon(1e-9));
  CHECK(sum.norm() < 1e-12 * perimeter);
}

TEST_CASE("pressure table: linear between points, held beyond them") {
  boundary::PressureLoad l;
  l.time = {0.0, 4e-6, 8e-6};
  l.pressure = {0.0, 1e9, 0.0};
  CHECK(l.at(-1.0) == 0.0);
  CHECK(l.at(2e-6) == doctest::Approx(5e8));
  CHECK(l.at(4e-6) == doctest::Approx(1e9));
  CHECK(l.at(7e-6) == doctest::Approx(2.5e8));
  CHECK(l.at(1.0) == 0.0);
}
