// The Simulation's step (the scheme of simulation.hpp), its neighbour rebuilds, the prepared
// per-particle factors of the passes, the external forces and the material update. Set-up is in
// setup.cpp, diagnostics and guards in diagnostics.cpp, checkpoints in checkpoint.cpp.
#include "gransph/solver/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "gransph/boundary/impedance.hpp"
#include "gransph/boundary/periodic.hpp"
#include "gransph/contact/contact.hpp"
#include "gransph/core/error.hpp"
#include "gransph/core/parallel.hpp"

#include "by_law.hpp"

namespace gransph::solver {
using namespace detail;

Simulation::Simulation(io::Case c) : case_(std::move(c)), sph_(case_.sph) {
  sph_.surface_normals = case_.contact.enabled || !case_.pressure_loads.empty();
  sph_.time_step_limit = case_.simulation.dt <= 0;  // a fixed step reads no mu_max
  build_particles();
  skin_ = case_.skin_over_h * *std::max_element(p_.h.begin(), p_.h.end());
  rebuild_neighbors();
  force_.resize(p_.n_real);
  kin_.resize(p_.n_real);
  p_.a.assign(static_cast<std::size_t>(p_.size()), Vec::Zero());
  sph::force_pass(p_, nl_, sph_, pre_, force_, p_.a);
  faces_ = boundary::ImpedanceFaces(case_.impedance_faces, p_, t_, case_.path);
  faces_.add_accelerations(p_, p_.a);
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
  if (!sph_.surface_normals) return;
  sph::kinematics_pass(p_, nl_, sph_, kin_);
  external_forces(t_);  // the contact's (the pressure loads are still empty)
  const auto surface = boundary::find_surface(p_, nl_, kin_.normal);
  loads_ = boundary::PressureLoads(case_.pressure_loads, p_, surface, kin_.normal, case_.path);
  external_forces(t_);
  for (Index i = 0; i < p_.n_real; ++i) p_.a[i] += (load_force_[i] + contact_force_[i]) / p_.m[i];
}

void Simulation::external_forces(double t) {
  const Index n = p_.n_real;
  if (case_.contact.enabled) {
    closest_contact_ = std::min(closest_contact_, contact::contact_forces(p_, nl_, kin_.normal, modulus_, spacing_,
                                                                          case_.contact, contact_force_));
    // A particle in contact drifts with its own velocity, without XSPH: the contact force is a
    // function of the positions, and its work on the particle is F.v only if the particle moves
    // by v (with XSPH the foot of a Taylor bar ran into the anvil faster than it moved, and the
    // contact gave back energy it had never taken: +537 J/m of 30,307 J/m by 3 us).
    if (force_.xsph.size() >= static_cast<std::size_t>(n))
      for (Index i = 0; i < n; ++i)
        if (contact_force_[i] != Vec::Zero()) force_.xsph[i] = Vec::Zero();
  }
  loads_.forces(p_, nl_, kin_.normal, t, load_force_);
}

void Simulation::kick_work(double dt, const std::vector<Vec>& v) {
  // Serial sums: the same in any thread count.
  const auto& a = p_.a;
  loads_.add_kick_work(load_force_, v, a, dt, boundary_work_);
  if (!case_.contact.enabled) return;
  // A rigid body's particles do not take their force (their motion is imposed): no work on them.
  for (Index i = 0; i < p_.n_real; ++i)
    if (!(p_.flags[i] & particles::kRigid) && contact_force_[i] != Vec::Zero())
      contact_work_ += 0.5 * dt * contact_force_[i].dot(v[i] + 0.25 * dt * a[i]);
}

bool Simulation::needs_rebuild(double dt) const {
  const Index n = p_.n_real;
  const double disp = parallel_max(n, [&](Index i) { return (p_.x[i] - x_ref_[i]).norm(); });
  const double speed = parallel_max(n, [&](Index i) { return (p_.v[i] + 0.5 * dt * p_.a[i] + force_.xsph[i]).norm(); });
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
  }
  // A 3D sector may also be periodic along its axis, z.
  face_crossings_ += boundary::wrap(p_, case_.periodic);
}

void Simulation::build_neighbors() {
  const double h_max = *std::max_element(p_.h.begin(), p_.h.begin() + p_.n_real);
  const double support = kernel_support();
  // Contact candidates: within the largest spacing (h / h_over_dx), with margin for compaction.
  const double contact_radius = case_.contact.enabled ? 1.5 * h_max / sph_.h_over_dx : 0.0;
  // The ghosts reach as far as the SPH sums, the contact candidates and the nonlocal averages.
  const double band = std::max({support * h_max, contact_radius, nonlocal_reach(h_max)}) + skin_;
  const bool sector = case_.sector.copies > 1;
  if (sector) boundary::make_sector_ghosts(p_, case_.sector, band);
  if (!sector || !case_.periodic.empty()) boundary::make_ghosts(p_, case_.periodic, band, sector);
  neighbors::build_kdtree(p_, {support, skin_, contact_radius}, nl_);
  build_nonlocal();
  x_ref_.assign(p_.x.begin(), p_.x.begin() + p_.n_real);
  ++rebuilds_;
  prepare();
}

