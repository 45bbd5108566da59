#include "gransph/solver/simulation.hpp"

#include <omp.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <sstream>
#include <string>

#include "gransph/boundary/impedance.hpp"
#include "gransph/boundary/periodic.hpp"
#include "gransph/contact/contact.hpp"
#include "gransph/core/error.hpp"
#include "gransph/core/parallel.hpp"
#include "gransph/particles/geometry.hpp"

namespace gransph::solver {
namespace {

Vec perp(const Vec& d) { return Vec(-d[1], d[0]); }  // z x d, for a spin about z

/// f(b, law) once per body with the body's law (serial; for set-up and diagnostics).
template <class F>
void for_body_law(const particles::ParticleSet& p, const std::vector<materials::Material>& mats, F&& f) {
  for (const auto& b : p.bodies)
    std::visit([&](const auto& law) { f(b, law); }, mats[static_cast<std::size_t>(b.material)].law);
}

/// f(law, begin, end) in parallel over the real particles: each thread takes its block of the
/// common partition (core/parallel.hpp) and visits the law once per body the block meets.
template <class F>
void parallel_by_law(const particles::ParticleSet& p, const std::vector<materials::Material>& mats, F&& f) {
  parallel_blocks(p.n_real, [&](Index b, Index e) {
    for (const auto& body : p.bodies) {
      const Index lo = std::max(b, body.begin), hi = std::min(e, body.end);
      if (lo >= hi) continue;
      std::visit([&](const auto& law) { f(law, lo, hi); }, mats[static_cast<std::size_t>(body.material)].law);
    }
  });
}

/// The same with a dynamic schedule over chunks of 64 particles (parallel_chunks): for the laws'
/// updates, whose cost varies from particle to particle.
template <class F>
void dynamic_by_law(const particles::ParticleSet& p, const std::vector<materials::Material>& mats, F&& f) {
  parallel_chunks(p.n_real, 64, [&](Index b, Index e) {
    for (const auto& body : p.bodies) {
      const Index lo = std::max(b, body.begin), hi = std::min(e, body.end);
      if (lo >= hi) continue;
      std::visit([&](const auto& law) { f(law, lo, hi); }, mats[static_cast<std::size_t>(body.material)].law);
    }
  });
}

/// Whether a law's wave speed depends on the particle's specific energy (a State with the
/// energy as input: the J2 laws, through their EOS).
template <class Law>
constexpr bool wave_speed_reads_energy = requires(typename Law::State s) { s.energy; };

}  // namespace

std::vector<particles::LatticePoint> body_points(const io::Case& c, const io::BodySpec& spec) {
  // In a sector, a body fills only the wedge: an annulus becomes the annular sector (its polar
  // lattice then conforms to the radial faces); any other shape keeps its points in the wedge.
  const auto& sector = c.sector;
  auto shape = spec.shape;
  if (sector.copies > 1)
    if (const auto* a = std::get_if<particles::Annulus>(&shape))
      shape = particles::AnnularSector{a->center, a->inner_radius, a->outer_radius, sector.start,
                                       sector.start + sector.angle()};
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
    count += a / (spec.dx * spec.dx);
  }
  const double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (!(count * kBytesPerParticle < have) || !(count < 2e9)) {
    std::ostringstream m;
    m.precision(3);
    m << c.path << ": the bodies' spacings (keys 'bodies[..].dx' or the top-level 'spacing') make about " << count
      << " particles, which need about " << count * kBytesPerParticle / 1e9 << " GB; this machine has "
      << have / 1e9 << " GB";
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
        m << c.path << ": body '" << b.name << "' (key 'bodies[" << bi << "].geometry') has a particle at (" << p.x[i][0]
          << ", " << p.x[i][1] << ") m, outside the periodic box [" << f.lower << ", " << f.upper << ") m in "
          << (f.axis == 0 ? "x" : "y") << " of keys 'periodic[" << k << "].lower' and 'periodic[" << k
          << "].upper': it would be wrapped onto whatever lies there; place the body inside the box";
        throw InputError(m.str());
      }
    }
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
      m << c.path << ": bodies '" << a.name << "' and '" << b.name << "' (keys 'bodies[" << p.body[i] << "].geometry' and 'bodies["
        << p.body[j] << "].geometry') overlap: particles at (" << p.x[i][0] << ", " << p.x[i][1] << ") and (" << p.x[j][0]
        << ", " << p.x[j][1] << ") m lie " << (p.x[i] - p.x[j]).norm() << " m apart, less than half the coarser spacing "
        << std::max(a.dx, b.dx) << " m (bodies may touch, not overlap)";
      throw InputError(m.str());
    }
}

}  // namespace

