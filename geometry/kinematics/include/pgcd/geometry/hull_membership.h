// Numeric membership of points in a `hull(...)` footprint at one concrete state: the convex hull of its
// points and of its parts' shapes (unions and nested hulls flattened). The one implementation for the
// witness re-check (geometry) and the run-time monitor (runtime), both of which may use kinematics.
//
// How it decides. Every part has a closed-form support function (its farthest point in a direction n):
//   box, box_corners, hexprism, prism  a polygon (half-planes, vertices) times a z range, in its frame;
//   sphere, capsule                    a point or a segment swept by a ball;
//   cylinder (grown by e), ring        the two end discs (a ring's hull is its outer cylinder's);
//   halfsphere                         the cap (n up) or the rim circle (n down);
//   sector                             its outer or inner arc (whichever is farther) and its z range;
//   the hull's own points              themselves.
// The distance from a point p to the hull is computed by Gilbert's algorithm on that support function
// (GJK: the nearest point as a convex combination of at most four support points, at most 64 steps).
// Every answer is certified with the rounding margin eta = 1e-11 * (1 + the largest coordinate or size),
// never read off an approximation:
//   farther than d   a unit direction n with n.p - (max over the hull of n.x) - eta > d (the support is
//                    exact up to rounding; the nearest point's direction is the candidate);
//   within d         a convex combination of support points (each within eta of the hull, so the exact
//                    combination of the exact points lies in the hull) within d - eta of p;
//   ball(p, r) in    p within delta = 4 eta of the hull of the parts eroded by r + delta (every point of
//                    that hull has its (r + delta)-ball in the hull): exact erosions of polygon prisms,
//                    cylinders, rings, spheres and capsules, a halfsphere replaced by a smaller one inside
//                    its erosion, nothing for the hull's own points and for sectors; where that does not
//                    prove it, every vertex of a polytope around ball(p, r + 2 delta) (26 face directions,
//                    vertices up to 1.13 times its radius away) within delta of the hull: points within
//                    delta of the vertices span a hull that contains the polytope shrunk by delta.
// What none of these proves is undecided, never guessed: a point within about 1e-10 (relative) of the
// boundary, GJK not converged, a shape with a non-finite number, too few arguments, or a prism whose
// polygon is not convex (its hull is then not what shape_membership.cpp's test means by the prism).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {

class HullMembership {
 public:
  // The convex hull of `shape`: a hull's points and parts; any other shape is its own convex hull's part.
  explicit HullMembership(const PlacedShape& shape);

  // Why nothing can be decided ("" when the shape was read); every query then answers false/nullopt.
  const std::string& error() const { return error_; }
  double margin() const { return eta_; }

  // Certified queries: true only when proved.
  bool contains_ball(const Eigen::Vector3d& p, double radius) const;  // ball(p, radius) in the hull, radius >= 0
  bool within(const Eigen::Vector3d& p, double distance) const;       // dist(p, hull) <= distance, distance >= 0
  bool farther_than(const Eigen::Vector3d& p, double distance) const; // dist(p, hull) > distance, distance >= 0

  // Inside (true), outside (false), or undecided (nullopt) for the closed hull.
  std::optional<bool> contains(const Eigen::Vector3d& p) const;

  // One convex piece with a closed-form support function.
  struct Part {
    enum class Kind { Points, Prism, Swept, Cylinder, HalfSphere, Sector };
    Kind kind = Kind::Points;
    std::vector<Eigen::Vector3d> points;  // Points, Prism: world vertices; Swept: the world segment's ends
    std::vector<Eigen::Vector2d> normals; // Prism: the polygon's unit outward normals (local xy) ...
    std::vector<double> offsets;          // ... and offsets: n . v <= offset
    double radius = 0;                    // Swept: the ball; Cylinder: the discs; HalfSphere; Sector: outer
    double inner = 0;                     // Sector: inner radius (>= 0)
    double zlo = 0, zhi = 0;              // Prism, Cylinder, Sector: local z range
    double lo = 0, hi = 0;                // Sector: angle range (hi - lo < 2 pi)
    Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();  // Prism, Cylinder, HalfSphere, Sector: the frame
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  };

 private:
  struct Nearest {
    double dist_hi;  // some point of the hull lies within dist_hi of p (certified; inf: none found)
    double gap_lo;   // dist(p, hull) >= gap_lo when positive (certified; -inf: none found)
  };
  Nearest nearest(const std::vector<Part>& parts, const Eigen::Vector3d& p) const;

  std::vector<Part> parts_;
  std::string error_;
  double eta_ = 0;
};

// shape_membership.h's contains() with hulls decided: a hull, also as a part of a union, is judged by
// HullMembership after a look at its parts and points (a point that contains() puts in a part, or that
// is one of the hull's points, is in the hull). nullopt where undecided.
std::optional<bool> membership(const PlacedShape& shape, const Eigen::Vector3d& world_point);

}  // namespace pgcd::geometry
