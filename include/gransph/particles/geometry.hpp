#pragma once
// Geometry builders: fill a shape with particles on a lattice of spacing dx. Each point carries
// the area it represents (its mass is density * area per unit thickness in plane strain).
#include <string_view>
#include <variant>
#include <vector>

#include "gransph/core/types.hpp"

namespace gransph::particles {

struct Rectangle { Vec lower, upper; };
struct Disc { Vec center; double radius; };
struct Annulus { Vec center; double inner_radius, outer_radius; };
/// Annular sector between polar angles start_angle < end_angle (rad, from +x, counter-clockwise).
struct AnnularSector { Vec center; double inner_radius, outer_radius, start_angle, end_angle; };

using Shape = std::variant<Rectangle, Disc, Annulus, AnnularSector>;

/// square: points on (i + 1/2) dx from a rectangle's lower corner, or, for a round shape, on the
/// offsets k dx - outer from its centre, kept when inner <= r < outer (PySPH's convention);
/// polar: rings of radius inner + (k + 1/2) dr, dr = (outer - inner)/round((outer - inner)/dx),
/// each with round(arc/dx) equally spaced points (conforms to circular boundaries).
enum class Lattice { square, polar };

struct LatticePoint {
  Vec x;
  double area;  ///< m^2
};

std::vector<LatticePoint> fill(const Shape& shape, double dx, Lattice lattice);

/// Area of the shape itself (m^2), to compare with the sum of particle areas.
double area(const Shape& shape);

}  // namespace gransph::particles
