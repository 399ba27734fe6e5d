// A convex polytope given by points (its convex hull), in world coordinates: what the enclosures produce
// and what separation.h decides.
#pragma once

#include <array>
#include <vector>

namespace pgcd::geometry {

using Point3 = std::array<double, 3>;

struct ConvexPiece {
  std::vector<Point3> points;  // the piece is their convex hull
};

}  // namespace pgcd::geometry
