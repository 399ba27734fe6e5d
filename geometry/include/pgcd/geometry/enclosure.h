// Sound polytope enclosures of a symbolic shape over a box of states.
//
// Outer enclosure: convex pieces whose union contains the shape at every state of the box. Each piece is
// a point set whose convex hull is the piece (world coordinates, doubles). Curved shapes are replaced by
// circumscribed polytopes (radii rounded outward); the world position of every local vertex is enclosed
// with interval arithmetic over the box (the frame's terms evaluated on the box), and the eight corners of
// that interval box are the piece's points, so the hull contains every placement of the vertex.
//
// Inner test: whether a convex point set lies inside the shape at every state of the box. Each convex
// piece of the shape is under-approximated by an inscribed polytope {x : a_i . x <= b_i} in its local
// frame (radii rounded inward); a point set is inside when one piece contains all of its points for every
// state of the box, checked with interval arithmetic (the shape is convex per piece, so the hull follows).
// Both are conservative: `false` means "not shown", never "outside".
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/geometry/convex_piece.h"
#include "pgcd/geometry/symbolic.h"
#include "pgcd/solver/formula.h"
#include "pgcd/solver/solver.h"

namespace pgcd::geometry {

struct EnclosureOptions {
  int circle_segments = 24;   // sides of the polygon replacing a circle (a full turn)
  int sphere_bands = 6;       // latitude bands of a sphere (a half sphere: half as many)
  // A piece with more points is reduced to its hull's vertices (extreme_points, exact: same hull). Costs
  // ~0.5-6 ms per piece, saves ~3x on every later separate(); SIZE_MAX disables it.
  std::size_t reduce_above = 128;
};

// Outer enclosure of `shape` over `box` (indexed like ctx.variables()). nullopt and `error` when a term
// is undefined on the box (e.g. a sqrt of a possibly negative number) or the shape kind has no enclosure.
std::optional<std::vector<ConvexPiece>> outer_enclosure(const solver::Context& ctx, const SymShape& shape,
                                                        const solver::Box& box, const EnclosureOptions& options,
                                                        std::string* error);

// True when the hull of `points` lies inside `shape` at every state of `box` (see above).
bool certainly_inside(const solver::Context& ctx, const std::vector<Point3>& points, const SymShape& shape,
                      const solver::Box& box, const EnclosureOptions& options);

// Whether `inner` lies inside `outer` at every state of `box`: its outer enclosure's pieces, each by
// certainly_inside (the same answer, or true where the vertex boxes of a piece are inside as whole
// boxes, which is cheaper and as sound). nullopt and `error` when the enclosure of `inner` fails.
std::optional<bool> enclosure_inside(const solver::Context& ctx, const SymShape& inner, const SymShape& outer,
                                     const solver::Box& box, const EnclosureOptions& options, std::string* error);

// Whether `inner` (neither a hull nor a union) lies inside the closed ball `ball` (a sphere shape) at every
// state of `box`, compared in inner's own frame: the ball's centre is carried there through the inverse
// of each factor of inner's frame (SymFrame::chain), and inner's local pieces are compared with it. The
// motion of inner's frame then costs nothing but the enclosure of the centre, where the world enclosure
// of a rotated piece grows with the rotation's range: a turntable under the ball's centre leaves the
// centre where it is. A rigid motion keeps balls balls, so this is containment in the world. false:
// not shown; nullopt: not applicable (no chain, not a ball, a term undefined on the box).
std::optional<bool> inside_ball_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ball,
                                             const solver::Box& box, const EnclosureOptions& options);

// How far inside_ball_in_own_frame misses: the largest d^2 - r^2 over inner's vertex boxes that are not
// certainly inside (d: their distance to the centre, r: the radius), -inf when inside; to choose splits.
std::optional<double> ball_excess_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ball,
                                               const solver::Box& box, const EnclosureOptions& options);

// Whether `inner` lies inside the ring `ring` at every state of `box`, compared in inner's own frame as
// for a ball: where both frames turn about z only, the ring's axis is inner's z axis and the ring, which
// is symmetric about it, is the same set about its origin carried into inner's frame. Each of inner's
// local pieces is tested through its bounding box there (exact for a box footprint): inside the outer
// disk, between the ring's floor and top, and at least r1 from the axis. false: not shown; nullopt:
// not applicable (another kind, a frame that turns about x or y, a term undefined on the box).
std::optional<bool> inside_ring_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ring,
                                             const solver::Box& box, const EnclosureOptions& options);

// How far the disk test of inside_ring_in_own_frame misses (its largest violation plus the width of the
// axes' distance, -inf when it shows the containment), to choose splits: the heading, which only the
// box test reads, is then never split for it.
std::optional<double> ring_excess_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ring,
                                               const solver::Box& box, const EnclosureOptions& options);

// A shape and a ring compared about the ring's axis: each part of `shape` in the frame that follows the
// leading factors of its frame that turn about z or translate (P, whose variables - a cart's heading, a
// turntable - then play no part), and the ring carried through P^-1 into that frame. P turns about z,
// and the ring, symmetric about its vertical axis, is the same set about its origin carried there; so
// the part and the ring are apart at a state exactly where these two are. Per part, its pieces and the
// ring's (outer enclosures over the box, in that frame).
struct RingFramePieces {
  std::vector<ConvexPiece> part, ring;
};
// nullopt: not applicable (`ring` not a ring, or turning about x or y; a part without its factors; a
// term undefined on the box).
std::optional<std::vector<RingFramePieces>> pieces_about_ring_axis(const solver::Context& ctx, const SymShape& shape,
                                                                  const SymShape& ring, const solver::Box& box,
                                                                  const EnclosureOptions& options);

// outer_enclosure(...) with each piece's points unsorted and with their duplicates (the same hulls and
// the same bounds along every direction, for measures that only read those).
std::optional<std::vector<ConvexPiece>> outer_points(const solver::Context& ctx, const SymShape& shape,
                                                     const solver::Box& box, const EnclosureOptions& options,
                                                     std::string* error);

// The bounding box {lo, hi} of outer_enclosure(...)'s points (the same values, without building the
// sorted point sets); nullopt as outer_enclosure.
std::optional<std::array<Point3, 2>> outer_bounds(const solver::Context& ctx, const SymShape& shape,
                                                 const solver::Box& box, const EnclosureOptions& options,
                                                 std::string* error);

// A bounding box {lo, hi} of `shape` over `box`, for measures: a cylinder's from its axis and the reach
// of its disks (the true cylinder's, cheaper and tighter than the circumscribed polygon's vertices),
// other kinds as outer_bounds. nullopt as outer_enclosure.
std::optional<std::array<Point3, 2>> shape_bounds(const solver::Context& ctx, const SymShape& shape,
                                                  const solver::Box& box, const EnclosureOptions& options,
                                                  std::string* error);

// The terms `shape` depends on, as variable indices of ctx (to choose where to split a box).
std::vector<int> shape_variables(const solver::Context& ctx, const SymShape& shape);

}  // namespace pgcd::geometry
