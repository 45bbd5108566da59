#include "gransph/particles/geometry.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace gransph::particles {
namespace {

constexpr double pi = std::numbers::pi;

struct Round {  // a round shape as centre, radii and an angular range
  Vec c;
  double r0, r1, t0, t1;
  bool full;
};

Round as_round(const Shape& s) {
  if (auto d = std::get_if<Disc>(&s)) return {d->center, 0.0, d->radius, 0.0, 2 * pi, true};
  if (auto a = std::get_if<Annulus>(&s)) return {a->center, a->inner_radius, a->outer_radius, 0.0, 2 * pi, true};
  const auto& q = std::get<AnnularSector>(s);
  return {q.center, q.inner_radius, q.outer_radius, q.start_angle, q.end_angle, false};
}

static_assert(dim == 2,
              "particles/geometry: the shapes and their lattices are 2D (rectangles, discs, annuli and "
              "their sectors); a 3D build needs its own shapes here");

bool in_angle(double t, double t0, double t1) {
  // Angle of the point measured from t0 into [0, 2 pi).
  double u = std::fmod(t - t0, 2 * pi);
  if (u < 0) u += 2 * pi;
  return u < t1 - t0;
}

std::vector<LatticePoint> fill_rectangle(const Rectangle& r, double dx) {
  const Vec ext = r.upper - r.lower;
  const auto nx = static_cast<Index>(std::llround(ext[0] / dx));
  const auto ny = static_cast<Index>(std::llround(ext[1] / dx));
  std::vector<LatticePoint> out;
  out.reserve(static_cast<std::size_t>(nx * ny));
  const double ax = ext[0] / static_cast<double>(nx), ay = ext[1] / static_cast<double>(ny);
  for (Index j = 0; j < ny; ++j)
    for (Index i = 0; i < nx; ++i)
      out.push_back({r.lower + Vec((static_cast<double>(i) + 0.5) * ax, (static_cast<double>(j) + 0.5) * ay), ax * ay});
  return out;
}

// Offsets o_k = k dx - outer from the centre (numpy.mgrid[-R:R:dx], as in PySPH's examples), a
// point kept when inner^2 <= |o|^2 < outer^2 in the same floating-point arithmetic: this
// reproduces PySPH's particle sets exactly (17,592 for the Gray-Monaghan-Swift rings).
std::vector<LatticePoint> fill_round_square(const Round& g, double dx) {
  std::vector<LatticePoint> out;
  const auto n = static_cast<Index>(std::ceil((g.r1 - (-g.r1)) / dx));
  const double ri2 = g.r0 * g.r0, ro2 = g.r1 * g.r1;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) {
      const Vec d(static_cast<double>(i) * dx + (-g.r1), static_cast<double>(j) * dx + (-g.r1));
      const double r2 = d[0] * d[0] + d[1] * d[1];
      if (r2 < ri2 || r2 >= ro2) continue;
      if (!g.full && !in_angle(std::atan2(d[1], d[0]), g.t0, g.t1)) continue;
      out.push_back({g.c + d, dx * dx});
    }
  return out;
}

std::vector<LatticePoint> fill_round_polar(const Round& g, double dx, const PolarRows& rows) {
  if (rows.groups < 1) throw std::invalid_argument("polar lattice: groups must be >= 1");
  std::vector<LatticePoint> out;
  const auto nr = std::max<Index>(1, std::llround((g.r1 - g.r0) / dx));
  const double dr = (g.r1 - g.r0) / static_cast<double>(nr);
  const double span = g.t1 - g.t0;
  for (Index k = 0; k < nr; ++k) {
    const double r = g.r0 + (static_cast<double>(k) + 0.5) * dr;
    const Index groups = rows.groups;
    const auto nt = groups * std::max<Index>(1, std::llround(span / static_cast<double>(groups) * r / dx));
    const double dt = span / static_cast<double>(nt);
    const double phase = row_phase(rows.phase, k);
    for (Index l = 0; l < nt; ++l) {
      const double t = g.t0 + (static_cast<double>(l) + phase) * dt;
      out.push_back({g.c + r * Vec(std::cos(t), std::sin(t)), r * dr * dt});
    }
  }
  return out;
}

}  // namespace

namespace {
/// splitmix64 of k: a fixed, platform-independent sequence of 64-bit words.
std::uint64_t mix(Index k) {
  std::uint64_t z = static_cast<std::uint64_t>(k) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace

double row_phase(RowPhase phase, Index k) {
  switch (phase) {
    case RowPhase::aligned:
      return 0.5;
    case RowPhase::golden:
      return std::fmod(0.5 + 0.6180339887498949 * static_cast<double>(k), 1.0);
    case RowPhase::scattered:
      return static_cast<double>(mix(k) >> 11) * 0x1.0p-53;
    case RowPhase::mirrored:
      return (mix(k) >> 63) != 0 ? 0.5 : 0.0;
  }
  return 0.5;
}

std::vector<LatticePoint> fill(const Shape& shape, double dx, Lattice lattice, const PolarRows& rows) {
  if (!(dx > 0)) throw std::invalid_argument("dx must be > 0");
  if (auto r = std::get_if<Rectangle>(&shape)) return fill_rectangle(*r, dx);
  const Round g = as_round(shape);
  return lattice == Lattice::polar ? fill_round_polar(g, dx, rows) : fill_round_square(g, dx);
}

double depth_inside(const Shape& shape, const Vec& x) {
  if (auto r = std::get_if<Rectangle>(&shape)) return std::min((x - r->lower).minCoeff(), (r->upper - x).minCoeff());
  const Round g = as_round(shape);
  const Vec d = x - g.c;
  const double r = d.norm();
  double depth = g.r1 - r;
  if (g.r0 > 0.0) depth = std::min(depth, r - g.r0);  // a disc's centre is no edge
  if (!g.full) {
    // The distance to each radial edge, measured inside the angular range.
    const double t = std::atan2(d[1], d[0]);
    if (!in_angle(t, g.t0, g.t1)) return -std::abs(depth);
    double u = std::fmod(t - g.t0, 2 * pi);
    if (u < 0) u += 2 * pi;
    depth = std::min({depth, r * std::sin(std::min(u, 0.5 * pi)), r * std::sin(std::min(g.t1 - g.t0 - u, 0.5 * pi))});
  }
  return depth;
}

double area(const Shape& shape) {
  if (auto r = std::get_if<Rectangle>(&shape)) return (r->upper - r->lower).prod();
  const Round g = as_round(shape);
  return 0.5 * (g.t1 - g.t0) * (g.r1 * g.r1 - g.r0 * g.r0);
}

}  // namespace gransph::particles