Simulation::Simulation(io::Case c) : case_(std::move(c)) {
  case_.sph.surface_normals = case_.contact.enabled || !case_.pressure_loads.empty();
  build_particles();
  check_in_periodic_box(p_, case_);
  check_overlap(p_, case_);
  skin_ = case_.skin_over_h * *std::max_element(p_.h.begin(), p_.h.end());
  rebuild_neighbors();
  force_.resize(p_.n_real);
  kin_.resize(p_.n_real);
  sph::force_pass(p_, nl_, case_.sph, pre_, force_);
  p_.a = force_.a;
  p_.a.resize(static_cast<std::size_t>(p_.size()), Vec::Zero());
  build_faces();
  build_loads();
  set_plausibility_reference();
  check_finite();
  // The floor under the adaptive step: the case's dt_min, else a thousandth of the first step
  // (a step that falls that far is a run going unstable, not physics).
  dt_floor_ = case_.simulation.dt_min > 0 || case_.simulation.dt > 0 ? case_.simulation.dt_min : 1e-3 * next_dt();
}

void Simulation::build_loads() {
  load_force_.assign(static_cast<std::size_t>(p_.n_real), Vec::Zero());
  contact_force_.assign(static_cast<std::size_t>(p_.n_real), Vec::Zero());
  if (!case_.sph.surface_normals) return;
  sph::kinematics_pass(p_, nl_, case_.sph, kin_);
  external_forces(t_);  // fills normal_ (the pressure loads are still empty)
  const auto surface = contact::find_surface(p_, nl_, normal_);
  for (const auto& l : case_.pressure_loads) {
    std::vector<Index> ids;
    for (const Index i : surface)
      if (p_.body[i] == l.body && normal_[i].dot(p_.x[i] - l.away_from) > 0) ids.push_back(i);
    if (ids.empty())
      throw InputError(case_.path + ": pressure load '" + l.name + "': body '" +
                       p_.bodies[static_cast<std::size_t>(l.body)].name +
                       "' has no surface particle whose normal points away from normal_away_from");
    loads_.push_back(std::move(ids));
  }
  external_forces(t_);
  for (Index i = 0; i < p_.n_real; ++i) p_.a[i] += (load_force_[i] + contact_force_[i]) / p_.m[i];
}

void Simulation::external_forces(double t) {
  const Index n = p_.n_real;
  normal_.resize(static_cast<std::size_t>(p_.size()));
  for (Index i = 0; i < n; ++i) normal_[i] = kin_.normal[i];
  for (Index k = 0; k < p_.n_ghost(); ++k)
    normal_[n + k] = p_.ghost_transform[k].Q * kin_.normal[p_.ghost_source[k]];
  if (case_.contact.enabled) {
    closest_contact_ = std::min(closest_contact_,
                                contact::contact_forces(p_, nl_, normal_, modulus_, spacing_, rigid_, case_.contact, contact_force_));
    // A particle in contact drifts with its own velocity, without XSPH: the contact force is a
    // function of the positions, and its work on the particle is F.v only if the particle moves
    // by v (with XSPH the foot of a Taylor bar ran into the anvil faster than it moved, and the
    // contact gave back energy it had never taken: +537 J/m of 30,307 J/m by 3 us).
    if (force_.xsph.size() >= static_cast<std::size_t>(n))
      for (Index i = 0; i < n; ++i)
        if (contact_force_[i][0] != 0.0 || contact_force_[i][1] != 0.0) force_.xsph[i] = Vec::Zero();
  }
  for (std::size_t k = 0; k < loads_.size(); ++k) {
    const double pr = case_.pressure_loads[k].at(t);
    for (const Index i : loads_[k])
      load_force_[i] = pr == 0.0 ? Vec::Zero() : Vec(-pr * contact::surface_area_vector(p_, nl_, i, normal_[i]));
  }
}

