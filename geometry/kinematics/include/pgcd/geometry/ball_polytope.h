// Polytopes around and inside the unit ball, computed once: the 26 unit directions of a cube's neighbours
// (points on the ball, so their hull lies inside it) and the 48 vertices of {x : d . x <= 1 for those
// directions} (a polytope around the ball, the farthest vertex at 1.128), grown by 1e-9 so that the
// rounding of their computation cannot cut the ball. Scaled and moved, they bound curved shapes from
// both sides for exact polytope tests (the hull membership and the runtime's concrete shapes).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace pgcd::geometry {

const std::vector<Eigen::Vector3d>& ball_directions();
const std::vector<Eigen::Vector3d>& ball_outer_vertices();

}  // namespace pgcd::geometry
