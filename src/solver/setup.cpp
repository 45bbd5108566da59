// Simulation set-up: the bodies' lattices and particles from the case, and the checks that refuse
// a case before it runs (memory, bodies outside a periodic box, overlapping bodies).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "by_law.hpp"
#include "gransph/core/error.hpp"
#include "gransph/particles/geometry.hpp"
#include "gransph/particles/random_field.hpp"
#include "gransph/solver/simulation.hpp"

namespace gransph::solver {
using namespace detail;

std::vector<particles::LatticePoint> body_points(const io::Case& c, const io::BodySpec& spec) {
  // In a sector, a body fills only the wedge: an annulus becomes the annular sector (its polar
  // lattice then conforms to the radial faces); any other shape keeps its points in the wedge.
  const auto& sector = c.sector;
  auto shape = spec.shape;
  if (sector.copies > 1)
    if (const auto* a = std::get_if<particles::Annulus>(&shape))
      shape = particles::AnnularSector{
          a->center, a->inner_radius, a->outer_radius, sector.start, sector.start + sector.angle(), a->along};
  // lattice_symmetry = N: rows of N x round(2 pi r / (N dx)) points round the full turn, so a
  // full ring is N copies of its 360/N deg sector's lattice (in a sector: N / copies groups).
  const int groups = std::max(1, spec.lattice_symmetry / std::max(1, sector.copies));
  auto pts = particles::fill(shape, spec.dx, spec.lattice, {spec.row_phase, groups});
  // An annulus's sector points lie in the wedge by construction (a row starting on the face,
  // row_phase = "mirrored", may round to just outside it: the wrap brings it back).
  if (sector.copies > 1 && !std::holds_alternative<particles::Annulus>(spec.shape))
    std::erase_if(pts, [&](const particles::LatticePoint& q) { return sector.turns(q.x) != 0; });
  return pts;
}

namespace {

/// The particle count the bodies' areas and spacings make, estimated before any is allocated,
/// against the machine's memory: about 5 kB a particle for the particle arrays, the laws'
/// state, the neighbour lists and the per-step buffers (measured 2026-12-17 from summary.json's
/// peak memory: the 50 um SiC cylinder, 5,955 particles, 47.9 MB; the SS-9402 plate, 280
/// particles, 20.4 MB). A spacing that made 1.9e7 particles ran 57 s and then threw bad_alloc.
void check_memory(const io::Case& c) {
  constexpr double kBytesPerParticle = 5000.0;
  double count = 0.0;
  for (const auto& spec : c.bodies) {
    double a = particles::area(spec.shape);
    if (c.sector.copies > 1) a /= c.sector.copies;  // the wedge's share (at most)
    count += a / std::pow(spec.dx, dim);            // area / dx^2, or volume / dx^3
  }
  const double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (!(count * kBytesPerParticle < have) || !(count < 2e9)) {
    std::ostringstream m;
    m.precision(3);
    m << c.path << ": the bodies' spacings (keys 'bodies[..].dx' or the top-level 'spacing') make about " << count
      << " particles, which need about " << count * kBytesPerParticle / 1e9 << " GB; this machine has " << have / 1e9
      << " GB";
    throw InputError(m.str());
  }
}

/// A body with a particle outside a periodic box [lower, upper) would be wrapped into it, onto
/// whatever lies there (a body entirely outside was wrapped exactly onto another: coincident
/// particles, accepted): the case is refused, naming the body and the box.
void check_in_periodic_box(const particles::ParticleSet& p, const io::Case& c) {
  for (std::size_t k = 0; k < c.periodic.size(); ++k) {
    const auto& f = c.periodic[k];
    for (std::size_t bi = 0; bi < p.bodies.size(); ++bi) {
      const auto& b = p.bodies[bi];
      for (Index i = b.begin; i < b.end; ++i) {
        const double x = p.x[i][f.axis];
        if (x >= f.lower && x < f.upper) continue;
        std::ostringstream m;
        m << c.path << ": body '" << b.name << "' (key 'bodies[" << bi << "].geometry') has a particle at "
          << Point{p.x[i]} << " m, outside the periodic box [" << f.lower << ", " << f.upper << ") m in "
          << "xyz"[f.axis] << " of keys 'periodic[" << k << "].lower' and 'periodic[" << k
          << "].upper': it would be wrapped onto whatever lies there; place the body inside the box";
        throw InputError(m.str());
      }
    }
  }
}

/// Bodies overlap by geometry where a particle of one lies inside the shape of another (touching
/// bodies keep each particle half its spacing outside the other's shape; staggered lattices can
/// overlap by a spacing and still keep their particles 0.7 dx apart, which the distance test
/// below passes). Refused, naming both bodies, the particle and its depth.
void check_overlap_by_shape(const particles::ParticleSet& p, const io::Case& c) {
  for (std::size_t ka = 0; ka < p.bodies.size(); ++ka)
    for (std::size_t kb = 0; kb < p.bodies.size(); ++kb) {
      if (ka == kb) continue;
      const auto& a = p.bodies[ka];
      const auto& b = p.bodies[kb];
      const auto& shape = c.bodies[kb].shape;
      Index deepest = -1;
      double most = 0.01 * b.dx;  // a particle on the other's edge is round-off, not overlap
      for (Index i = a.begin; i < a.end; ++i) {
        const double depth = particles::depth_inside(shape, p.x[i]);
        if (depth > most) {
          most = depth;
          deepest = i;
        }
      }
      if (deepest < 0) continue;
      std::ostringstream m;
      m << c.path << ": bodies '" << a.name << "' and '" << b.name << "' (keys 'bodies[" << ka
        << "].geometry' and 'bodies[" << kb << "].geometry') overlap: particle " << deepest - a.begin << " of '"
        << a.name << "' at " << Point{p.x[deepest]} << " m lies " << most << " m inside the geometry of '" << b.name
        << "' (bodies may touch, not overlap)";
      throw InputError(m.str());
    }
}

/// Bodies overlap where particles of two of them lie closer than half the coarser one's spacing:
/// touching bodies sit half a spacing of each from their common face, and a finer body inside
/// a coarser one (a small disc in a block) has particles within half the coarse spacing of the
/// block's (half the finer spacing missed it). The case is refused, naming both and the place.
void check_overlap(const particles::ParticleSet& p, const io::Case& c) {
  if (p.bodies.size() < 2) return;
  double dx_max = 0.0;
  for (const auto& b : p.bodies) dx_max = std::max(dx_max, b.dx);
  // The positions alone, a group per body: the pairs of different bodies within half the
  // coarsest spacing are then the search's contact list, and no pair within a body is kept.
  particles::ParticleSet q;
  const auto n = static_cast<std::size_t>(p.n_real);
  q.x.assign(p.x.begin(), p.x.begin() + p.n_real);
  q.h.assign(n, 0.0);
  q.group.assign(p.body.begin(), p.body.begin() + p.n_real);
  q.n_real = p.n_real;
  const auto nl = neighbors::build_kdtree(q, {0.0, 0.0, 0.5 * dx_max});
  for (Index i = 0; i < p.n_real; ++i)
    for (const std::int32_t j : nl.contacts_of(i)) {
      const auto& a = p.bodies[static_cast<std::size_t>(p.body[i])];
      const auto& b = p.bodies[static_cast<std::size_t>(p.body[j])];
      if (&a == &b || (p.x[i] - p.x[j]).norm() >= 0.5 * std::max(a.dx, b.dx)) continue;
      std::ostringstream m;
      m << c.path << ": bodies '" << a.name << "' and '" << b.name << "' (keys 'bodies[" << p.body[i]
        << "].geometry' and 'bodies[" << p.body[j] << "].geometry') overlap: particles at " << Point{p.x[i]} << " and "
        << Point{p.x[j]} << " m lie " << (p.x[i] - p.x[j]).norm() << " m apart, less than half the coarser spacing "
        << std::max(a.dx, b.dx) << " m (bodies may touch, not overlap)";
      throw InputError(m.str());
    }
}

}  // namespace

void Simulation::perturb_density() {
  for (std::size_t k = 0; k < case_.bodies.size(); ++k) {
    const auto& q = case_.bodies[k].density_perturbation;
    if (!(q.amplitude > 0)) continue;
    const auto& b = p_.bodies[k];
    const auto& law = std::get<materials::AnandGu>(case_.materials[static_cast<std::size_t>(b.material)].law);
    const double eta0 = law.params().initial_relative_density;
    const auto seed = static_cast<std::uint64_t>(q.seed);
    const particles::RandomField F =
        case_.sector.copies > 1
            ? particles::RandomField(q.correlation_length, seed, q.modes,
                                     {case_.sector.center, case_.sector.start, case_.sector.angle(), q.radius})
            : particles::RandomField(q.correlation_length, seed, q.modes);
    double* eta = p_.state[k].field("eta");
    for (Index i = b.begin; i < b.end; ++i) {
      // eta0 (1 + a F): the particle's relative density, and its density and mass with it (eq. 25:
      // rho = rho_s eta); the rest of the state starts as the law's.
      const double f = 1.0 + q.amplitude * F(p_.x[i]);
      if (!(eta0 * f < 1.0 && f > 0.0)) {
        std::ostringstream m;
        m << case_.path << ": body '" << case_.bodies[k].name << "': density_perturbation gives particle " << i
          << " at " << Point{p_.x[i]} << " m the relative density " << eta0 * f
          << ", outside (0, 1): lower the amplitude";
        throw InputError(m.str());
      }
      eta[i - b.begin] = eta0 * f;
      p_.rho[i] *= f;
      p_.m[i] *= f;
    }
  }
}

void Simulation::build_particles() {
  const auto& S = sph_;
  check_memory(case_);
  int body_id = 0;
  std::vector<std::string> groups;
  for (const auto& spec : case_.bodies) {
    const auto pts = body_points(case_, spec);
    if (pts.empty()) {
      std::ostringstream m;
      m << case_.path << ": body '" << spec.name << "': the geometry holds no particle at dx = " << spec.dx << " m";
      throw InputError(m.str());
    }
    auto git = std::find(groups.begin(), groups.end(), spec.group);
    const int group_id = static_cast<int>(git - groups.begin());
    if (git == groups.end()) groups.push_back(spec.group);
    particles::Body b;
    b.name = spec.name;
    b.begin = p_.n_real;
    b.material = spec.material_index;
    b.group = group_id;
    b.dx = spec.dx;
    b.rigid = spec.motion == io::Motion::rigid;
    Vec centroid = Vec::Zero();
    for (const auto& q : pts) {
      p_.add(q.x, spec.density * q.area, spec.density, S.h_over_dx * spec.dx, body_id, spec.material_index, group_id);
      centroid += q.x;
    }
    b.end = p_.n_real;
    centroid /= static_cast<double>(pts.size());
    const Vec c0 = spec.has_rotation_center ? spec.rotation_center : centroid;
    b.center = c0;
    for (Index i = b.begin; i < b.end; ++i) {
      p_.v[i] = spec.velocity + spin_velocity(spec.angular_velocity, p_.x[i] - c0);
      p_.stress[i] = spec.initial_stress;
      if (b.rigid) p_.flags[i] |= particles::kRigid;
    }
    p_.bodies.push_back(b);
    ++body_id;
  }
  for (const auto& b : p_.bodies)
    std::visit([&](const auto& law) { p_.state.push_back(materials::initial_block(law, b.size())); },
               case_.materials[static_cast<std::size_t>(b.material)].law);
  perturb_density();
  x0_ = p_.x;
  // A prestress holds stored energy: it is part of the specific internal energy from the start.
  for_body_law(p_, case_.materials, [&](const particles::Body& b, const auto& law) {
    for (Index i = b.begin; i < b.end; ++i) p_.e[i] = law.stored_energy(materials::load_state(law, p_, i)) / p_.rho[i];
  });
  check_in_periodic_box(p_, case_);
  check_overlap_by_shape(p_, case_);
  check_overlap(p_, case_);
}

}  // namespace gransph::solver
