// Exact separation of convex polytopes given as point sets. This interface is the only door to
// CGAL: separation.cpp is the one translation unit that includes it (Polytope_distance_d with an exact
// number type), so a change to the checker or the VCs never recompiles CGAL.
#pragma once

#include <vector>

#include "pgcd/geometry/convex_piece.h"

namespace pgcd::geometry {

enum class Separation {
  Disjoint,     // the hulls are at positive distance (exact arithmetic on the given doubles)
  Touching,     // distance exactly zero, but a plane separates them with at most `slack` overlap
  Overlapping,  // no separating plane found within the slack (they may intersect)
};

struct SeparationResult {
  Separation verdict = Separation::Overlapping;
  double distance = 0.0;  // a lower bound on the distance of the hulls when Disjoint (rounded down)
};

// Decides whether hull(a) and hull(b) are disjoint. With `slack` > 0, two hulls that overlap by at most
// `slack` across some plane (their intersection lies in a slab of that width) are Touching rather than
// Overlapping; the plane is searched among the directions of the closest points, the coordinate axes and
// the centroid difference, with rounding accounted for. Empty sets are Disjoint from everything.
SeparationResult separate(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack);

// Whether separate(a, b, slack) is Disjoint or Touching (the same answer), without the exact distance
// where a plane within the slack is found along the cheap directions first (a piece standing on another).
bool separated(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack);

// separated()'s answer with its kind: Disjoint when a certified gap or a positive exact distance was
// found, Touching when only a plane within the slack was (the distance may still be positive),
// Overlapping otherwise.
Separation classify(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack);

// The vertices of hull(points), decided with exact predicates: the hull is unchanged, so an enclosure
// may shrink its point sets with it before they are separated many times. Degenerate input is returned
// as given.
std::vector<Point3> extreme_points(const std::vector<Point3>& points);

}  // namespace pgcd::geometry
