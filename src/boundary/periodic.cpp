#include "gransph/boundary/periodic.hpp"

#include <cmath>
#include <numbers>

namespace gransph::boundary {

Index wrap(particles::ParticleSet& p, const std::vector<Periodic>& faces) {
  Index moved = 0;
  for (const auto& f : faces) {
    const double L = f.period();
    for (Index i = 0; i < p.n_real; ++i) {
      double& c = p.x[i][f.axis];
      if (c < f.lower || c >= f.upper) {
        c -= L * std::floor((c - f.lower) / L);
        ++moved;
      }
    }
  }
  return moved;
}

void make_ghosts(particles::ParticleSet& p, const std::vector<Periodic>& faces, double band, bool append) {
  if (!append) p.clear_ghosts();
  for (const auto& f : faces) {
    const Index n_now = p.size();  // reals and the ghosts of earlier axes
    for (Index i = 0; i < n_now; ++i) {
      const double c = p.x[i][f.axis];
      const Index src = i < p.n_real ? i : p.ghost_source[i - p.n_real];
      particles::GhostTransform base;
      if (i >= p.n_real) base = p.ghost_transform[i - p.n_real];
      for (const double sgn : {1.0, -1.0})
        for (int k = 1;; ++k) {
          // The image k periods away while it lies within `band` of the cell: a period shorter
          // than the band (a strip a column or two wide) needs images beyond the next period.
          const double reach = band - static_cast<double>(k - 1) * f.period();
          const bool near = sgn > 0 ? c < f.lower + reach : c >= f.upper - reach;
          if (!near) break;
          particles::GhostTransform t = base;
          t.shift[f.axis] += sgn * static_cast<double>(k) * f.period();
          p.add_ghost(src, t);
          // Position now, so that later axes can test it for corner images.
          p.x.back() = t.Q * p.x[src] + t.shift;
        }
    }
  }
  p.refresh_ghosts();
}

// The sector turns about the z axis through `center`; in 3D it is extruded along z (the offsets
// from the axis below drop their z component).
namespace {
Vec from_axis(const Sector& s, const Vec& y) {
  Vec d = y - s.center;
  if constexpr (dim == 3) d[dim - 1] = 0.0;
  return d;
}
}  // namespace

double Sector::angle() const { return 2.0 * std::numbers::pi / copies; }

MatD Sector::rotation(int k) const { return rotation_about_z(k * angle()); }

int Sector::turns(const Vec& y) const {
  const Vec d = from_axis(*this, y);
  double phi = std::atan2(d[1], d[0]) - start;
  phi -= 2.0 * std::numbers::pi * std::floor(phi / (2.0 * std::numbers::pi));  // [0, 2 pi)
  const int k = static_cast<int>(std::floor(phi / angle()));
  return k < 0 ? 0 : (k >= copies ? copies - 1 : k);
}

double Sector::distance(const Vec& y) const {
  const Vec d = from_axis(*this, y);
  if (turns(y) == 0) return 0.0;
  double best = d.norm();
  for (const double a : {start, start + angle()}) {
    Vec e = Vec::Zero();
    e[0] = std::cos(a);
    e[1] = std::sin(a);
    const double t = d.dot(e);
    if (t > 0) best = std::min(best, std::abs(d[0] * e[1] - d[1] * e[0]));
  }
  return best;
}

Index wrap_sector(particles::ParticleSet& p, const Sector& s, const std::vector<std::vector<Vec>*>& more) {
  if (s.copies == 1) return 0;
  Index moved = 0;
  for (Index i = 0; i < p.n_real; ++i) {
    const int k = s.turns(p.x[i]);
    if (k == 0) continue;
    ++moved;
    const MatD R = s.rotation(-k);
    p.x[i] = s.center + R * (p.x[i] - s.center);
    p.v[i] = R * p.v[i];
    p.a[i] = R * p.a[i];
    const Mat3 R3 = embed_rotation(R);
    p.stress[i] = R3 * p.stress[i] * R3.transpose();
    for (auto* arr : more) (*arr)[static_cast<std::size_t>(i)] = R * (*arr)[static_cast<std::size_t>(i)];
  }
  return moved;
}

void make_sector_ghosts(particles::ParticleSet& p, const Sector& s, double band) {
  p.clear_ghosts();
  if (s.copies == 1) return;
  std::vector<MatD> R(static_cast<std::size_t>(s.copies));
  for (int k = 0; k < s.copies; ++k) R[static_cast<std::size_t>(k)] = s.rotation(k);
  const Index n = p.n_real;
  for (Index i = 0; i < n; ++i) {
    const Vec d = p.x[i] - s.center;
    for (int k = 1; k < s.copies; ++k) {
      const MatD& Q = R[static_cast<std::size_t>(k)];
      if (s.distance(s.center + Q * d) >= band) continue;
      particles::GhostTransform t;
      t.Q = Q;
      t.shift = s.center - Q * s.center;
      p.add_ghost(i, t);
    }
  }
  p.refresh_ghosts();
}

}  // namespace gransph::boundary