void Simulation::kick_work(double dt, const std::vector<Vec>& v) {
  // Serial sums: the same in any thread count.
  const auto& a = p_.a;
  for (const auto& ids : loads_)
    for (const Index i : ids) boundary_work_ += 0.5 * dt * load_force_[i].dot(v[i] + 0.25 * dt * a[i]);
  if (!case_.contact.enabled) return;
  // A rigid body's particles do not take their force (their motion is imposed): no work on them.
  for (Index i = 0; i < p_.n_real; ++i)
    if (!rigid_[p_.body[i]] && (contact_force_[i][0] != 0.0 || contact_force_[i][1] != 0.0))
      contact_work_ += 0.5 * dt * contact_force_[i].dot(v[i] + 0.25 * dt * a[i]);
}

double Simulation::angular_momentum() const {
  const Vec c = case_.sector.center;
  double L = 0.0;
  for (Index i = 0; i < p_.n_real; ++i) {
    const Vec d = p_.x[i] - c;
    L += p_.m[i] * (d[0] * p_.v[i][1] - d[1] * p_.v[i][0]);
  }
  return L;
}

void Simulation::build_faces() {
  face_of_.assign(static_cast<std::size_t>(p_.n_real), -1);
  for (std::size_t k = 0; k < case_.impedance_faces.size(); ++k) {
    const auto& f = case_.impedance_faces[k];
    const auto& b = p_.bodies[static_cast<std::size_t>(f.body)];
    FaceSet fs;
    auto rows = boundary::face_particles(p_, b, f.normal);
    fs.ids = std::move(rows.ids);
    for (const Index i : fs.ids) {
      if (face_of_[i] >= 0)
        throw InputError(case_.path + ": impedance faces '" + case_.impedance_faces[static_cast<std::size_t>(face_of_[i])].name +
                         "' and '" + f.name + "' share particle " + std::to_string(i) + " of body '" + b.name + "'");
      face_of_[i] = static_cast<int>(k);
      // The particle's share of the face: its volume over the row spacing normal to the face.
      fs.area.push_back(p_.m[i] / p_.rho[i] / rows.row_spacing);
      fs.force.push_back(fs.area.back() * boundary::face_traction(f, p_.v[i], t_));
      p_.a[i] += fs.force.back() / p_.m[i];
    }
    faces_.push_back(std::move(fs));
  }
}

Simulation::FaceReading Simulation::face_reading(std::size_t k) const {
  const auto& f = case_.impedance_faces[k];
  const auto& fs = faces_[k];
  Vec F = Vec::Zero(), mv = Vec::Zero();
  double A = 0.0;
  for (std::size_t j = 0; j < fs.ids.size(); ++j) {
    F += fs.force[j];
    mv += fs.area[j] * p_.v[fs.ids[j]];
    A += fs.area[j];
  }
  const Vec t = F / A, v = mv / A;
  return {-t.dot(f.normal), -t.dot(f.tangent), v.dot(f.normal), v.dot(f.tangent)};
}

void Simulation::build_particles() {
  const auto& S = case_.sph;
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
    Vec centroid = Vec::Zero();
    for (const auto& q : pts) {
      p_.add(q.x, spec.density * q.area, spec.density, S.h_over_dx * spec.dx, body_id, spec.material_index,
             group_id);
      centroid += q.x;
    }
    b.end = p_.n_real;
    centroid /= static_cast<double>(pts.size());
    const Vec c0 = spec.has_rotation_center ? spec.rotation_center : centroid;
    rigid_center_.push_back(c0);
    for (Index i = b.begin; i < b.end; ++i) {
      p_.v[i] = spec.velocity + spec.angular_velocity * perp(p_.x[i] - c0);
      p_.stress[i] = spec.initial_stress;
    }
    p_.bodies.push_back(b);
    ++body_id;
  }
  for (const auto& b : p_.bodies)
    std::visit([&](const auto& law) { p_.state.push_back(materials::initial_block(law, b.size())); },
               case_.materials[static_cast<std::size_t>(b.material)].law);
  x0_ = p_.x;
  for (const auto& spec : case_.bodies) rigid_.push_back(spec.motion == io::Motion::rigid ? 1 : 0);
  // A prestress holds stored energy: it is part of the specific internal energy from the start.
  for_body_law(p_, case_.materials, [&](const particles::Body& b, const auto& law) {
    for (Index i = b.begin; i < b.end; ++i)
      p_.e[i] = law.stored_energy(materials::load_state(law, p_, i)) / p_.rho[i];
  });
}

