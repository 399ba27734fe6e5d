// The broad phase of the collision VCs, as collision libraries bound each body once before they pair
// bodies: per FootprintGroup (one phase of one combination), the bounding box of each member's outer
// enclosure over every state that the group's hypothesis admits, then a sweep over the boxes that finds
// the pairs whose boxes meet. Those pairs become VCs; every other pair is proved disjoint by its boxes,
// without a VC of its own.
//
// Why it is sound: a member's bounds are taken over the domain contracted by the hypothesis conjuncts
// linked to the footprint's variables (ConeOfInfluence), a superset of the states of the whole
// hypothesis, and the outer enclosure holds the footprint at every one of them (enclosure.h). Closed boxes
// strictly apart along an axis share no point, so neither do the footprints, at any state of the group.
// The sweep only skips pairs whose extents along its axis are strictly apart (meeting_pairs).
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "pgcd/geometry/convex_piece.h"
#include "pgcd/geometry/vc.h"

namespace pgcd::geometry {

using Bounds3 = std::array<Point3, 2>;  // {lo, hi}

// Whether two closed boxes are strictly apart along some axis.
bool apart(const Bounds3& a, const Bounds3& b);

// The pairs (i, j), i < j and group.pairs(i, j), whose bounds are not apart or of which a member has no
// bounds, in lexicographic order (the order in which generation always listed a group's pair VCs). A
// sweep along the axis on which the boxes' centres spread most: O(m log m) for m members plus the pairs
// whose extents overlap on that axis, not all m^2 pairs. `bounds` is parallel to group.members.
std::vector<std::pair<std::size_t, std::size_t>> meeting_pairs(const FootprintGroup& group,
                                                               const std::vector<std::optional<Bounds3>>& bounds);

}  // namespace pgcd::geometry