template <class Law>
void Simulation::law_terms(const Law& law, const typename Law::State& st, Index i, double rho) {
  // A law that evaluates its moduli for each of the three gives them together (elastic_terms).
  struct {
    double bulk, wave, modulus;
  } t{};
  if constexpr (requires { law.elastic_terms(st, rho); }) {
    const auto e = law.elastic_terms(st, rho);
    t = {e.bulk_sound_speed, e.wave_speed, e.contact_modulus};
  }
  constexpr bool together = requires { law.elastic_terms(st, rho); };
  pre_.c[i] = together ? t.bulk : law.bulk_sound_speed(st, rho);
  if constexpr (!wave_speed_reads_energy<Law>)
    if (case_.simulation.dt <= 0)
      wave_speed_[i] = together ? t.wave : law.wave_speed(st, rho);  // a fixed step needs none
  if (case_.contact.enabled) {  // of the permanent state: the contact energy is then a function of the positions
    modulus_[i] = together ? t.modulus : law.contact_modulus(st);
    const double rho0 = case_.bodies[static_cast<std::size_t>(p_.body[i])].density;
    spacing_[i] = cell_side(p_.m[i] / (rho0 * materials::permanent_compaction(law, st)));
  }
}

void Simulation::prepare(bool with_law_terms) {
  const Index n = p_.size();
  pre_.A.resize(static_cast<std::size_t>(n));
  pre_.R.resize(static_cast<std::size_t>(n));
  pre_.c.resize(static_cast<std::size_t>(n));
  const double eps = sph_.art_stress_epsilon;
  parallel_for(n, [&](Index i) {
    const sph::SymD s = sph::SymD::from(p_.stress[i]);
    const double inv_r2 = 1.0 / (p_.rho[i] * p_.rho[i]);
    pre_.A[i] = s * inv_r2;
    pre_.R[i] = eps > 0.0 ? sph::artificial_stress(s, p_.rho[i], eps) : sph::SymD{};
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
  const auto& visc = sph_.viscosity;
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
  for (std::size_t bi = 0; bi < p_.bodies.size(); ++bi) {
    const auto& b = p_.bodies[bi];
    if (!b.rigid) continue;
    const auto& spec = case_.bodies[bi];
    const Vec c0 = b.center;
    const MatD Rm = spin_rotation(spec.angular_velocity, t);
    const Vec ct = c0 + spec.velocity * t;
    for (Index i = b.begin; i < b.end; ++i) {
      const Vec xi = ct + Rm * (x0_[i] - c0);
      if (positions) p_.x[i] = xi;
      p_.v[i] = spec.velocity + spin_velocity(spec.angular_velocity, xi - ct);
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
  const std::uint8_t* flags = p_.flags.data();
  const auto rigid = [flags](Index i) { return (flags[i] & particles::kRigid) != 0; };
  x_old_.resize(static_cast<std::size_t>(n));
  A_old_.resize(static_cast<std::size_t>(n));

  // The faces' work in the opening kick: its force times the kick's mean velocity v^n + dt/4 a^n.
  faces_.add_opening_work(p_, dt, boundary_work_);
  kick_work(dt, p_.v);  // v^n, a^n
  // Kick to the half step and drift to the mid-step configuration.
  parallel_for(n, [&](Index i) {
    x_old_[i] = p_.x[i];
    if (rigid(i)) return;
    p_.v[i] += 0.5 * dt * p_.a[i];
    p_.x[i] = x_old_[i] + 0.5 * dt * (p_.v[i] + force_.xsph[i]);
  });
  set_rigid(t_ + 0.5 * dt, true);
  p_.refresh_ghosts();

  sph::kinematics_pass(p_, nl_, sph_, kin_);
  nonlocal_averages();  // of the state at the step's start, at the mid-step positions

  // Material update with the mid-step rate of deformation and spin; continuity; drift to the end.
  update_materials(dt);
  parallel_for(n, [&](Index i) {
    A_old_[i] = pre_.A[i];
    p_.rho[i] += dt * kin_.drho[i];
    if (!rigid(i)) p_.x[i] = x_old_[i] + dt * (p_.v[i] + force_.xsph[i]);
  });
  set_rigid(t_ + dt, true);
  set_rigid(t_ + 0.5 * dt, false);  // the force pass sees the half-step velocity everywhere
  p_.refresh_ghosts();
  prepare(false);  // the law terms came with the update

  sph::force_pass(p_, nl_, sph_, pre_, force_, p_.a);  // a^{n+1} of the SPH sums
  // Contact and pressure loads at the end-of-step configuration (the time t + dt), explicit in
  // the closing kick; their work is counted over both half kicks like the faces'.
  const bool external = sph_.surface_normals;
  if (external) {
    external_forces(t_ + dt);
    parallel_for(n, [&](Index i) { p_.a[i] += (load_force_[i] + contact_force_[i]) / p_.m[i]; });
  }
  if (external) v_half_.assign(p_.v.begin(), p_.v.begin() + n);  // for the closing kick's work
  // Energy: e^{n+1} = e^n + dt [ (A^n + A^{n+1})/2 : G + heat ], the heat of viscosity and
  // artificial stress from the force pass; then the closing kick.
  parallel_for(n, [&](Index i) {
    p_.e[i] += dt * ((A_old_[i] + pre_.A[i]) * 0.5).ddot(kin_.G[i]) + dt * force_.heat[i];
    if (!rigid(i) && !faces_.holds(i)) p_.v[i] += 0.5 * dt * p_.a[i];
  });
  // Face particles: the closing kick with the face force implicit in v^{n+1}.
  faces_.closing_kick(p_, dt, t_ + dt, boundary_work_);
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

}  // namespace gransph::solver
