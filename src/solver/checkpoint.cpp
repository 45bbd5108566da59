// Simulation::save / restore: the state a run carries from one step to the next. What is not
// here is recomputed from the case (the particle set's layout, masses' bodies, rigid-body
// references, faces' particles and areas) or within every step before it is used (kinematic
// rates, prepared stress factors, normals): restoring then stepping repeats the saved run's
// arithmetic exactly.
#include <string>

#include "gransph/solver/simulation.hpp"

namespace gransph::solver {

namespace {
constexpr std::uint64_t kSimulationTag = 0x31534d4953535247ull;  // "GRSSIMS1"
}

void Simulation::save(io::BinaryWriter& w) const {
  const auto n = static_cast<std::size_t>(p_.n_real);
  w.put(kSimulationTag);
  w.put<std::uint64_t>(n);
  w.put<std::uint64_t>(p_.bodies.size());
  for (const auto& b : p_.bodies) {
    w.put<std::int64_t>(b.begin);
    w.put<std::int64_t>(b.end);
  }
  w.put(t_);
  w.put<std::int64_t>(step_);
  w.put<std::int64_t>(rebuilds_);
  w.put(boundary_work_);
  w.put(contact_work_);
  w.put(closest_contact_);
  w.put(dt_floor_);
  w.put_prefix(p_.x, n);
  w.put_prefix(p_.v, n);
  w.put_prefix(p_.a, n);
  w.put_prefix(p_.m, n);
  w.put_prefix(p_.rho, n);
  w.put_prefix(p_.h, n);
  w.put_prefix(p_.e, n);
  w.put_prefix(p_.stress, n);
  w.put_prefix(p_.flags, n);
  for (const auto& blk : p_.state) {
    w.put<std::uint64_t>(blk.fields.size());
    for (std::size_t k = 0; k < blk.fields.size(); ++k) {
      w.put(blk.names[k]);
      w.put(blk.fields[k]);
    }
  }
  w.put(x_ref_);
  w.put_prefix(force_.xsph, n);
  w.put_prefix(force_.mu_max, n);
  w.put(load_force_);
  w.put(contact_force_);
  loads_.save(w);
  faces_.save(w);
}

void Simulation::restore(io::BinaryReader& r) {
  const auto n = static_cast<std::size_t>(p_.n_real);
  if (r.get<std::uint64_t>("tag") != kSimulationTag) r.fail("tag", "is not a gransph simulation state");
  const auto n_saved = r.get<std::uint64_t>("particles");
  if (n_saved != n)
    r.fail("particles", "holds " + std::to_string(n_saved) + " particles; the case makes " + std::to_string(n) +
                            " (the case file or its overrides changed since the checkpoint)");
  if (r.get<std::uint64_t>("bodies") != p_.bodies.size()) r.fail("bodies", "does not match the case's bodies");
  for (const auto& b : p_.bodies) {
    const auto begin = r.get<std::int64_t>("body range"), end = r.get<std::int64_t>("body range");
    if (begin != b.begin || end != b.end) r.fail("body range", "of body '" + b.name + "' does not match the case");
  }
  t_ = r.get<double>("time");
  step_ = r.get<std::int64_t>("step");
  const long rebuilds = r.get<std::int64_t>("rebuilds");
  boundary_work_ = r.get<double>("boundary_work");
  contact_work_ = r.get<double>("contact_work");
  closest_contact_ = r.get<double>("closest_contact");
  dt_floor_ = r.get<double>("dt_floor");
  p_.clear_ghosts();
  r.get_prefix(p_.x, n, "x");
  r.get_prefix(p_.v, n, "v");
  r.get_prefix(p_.a, n, "a");
  r.get_prefix(p_.m, n, "m");
  r.get_prefix(p_.rho, n, "rho");
  r.get_prefix(p_.h, n, "h");
  r.get_prefix(p_.e, n, "e");
  r.get_prefix(p_.stress, n, "stress");
  r.get_prefix(p_.flags, n, "flags");
  for (std::size_t b = 0; b < p_.state.size(); ++b) {
    auto& blk = p_.state[b];
    const auto k_saved = r.get<std::uint64_t>("state fields");
    if (k_saved != blk.fields.size())
      r.fail("state fields", "of body '" + p_.bodies[b].name + "' do not match its law");
    for (std::size_t k = 0; k < blk.fields.size(); ++k) {
      if (r.get_string("state name") != blk.names[k])
        r.fail("state name", "of body '" + p_.bodies[b].name + "' differs from its law's field '" + blk.names[k] + "'");
      r.get_prefix(blk.fields[k], blk.fields[k].size(), blk.names[k].c_str());
    }
  }
  x_ref_ = r.get_vector<Vec>("x_ref");
  if (x_ref_.size() != n) r.fail("x_ref", "does not hold one position per particle");
  r.get_prefix(force_.xsph, n, "xsph");
  r.get_prefix(force_.mu_max, n, "mu_max");
  r.get_prefix(load_force_, n, "load_force");
  r.get_prefix(contact_force_, n, "contact_force");
  loads_.restore(r, p_.n_real);
  faces_.restore(r);
  if (!r.at_end()) r.fail("end", "is followed by bytes the simulation state does not hold");

  // The neighbour list (and with it the ghosts and the pair order) as the saved run built it: at
  // the reference positions, where the saved run had just wrapped every particle into the
  // sector or periodic box. No wrap here: a particle that the wrap left on a sector face can
  // test as just outside it (round-off), and wrapping it again would rotate its restored
  // velocity, acceleration and stress while its position is put back unrotated.
  std::vector<Vec> x_now(p_.x.begin(), p_.x.begin() + p_.n_real);
  std::copy(x_ref_.begin(), x_ref_.end(), p_.x.begin());
  build_neighbors();
  std::copy(x_now.begin(), x_now.end(), p_.x.begin());
  p_.refresh_ghosts();  // positions, velocities, stresses and surface flags of the images
  prepare();
  rebuilds_ = rebuilds;
}

}  // namespace gransph::solver
