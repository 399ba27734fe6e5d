// What the pictures share (pgcd-mc --svg, pgcd-run --html): the outline of a projected convex piece, and
// the colour of each component, so that a component looks the same in both.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace pgcd::geometry {

using Point2 = std::array<double, 2>;

// The convex hull of `points`, counter-clockwise without repeated or collinear points (Andrew's monotone
// chain); fewer than three distinct points are returned sorted, as given.
std::vector<Point2> convex_outline(std::vector<Point2> points);

// The colour of the index-th component in declaration order (the palette repeats).
const char* component_colour(std::size_t index);

}  // namespace pgcd::geometry
