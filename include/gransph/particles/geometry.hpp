#pragma once
// Geometry builders: fill a shape with particles on a lattice of spacing dx. Each point carries
// the area it represents (its mass is density * area per unit thickness in plane strain).
#include <string_view>
#include <variant>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles {

struct Rectangle {
  Vec lower, upper;
};
struct Disc {
  Vec center;
  double radius;
};
struct Annulus {
  Vec center;
  double inner_radius, outer_radius;
};
/// Annular sector between polar angles start_angle < end_angle (rad, from +x, counter-clockwise).
struct AnnularSector {
  Vec center;
  double inner_radius, outer_radius, start_angle, end_angle;
};

using Shape = std::variant<Rectangle, Disc, Annulus, AnnularSector>;

/// square: points on (i + 1/2) dx from a rectangle's lower corner, or, for a round shape, on the
/// offsets k dx - outer from its centre, kept when inner <= r < outer (PySPH's convention);
/// polar: rings of radius inner + (k + 1/2) dr, dr = (outer - inner)/round((outer - inner)/dx),
/// each with round(arc/dx) equally spaced points (conforms to circular boundaries).
enum class Lattice { square, polar };

/// Where each row of a polar lattice starts, in units of its angular step dtheta from the start
/// angle (cases/README.md "Particle lattices"):
/// - aligned: 1/2 in every row. Mirror symmetric (no net torque from the SPH stress forces),
///   but every row starts at the same angle: a radial column of particles lined up there and
///   wherever the rows' steps come back into step (a moire that seeds shear bands).
/// - golden: frac(1/2 + k/phi) in row k. No two rows line up; but every row is shifted the same
///   way from the one below, so a wedge of a few points per row is chiral (anisotropic stress
///   then gives a net torque, and bands of one sense are favoured).
/// - scattered: a fixed hash of k in [0, 1). No lines; offsets of random sign, so the
///   chirality averages out (not exactly: a realisation has some).
/// - mirrored: 0 or 1/2 by a fixed hash of k. Exactly mirror symmetric (offsets 0 or 1/2, no
///   torque, no sense favoured) and no column of lined-up rows.
enum class RowPhase { aligned, golden, scattered, mirrored };

struct PolarRows {
  RowPhase phase = RowPhase::aligned;
  /// Each row's point count is a multiple of this: the lattice is then invariant under a
  /// rotation by span/groups, i.e. a full ring is `groups` copies of one sector's lattice.
  int groups = 1;
};

struct LatticePoint {
  Vec x;
  double area;  ///< m^2
};

std::vector<LatticePoint> fill(const Shape& shape, double dx, Lattice lattice, const PolarRows& rows = {});

/// The start of polar row k in units of its angular step, in [0, 1).
double row_phase(RowPhase phase, Index k);

/// How deep x lies inside the shape, m: the distance to its nearest edge, positive inside and
/// negative outside (exact inside; outside, a lower bound on the distance is not needed: only
/// the sign is used there).
double depth_inside(const Shape& shape, const Vec& x);

/// Area of the shape itself (m^2), to compare with the sum of particle areas.
double area(const Shape& shape);

}  // namespace gransph::particles