bool Simulation::needs_rebuild(double dt) const {
  const Index n = p_.n_real;
  const double disp = parallel_max(n, [&](Index i) { return (p_.x[i] - x_ref_[i]).norm(); });
  const double speed =
      parallel_max(n, [&](Index i) { return (p_.v[i] + 0.5 * dt * p_.a[i] + force_.xsph[i]).norm(); });
  // Half the skin: two particles moving toward each other may close the gap by twice this.
  return disp + dt * speed > 0.5 * skin_;
}

void Simulation::rebuild_neighbors() {
  wrap_into_cell();
  build_neighbors();
}

void Simulation::wrap_into_cell() {
  if (case_.sector.copies > 1) {
    std::vector<std::vector<Vec>*> more;
    if (force_.xsph.size() == static_cast<std::size_t>(p_.n_real)) more.push_back(&force_.xsph);
    if (load_force_.size() == static_cast<std::size_t>(p_.n_real)) more.push_back(&load_force_);
    if (contact_force_.size() == static_cast<std::size_t>(p_.n_real)) more.push_back(&contact_force_);
    face_crossings_ += boundary::wrap_sector(p_, case_.sector, more);
  } else {
    face_crossings_ += boundary::wrap(p_, case_.periodic);
  }
}

void Simulation::build_neighbors() {
  const double h_max = *std::max_element(p_.h.begin(), p_.h.begin() + p_.n_real);
  const double support = std::visit([](const auto& k) { return std::decay_t<decltype(k)>::support; },
                                    case_.sph.kernel);
  // Contact candidates: within the largest spacing (h / h_over_dx), with margin for compaction.
  const double contact_radius = case_.contact.enabled ? 1.5 * h_max / case_.sph.h_over_dx : 0.0;
  const double band = std::max(support * h_max, contact_radius) + skin_;
  if (case_.sector.copies > 1) boundary::make_sector_ghosts(p_, case_.sector, band);
  else boundary::make_ghosts(p_, case_.periodic, band);
  neighbors::build_kdtree(p_, {support, skin_, contact_radius}, nl_);
  x_ref_.assign(p_.x.begin(), p_.x.begin() + p_.n_real);
  ++rebuilds_;
  prepare();
}

template <class Law>
void Simulation::law_terms(const Law& law, const typename Law::State& st, Index i, double rho) {
  pre_.c[i] = law.bulk_sound_speed(st, rho);
  if constexpr (!wave_speed_reads_energy<Law>)
    if (case_.simulation.dt <= 0) wave_speed_[i] = law.wave_speed(st, rho);  // a fixed step needs none
  if (case_.contact.enabled) {  // of the permanent state: the contact energy is then a function of the positions
    modulus_[i] = law.contact_modulus(st);
    const double rho0 = case_.bodies[static_cast<std::size_t>(p_.body[i])].density;
    spacing_[i] = std::sqrt(p_.m[i] / (rho0 * materials::permanent_compaction(law, st)));
  }
}

void Simulation::prepare(bool with_law_terms) {
  const Index n = p_.size();
  pre_.A.resize(static_cast<std::size_t>(n));
  pre_.R.resize(static_cast<std::size_t>(n));
  pre_.c.resize(static_cast<std::size_t>(n));
  const double eps = case_.sph.art_stress_epsilon;
  parallel_for(n, [&](Index i) {
    const sph::Sym2 s = sph::Sym2::from(p_.stress[i]);
    const double inv_r2 = 1.0 / (p_.rho[i] * p_.rho[i]);
    pre_.A[i] = s * inv_r2;
    pre_.R[i] = eps > 0.0 ? sph::artificial_stress(s, p_.rho[i], eps) : sph::Sym2{};
  });
  const bool contact = case_.contact.enabled;
  if (contact) {
    modulus_.resize(static_cast<std::size_t>(n));
    spacing_.resize(static_cast<std::size_t>(n));
  }
  wave_speed_.resize(static_cast<std::size_t>(p_.n_real));
  if (with_law_terms)
    parallel_by_law(p_, case_.materials, [&](const auto& law, Index b, Index e) {
      for (Index i = b; i < e; ++i) law_terms(law, materials::load_state(law, p_, i), i, p_.rho[i]);
    });
  for (Index k = 0; k < p_.n_ghost(); ++k) {
    pre_.c[p_.n_real + k] = pre_.c[p_.ghost_source[k]];
    if (contact) {
      modulus_[p_.n_real + k] = modulus_[p_.ghost_source[k]];
      spacing_[p_.n_real + k] = spacing_[p_.ghost_source[k]];
    }
  }
}

