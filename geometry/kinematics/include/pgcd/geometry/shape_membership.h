// Whether a point (world coordinates) lies in a placed shape, at one exact state. All shapes are closed
// sets; comparisons are exact (no tolerance), like the fact sheet's predicates.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {

// nullopt for a hull, whose membership needs a convex-hull computation (the polytope enclosures).
std::optional<bool> contains(const PlacedShape& shape, const Eigen::Vector3d& world_point);

}  // namespace pgcd::geometry
