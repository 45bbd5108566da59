#pragma once
// Particles as a structure of arrays. Real particles occupy [0, n_real); ghost particles (images
// for periodic faces) follow and are refreshed from their sources every stage. Bodies are index
// ranges of real particles; per-material state lives in per-body blocks (`StateBlock`).
#include <cstdint>
#include <string>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles {

/// Per-particle flag bits.
enum Flag : std::uint8_t {
  kGhost = 1u << 0,    ///< image of another particle; not integrated, not written
  kSurface = 1u << 1,  ///< on a free surface (set by the geometry builder or a surface detector)
  kRigid = 1u << 2,    ///< of a body in imposed rigid motion: not integrated, takes no force
};

/// Rigid map from a real particle to its ghost image: x_g = Q x_s + shift, v_g = Q v_s,
/// sigma_g = Q sigma_s Q^T (Q is the identity for translational periodicity).
struct GhostTransform {
  MatD Q = MatD::Identity();
  Vec shift = Vec::Zero();
};

/// A body: a contiguous range of real particles with one material.
struct Body {
  std::string name;
  Index begin = 0, end = 0;  ///< [begin, end)
  int material = 0;          ///< index into the simulation's material list
  int group = 0;             ///< SPH interaction group: SPH sums run only within a group
  double dx = 0.0;           ///< initial particle spacing, m
  bool rigid = false;        ///< its motion is imposed (the case's motion = "rigid")
  Vec center = Vec::Zero();  ///< its initial centre of rotation (its centroid unless the case gives one), m
  Index size() const { return end - begin; }
};

/// Named scalar state fields of one body's material law, one array per field (SoA), indexed by
/// (particle - body.begin). Filled by the law (e.g. the granular state eta, mu, gamma1, ...).
struct StateBlock {
  std::vector<std::string> names;
  std::vector<std::vector<double>> fields;
  double* field(const std::string& n);
  const double* field(const std::string& n) const;
};

struct ParticleSet {
  std::vector<Vec> x;         ///< position, m
  std::vector<Vec> v;         ///< velocity, m/s
  std::vector<Vec> a;         ///< acceleration, m/s^2
  std::vector<double> m;      ///< mass, kg (per unit thickness in plane strain: kg/m)
  std::vector<double> rho;    ///< density, kg/m^3
  std::vector<double> h;      ///< smoothing length, m
  std::vector<double> e;      ///< specific internal energy, J/kg
  std::vector<Mat3> stress;   ///< Cauchy stress, Pa, symmetric, tension positive
  std::vector<int> body;      ///< body index
  std::vector<int> material;  ///< material index
  std::vector<int> group;     ///< SPH interaction group (copied from the body)
  std::vector<std::uint8_t> flags;

  Index n_real = 0;                             ///< real particles are [0, n_real)
  std::vector<Index> ghost_source;              ///< for ghost k (index n_real + k): its real source particle
  std::vector<GhostTransform> ghost_transform;  ///< for ghost k: the map from its source

  std::vector<Body> bodies;
  std::vector<StateBlock> state;  ///< one block per body

  Index size() const { return static_cast<Index>(x.size()); }
  Index n_ghost() const { return size() - n_real; }

  /// Append one real particle (only before ghosts exist). Returns its index.
  Index add(const Vec& pos, double mass, double density, double smoothing, int body_id, int mat_id, int group_id);
  /// Resize every per-particle array to n (used for ghosts: arrays grow past n_real).
  void resize(Index n);
  /// Drop all ghosts.
  void clear_ghosts();
  /// Append a ghost of real particle `source` under transform `t` (fields filled by refresh).
  void add_ghost(Index source, const GhostTransform& t);
  /// Copy every field of each ghost from its source through its transform.
  void refresh_ghosts();
};

}  // namespace gransph::particles