void Simulation::derive_outputs() {
  parallel_by_law(p_, case_.materials, [&](const auto& law, Index b, Index e) {
    for (Index i = b; i < e; ++i) {
      auto st = materials::load_state(law, p_, i);
      materials::derive_outputs(law, st);
      materials::store_state(law, p_, i, st);
    }
  });
}

double Simulation::next_dt() const {
  const auto& s = case_.simulation;
  if (s.dt > 0) return s.dt;
  const auto& visc = case_.sph.viscosity;
  // Per-thread minima (a min is exact in any order, so the step does not depend on the threads).
  std::vector<double> local(static_cast<std::size_t>(omp_get_max_threads()), std::numeric_limits<double>::infinity());
  parallel_by_law(p_, case_.materials, [&](const auto& law, Index b, Index e) {
    double& dt = local[static_cast<std::size_t>(omp_get_thread_num())];
    for (Index i = b; i < e; ++i) {
      double cl;
      if constexpr (wave_speed_reads_energy<std::decay_t<decltype(law)>>)
        cl = law.wave_speed(materials::load_state(law, p_, i), p_.rho[i]);
      else
        cl = wave_speed_[i];  // prepare()'s or the material update's, of this state and density
      const double c = pre_.c[i];
      // Monaghan (1992): signal speed with the viscous terms; force limit sqrt(h/|a|).
      const double sig = cl + p_.v[i].norm() + 0.6 * (visc.alpha * c + visc.beta * force_.mu_max[i]);
      dt = std::min(dt, p_.h[i] / sig);
      const double an = p_.a[i].norm();
      if (an > 0) dt = std::min(dt, std::sqrt(p_.h[i] / an));
    }
  });
  const double dt = *std::min_element(local.begin(), local.end());
  return s.cfl * dt;
}

void Simulation::set_rigid(double t, bool positions) {
  for (std::size_t bi = 0; bi < case_.bodies.size(); ++bi) {
    const auto& spec = case_.bodies[bi];
    if (spec.motion != io::Motion::rigid) continue;
    const auto& b = p_.bodies[bi];
    const Vec c0 = rigid_center_[bi];
    const double th = spec.angular_velocity * t;
    MatD Rm;
    Rm << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    const Vec ct = c0 + spec.velocity * t;
    for (Index i = b.begin; i < b.end; ++i) {
      const Vec xi = ct + Rm * (x0_[i] - c0);
      if (positions) p_.x[i] = xi;
      p_.v[i] = spec.velocity + spec.angular_velocity * perp(xi - ct);
    }
  }
}

void Simulation::update_materials(double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  // A law that fails (no admissible return) says so in its Status and its particle keeps its
  // state: the lowest failing particle is kept, whatever the thread count, and reported with its
  // step after the loop, with the law's message for that particle's state.
  Index failed = p_.n_real;
  auto rates = [&](Index i, Mat3& D, Mat3& W) {
    const Mat3 L3 = embed(kin_.L[i]);
    D = 0.5 * (L3 + L3.transpose());
    W = 0.5 * (L3 - L3.transpose());
  };
  dynamic_by_law(p_, case_.materials, [&](const auto& law, Index b, Index e) {
    for (Index i = b; i < e; ++i) {
      Mat3 D, W;
      rates(i, D, W);
      auto r = law.update(materials::load_state(law, p_, i), D, W, dt);
      if (!r.ok()) {
#pragma omp critical(gransph_material_failure)
        failed = std::min(failed, i);
        continue;
      }
      materials::store_state(law, p_, i, r.state);
      // The inputs as load_state would read them after the step's continuity update, so the
      // terms equal prepare()'s from the stored state.
      const double rho = p_.rho[i] + dt * kin_.drho[i];
      if constexpr (requires { r.state.density; }) r.state.density = rho;
      if constexpr (requires { r.state.energy; }) r.state.energy = p_.e[i];
      law_terms(law, r.state, i, rho);
    }
  });
  material_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (failed < p_.n_real) {
    std::string why;
    const auto& body = p_.bodies[static_cast<std::size_t>(p_.body[failed])];
    std::visit(
        [&](const auto& law) {
          Mat3 D, W;
          rates(failed, D, W);
          why = materials::failure_message(law, materials::load_state(law, p_, failed), D, W, dt);
        },
        case_.materials[static_cast<std::size_t>(body.material)].law);
    throw NumericalError(particle_at(failed) + ": the material update failed: " + why);
  }
}

