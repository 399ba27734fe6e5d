// Exact overlap and containment of two shapes placed in the world at one concrete state: what the runtime's
// monitor asks at every sample (SEMANTICS §5 applied to one state instead of a set of states).
//
// What a shape is: a PlacedShape (geometry/evaluator.h) as the numeric evaluator placed it. A polytope (box,
// box_corners, hexprism, prism, hull of points and polytopes) is the convex hull of its vertices in world
// coordinates (frame * local vertex, computed in doubles); separation.h decides those exactly. Curved shapes
// use closed forms (a sphere and a capsule are a point or a segment swept by a ball) or, where none is
// cheap, a circumscribed polytope (proves Disjoint) and an inscribed one (proves Overlapping); a hull with a
// curved part answers the point queries of containment from its parts' support functions
// (pgcd/geometry/hull_membership.h, certified). Closed forms carry a rounding margin
// m = 1e-12 * (1 + the largest coordinate): a gap or depth within m decides nothing.
//
// Touching is separation.h's: the shapes meet (or come within m) and some plane leaves each on its side
// up to an overlap of at most `slack` in all (the penetration depth is <= slack). For unions (SEMANTICS
// §5: a property of the two footprints, not of pairs of pieces) it takes one plane for the whole
// footprints; pieces that touch pairwise without one such plane are Overlapping only with a witness (a
// cube wider than `slack` whose corners lie in both footprints), else Unknown.
// Nothing here throws; an unsupported or non-finite input is Unknown with a one-line reason.
#pragma once

#include <string>

#include "pgcd/geometry/evaluator.h"

namespace pgcd::runtime {

enum class Overlap { Disjoint, Touching, Overlapping, Unknown };

struct OverlapResult {
  Overlap verdict = Overlap::Unknown;
  std::string why;  // one line: the reason for Unknown, else which parts decided it
};

// Disjoint: a certified positive gap (never guessed). Overlapping: the shapes meet and no plane separates
// them within `slack` (for polytope pairs: none among separation.h's candidate planes). Unknown otherwise.
OverlapResult overlap(const geometry::PlacedShape& a, const geometry::PlacedShape& b, double slack);

enum class Containment { Inside, NotInside, Unknown };

struct ContainmentResult {
  Containment verdict = Containment::Unknown;
  std::string why;
};

// Whether `inner` lies in `outer` grown by `slack` (closed sets). Inside: every part of inner lies in one
// convex part of outer (a sufficient condition: a part covered only by several parts of outer together is
// Unknown). NotInside: a point of inner farther than slack from every part of outer.
ContainmentResult contained(const geometry::PlacedShape& inner, const geometry::PlacedShape& outer, double slack);

}  // namespace pgcd::runtime