double Simulation::step() {
  const double dt = next_dt();
  if (!(dt > dt_floor_) || !std::isfinite(dt)) {
    std::ostringstream m;
    m << "step " << step_ << ", t = " << t_ << " s: time step " << dt << " s collapsed below "
      << (case_.simulation.dt_min > 0 ? "dt_min = " : "1e-3 x the first step = ") << dt_floor_ << " s";
    throw NumericalError(m.str());
  }
  if (needs_rebuild(dt)) rebuild_neighbors();
  const Index n = p_.n_real;
  const char* rigid = rigid_.data();  // per body
  x_old_.resize(static_cast<std::size_t>(n));
  A_old_.resize(static_cast<std::size_t>(n));

  // The faces' work in the opening kick: its force times the kick's mean velocity v^n + dt/4 a^n.
  for (const auto& fs : faces_)
    for (std::size_t j = 0; j < fs.ids.size(); ++j) {
      const Index i = fs.ids[j];
      boundary_work_ += 0.5 * dt * fs.force[j].dot(p_.v[i] + 0.25 * dt * p_.a[i]);
    }
  kick_work(dt, p_.v);  // v^n, a^n
  // Kick to the half step and drift to the mid-step configuration.
  parallel_for(n, [&](Index i) {
    x_old_[i] = p_.x[i];
    if (rigid[p_.body[i]]) return;
    p_.v[i] += 0.5 * dt * p_.a[i];
    p_.x[i] = x_old_[i] + 0.5 * dt * (p_.v[i] + force_.xsph[i]);
  });
  set_rigid(t_ + 0.5 * dt, true);
  p_.refresh_ghosts();

  sph::kinematics_pass(p_, nl_, case_.sph, kin_);

  // Material update with the mid-step rate of deformation and spin; continuity; drift to the end.
  update_materials(dt);
  parallel_for(n, [&](Index i) {
    A_old_[i] = pre_.A[i];
    p_.rho[i] += dt * kin_.drho[i];
    if (!rigid[p_.body[i]]) p_.x[i] = x_old_[i] + dt * (p_.v[i] + force_.xsph[i]);
  });
  set_rigid(t_ + dt, true);
  set_rigid(t_ + 0.5 * dt, false);  // the force pass sees the half-step velocity everywhere
  p_.refresh_ghosts();
  prepare(false);  // the law terms came with the update

  sph::force_pass(p_, nl_, case_.sph, pre_, force_);
  // Contact and pressure loads at the end-of-step configuration (the time t + dt), explicit in
  // the closing kick; their work is counted over both half kicks like the faces'.
  const bool external = case_.sph.surface_normals;
  if (external) {
    external_forces(t_ + dt);
    parallel_for(n, [&](Index i) { force_.a[i] += (load_force_[i] + contact_force_[i]) / p_.m[i]; });
  }
  if (external) v_half_.assign(p_.v.begin(), p_.v.begin() + n);  // for the closing kick's work
  // Energy: e^{n+1} = e^n + dt [ (A^n + A^{n+1})/2 : G + heat ], the heat of viscosity and
  // artificial stress from the force pass; then the closing kick.
  parallel_for(n, [&](Index i) {
    p_.e[i] += dt * ((A_old_[i] + pre_.A[i]) * 0.5).ddot(kin_.G[i]) + dt * force_.heat[i];
    p_.a[i] = force_.a[i];
    if (!rigid[p_.body[i]] && face_of_[i] < 0) p_.v[i] += 0.5 * dt * p_.a[i];
  });
  // Face particles: the closing kick with the face force implicit in v^{n+1}.
  for (std::size_t k = 0; k < faces_.size(); ++k) {
    const auto& f = case_.impedance_faces[k];
    auto& fs = faces_[k];
    for (std::size_t j = 0; j < fs.ids.size(); ++j) {
      const Index i = fs.ids[j];
      const Vec vh = p_.v[i];
      const Vec v = boundary::implicit_face_kick(f, vh, force_.a[i], fs.area[j], p_.m[i], dt, t_ + dt);
      fs.force[j] = fs.area[j] * boundary::face_traction(f, v, t_ + dt);
      p_.a[i] = force_.a[i] + fs.force[j] / p_.m[i];
      boundary_work_ += 0.5 * dt * fs.force[j].dot(0.5 * (vh + v));
      p_.v[i] = v;
    }
  }
  if (external) {
    // Closing kick: v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}, so its mean velocity is v^{n+1/2} + dt/4 a.
    kick_work(dt, v_half_);
  }
  t_ += dt;
  ++step_;
  set_rigid(t_, false);
  check_finite();
  if (step_ % 10 == 0) check_energy_balance();
  return dt;
}

void Simulation::set_plausibility_reference() {
  // The scales of the guards, from the state the case starts in (so a restored run, built from
  // the same case, has the same ones).
  c_ref_ = 0.0;
  v_ref_ = 0.0;
  for_body_law(p_, case_.materials, [&](const particles::Body& b, const auto& law) {
    for (Index i = b.begin; i < b.end; ++i) {
      c_ref_ = std::max(c_ref_, law.wave_speed(materials::load_state(law, p_, i), p_.rho[i]));
      v_ref_ = std::max(v_ref_, p_.v[i].norm());
    }
  });
  energy0_ = deformable_energy().total();
  // The balance closes when every force on the deformable bodies is counted: faces, loads and
  // contact are; the SPH forces of a rigid body in a deformable body's group (a piston pushing
  // the powder column) are not, so there the energy guard is off.
  balance_closed_ = true;
  for (std::size_t a = 0; a < p_.bodies.size(); ++a)
    for (std::size_t b = 0; b < p_.bodies.size(); ++b)
      if (rigid_[a] && !rigid_[b] && p_.bodies[a].group == p_.bodies[b].group) balance_closed_ = false;
}

Simulation::DeformableEnergy Simulation::deformable_energy() const {
  DeformableEnergy d;  // serial sums: the same in any thread count
  for (Index i = 0; i < p_.n_real; ++i)
    if (!rigid_[p_.body[i]]) {
      d.kinetic += 0.5 * p_.m[i] * p_.v[i].squaredNorm();
      d.internal += p_.m[i] * p_.e[i];
      d.abs_internal += p_.m[i] * std::abs(p_.e[i]);
    }
  return d;
}

void Simulation::check_energy_balance() {
  if (!balance_closed_) return;
  const double limit = case_.guards.energy_balance;
  const DeformableEnergy d = deformable_energy();
  const double work = boundary_work_ + contact_work_;
  const double scale = std::abs(energy0_) + std::abs(boundary_work_) + std::abs(contact_work_) + d.kinetic + d.abs_internal;
  if (!(scale > 0.0)) return;
  const double E = d.total();
  const double error = std::abs(E - energy0_ - work) / scale;
  plausibility_.energy_balance = std::max(plausibility_.energy_balance, error);
  if (limit > 0.0 && error > limit) {
    std::ostringstream m;
    m << "step " << step_ << ", t = " << t_ << " s: the energy balance is off by " << error
      << " of its scale (key 'guards.energy_balance' = " << limit << "): the bodies hold " << E << " J/m, they started with "
      << energy0_ << " J/m and the faces, loads and contact did " << work << " J/m of work";
    throw NumericalError(m.str());
  }
}

void Simulation::check_finite() {
  const Index n = p_.n_real;
  const auto& g = case_.guards;
  // Plausibility (case [guards]): a speed no wave could carry, an internal energy that cannot
  // be negative. Rigid bodies move as imposed.
  const double v_max = g.speed_factor > 0 ? g.speed_factor * (c_ref_ + v_ref_) : HUGE_VAL;
  const double e_min = g.negative_energy > 0 ? -g.negative_energy * c_ref_ * c_ref_ : -HUGE_VAL;
  const char* rigid = rigid_.data();
  Index bad = n, fast = n, cold = n;
  double v_top = 0.0, e_low = HUGE_VAL;
#pragma omp parallel reduction(min : bad, fast, cold, e_low) reduction(max : v_top)
  {
    const auto [b, e] = thread_block(n);
    for (Index i = b; i < e; ++i) {
      const bool ok = p_.x[i].allFinite() && p_.v[i].allFinite() && p_.a[i].allFinite() && std::isfinite(p_.rho[i]) &&
                      std::isfinite(p_.e[i]) && p_.stress[i].allFinite() && p_.rho[i] > 0.0;
      if (!ok) bad = std::min(bad, i);
      if (rigid[p_.body[i]]) continue;
      const double v = p_.v[i].norm();
      v_top = std::max(v_top, v);
      e_low = std::min(e_low, p_.e[i]);
      if (v > v_max) fast = std::min(fast, i);
      if (p_.e[i] < e_min) cold = std::min(cold, i);
    }
  }
  if (c_ref_ > 0.0 && std::isfinite(v_top) && std::isfinite(e_low)) {
    plausibility_.speed = std::max(plausibility_.speed, v_top / (c_ref_ + v_ref_));
    plausibility_.energy = std::min(plausibility_.energy, e_low / (c_ref_ * c_ref_));
  }
  // The laws' own state (eta, mu, gamma1, temperature, ...): the first NaN of any field (an
  // infinity can be meant: a yield function far off its surface reports -inf).
  std::string state_field;
  for (std::size_t k = 0; k < p_.bodies.size(); ++k) {
    const auto& blk = p_.state[k];
    const Index begin = p_.bodies[k].begin;
    for (std::size_t f = 0; f < blk.fields.size(); ++f) {
      const auto& a = blk.fields[f];
      for (std::size_t j = 0; j < a.size() && begin + static_cast<Index>(j) < bad; ++j)
        if (std::isnan(a[j])) {
          bad = begin + static_cast<Index>(j);
          state_field = blk.names[f];
          break;
        }
    }
  }
  if (bad == n && (fast < n || cold < n)) {
    std::ostringstream m;
    const Index i = std::min(fast, cold);
    m << particle_at(i);
    if (i == fast)
      m << " moves at " << p_.v[i].norm() << " m/s, faster than key 'guards.speed_factor' = " << g.speed_factor
        << " x (the largest initial wave speed " << c_ref_ << " m/s + the largest initial speed " << v_ref_
        << " m/s) = " << v_max << " m/s";
    else
      m << " has a specific internal energy of " << p_.e[i] << " J/kg, below -(key 'guards.negative_energy' = "
        << g.negative_energy << ") x c_ref^2 = " << e_min << " J/kg (c_ref = " << c_ref_ << " m/s)";
    m << ": the run has gone unstable (a smaller cfl or more artificial viscosity may hold it)";
    throw NumericalError(m.str());
  }
  if (bad == n) return;
  const Index i = bad;
  const std::string what = !p_.x[i].allFinite()       ? "position"
                           : !p_.v[i].allFinite()     ? "velocity"
                           : !p_.a[i].allFinite()     ? "acceleration"
                           : !p_.stress[i].allFinite() ? "stress"
                           : !std::isfinite(p_.rho[i]) ? "density"
                           : !(p_.rho[i] > 0.0)        ? "density (not positive)"
                           : !std::isfinite(p_.e[i])   ? "internal energy"
                                                       : "state field '" + state_field + "' (NaN)";
  throw NumericalError(particle_at(i) + " has a non-finite " + what);
}

std::string Simulation::particle_at(Index i) const {
  std::ostringstream m;
  m << "step " << step_ << ", t = " << t_ << " s: particle " << i << " of body '"
    << p_.bodies[static_cast<std::size_t>(p_.body[i])].name << "' at (" << p_.x[i][0] << ", " << p_.x[i][1] << ") m";
  return m.str();
}

analysis::Energies Simulation::energies() const {
  analysis::Energies E;
  const Index n = p_.n_real;
  // Serial sums: the histories are then identical whatever the thread count.
  double kin = 0, internal = 0, px = 0, py = 0;
  for (Index i = 0; i < n; ++i) {
    kin += 0.5 * p_.m[i] * p_.v[i].squaredNorm();
    internal += p_.m[i] * p_.e[i];
    px += p_.m[i] * p_.v[i][0];
    py += p_.m[i] * p_.v[i][1];
  }
  double strain = 0.0;
  for_body_law(p_, case_.materials, [&](const particles::Body& b, const auto& law) {
    double s = 0.0;
    for (Index i = b.begin; i < b.end; ++i)
      s += p_.m[i] / p_.rho[i] * law.stored_energy(materials::load_state(law, p_, i));
    strain += s;
  });
  E.kinetic = kin;
  E.strain = strain;
  E.internal = internal - strain;
  E.momentum = Vec(px, py);
  return E;
}

}  // namespace gransph::solver
