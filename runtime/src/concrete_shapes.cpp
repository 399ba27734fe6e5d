// Overlap and containment of placed shapes (concrete_shapes.h). Every shape is flattened into leaves:
//   Poly   - a convex polytope, its world vertices (and, for box/box_corners/hexprism/prism, its faces);
//   Swept  - a point or segment swept by a ball (sphere, capsule);
//   Curved - cylinder, halfsphere, ring, sector, hull with a curved part: known through a circumscribed and
//            an inscribed polytope (several pieces for ring and sector, which are not convex), and closed
//            forms for point queries where they are cheap (cylinder, halfsphere); a hull with a curved
//            part answers point queries through its parts' support functions (hull_membership.h, the
//            witness re-check's membership too), its polytopes where that leaves one undecided.
// Pairs of Poly go to separation.h. Pairs of Poly/Swept are decided from the distance of their cores (the
// vertices or the segment; Wolfe's minimum-norm point of the Minkowski difference, with a certified lower
// bound along its direction and an upper bound from the point itself): for a core swept by radius R at
// core distance d the penetration depth is R - d, which is what separation.h's slack is about.
#include "concrete_shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "pgcd/frontend/model_builtins.h"
#include "pgcd/geometry/ball_polytope.h"
#include "pgcd/geometry/hull_membership.h"
#include "pgcd/geometry/separation.h"

namespace pgcd::runtime {
namespace {

using frontend::ShapeKind;
using geometry::ball_directions;
using geometry::ball_outer_vertices;
using geometry::PlacedShape;
using geometry::Point3;
using geometry::Separation;
using Vec = Eigen::Vector3d;
using Poly = std::vector<Vec>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSides = 32;         // polygon approximating a circle (a multiple of 4: the axes are exact)
constexpr double kRel = 1e-12;     // the rounding margin, relative to the coordinates' magnitude

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct Halfspace {
  Vec n;     // unit normal (world)
  double b;  // n . x <= b
};

enum class LeafKind { Poly, Swept, Curved };
enum class Closed { None, Cylinder, HalfSphere, Hull };

struct Leaf {
  LeafKind kind = LeafKind::Poly;
  std::string name;                 // the shape's name, for the reasons
  Poly core;                        // Poly: vertices; Swept: the segment's end points (one for a sphere)
  double radius = 0;                // Swept
  std::vector<Halfspace> faces;     // Poly with known faces
  std::vector<Poly> outer;          // convex polytopes whose union covers the shape
  std::vector<Poly> inner;          // convex polytopes inside the shape
  bool convex = true;
  Closed closed = Closed::None;     // Curved with closed-form point queries
  std::shared_ptr<const geometry::HullMembership> hull;  // Closed::Hull: certified point queries
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  double r = 0, zlo = 0, zhi = 0;   // cylinder: radius, z range; halfsphere: radius
  double scale = 1;                 // 1 + the largest coordinate or radius (for the margin)
};

struct Flat {
  std::vector<Leaf> leaves;
  std::string error;  // non-empty: cannot be handled
};

std::vector<Point3> points3(const Poly& p) {
  std::vector<Point3> r;
  r.reserve(p.size());
  for (const Vec& v : p) r.push_back({v.x(), v.y(), v.z()});
  return r;
}

Poly concat(const std::vector<Poly>& ps) {
  Poly r;
  for (const Poly& p : ps) r.insert(r.end(), p.begin(), p.end());
  return r;
}

// ---- distances ----------------------------------------------------------------------------------------

// Wolfe's minimum-norm point of hull(pts): a convex combination of the points (approximately optimal;
// the bounds below are certified whatever its quality).
Vec min_norm_point(const std::vector<Vec>& pts) {
  std::size_t i0 = 0;
  double scale2 = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].squaredNorm() < pts[i0].squaredNorm()) i0 = i;
    scale2 = std::max(scale2, pts[i].squaredNorm());
  }
  std::vector<std::size_t> s{i0};
  std::vector<double> lam{1.0};
  Vec x = pts[i0];
  for (int iter = 0; iter < 200; ++iter) {
    std::size_t j = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (x.dot(pts[i]) < x.dot(pts[j])) j = i;
    if (x.squaredNorm() - x.dot(pts[j]) <= 1e-15 * scale2) break;
    if (std::find(s.begin(), s.end(), j) != s.end() || s.size() >= 4) break;
    s.push_back(j);
    lam.push_back(0.0);
    for (int minor = 0; minor < 50; ++minor) {
      const int k = static_cast<int>(s.size());
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k + 1, k + 1);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(k + 1);
      for (int p = 0; p < k; ++p) {
        for (int q = 0; q < k; ++q) a(p, q) = pts[s[p]].dot(pts[s[q]]);
        a(p, k) = 1;
        a(k, p) = 1;
      }
      rhs(k) = 1;
      const Eigen::VectorXd sol = a.completeOrthogonalDecomposition().solve(rhs);
      bool positive = true;
      for (int p = 0; p < k; ++p) positive = positive && std::isfinite(sol(p)) && sol(p) > 1e-14;
      if (positive) {
        for (int p = 0; p < k; ++p) lam[p] = sol(p);
        break;
      }
      double theta = 1.0;
      for (int p = 0; p < k; ++p) {
        const double mu = std::isfinite(sol(p)) ? sol(p) : 0.0;
        if (mu <= 1e-14 && lam[p] - mu > 0) theta = std::min(theta, lam[p] / (lam[p] - mu));
      }
      for (int p = 0; p < k; ++p) {
        const double mu = std::isfinite(sol(p)) ? sol(p) : 0.0;
        lam[p] = theta * mu + (1 - theta) * lam[p];
      }
      // Drop the points whose weight vanished (at least the one that limited theta).
      std::size_t w = 0;
      std::size_t smallest = 0;
      for (std::size_t p = 0; p < s.size(); ++p)
        if (lam[p] < lam[smallest]) smallest = p;
      for (std::size_t p = 0; p < s.size(); ++p) {
        if (lam[p] <= 1e-14 || p == smallest) continue;
        s[w] = s[p];
        lam[w] = lam[p];
        ++w;
      }
      if (w == 0) {  // degenerate: keep the best single point
        s.assign(1, j);
        lam.assign(1, 1.0);
        break;
      }
      s.resize(w);
      lam.resize(w);
    }
    double total = 0;
    for (double l : lam) total += l;
    x = Vec::Zero();
    for (std::size_t p = 0; p < s.size(); ++p) x += (lam[p] / total) * pts[s[p]];
  }
  return x;
}

struct Bounds {
  double lo = 0;   // a certified lower bound of the distance of hull(pts) to the origin (0: none)
  double hi = 0;   // an upper bound (the norm of a point of the hull, rounding added)
  Vec dir = Vec::Zero();  // the direction of lo
};

Bounds distance_bounds(const std::vector<Vec>& pts) {
  Bounds b;
  double big = 0;
  for (const Vec& p : pts) big = std::max(big, p.cwiseAbs().sum());
  const Vec x = min_norm_point(pts);
  const double nx = x.norm();
  b.hi = nx * (1 + 1e-14) + 1e-14 * big;
  if (!(nx > 0)) return b;
  const Vec n = x / nx;
  double lo = std::numeric_limits<double>::infinity();
  for (const Vec& p : pts) lo = std::min(lo, n.dot(p));
  lo = (lo - 1e-14 * big) / (1 + 1e-14);
  if (lo > 0) {
    b.lo = lo;
    b.dir = n;
  }
  return b;
}

// The differences a - b (the Minkowski difference of the hulls, as points).
std::vector<Vec> difference(const Poly& a, const Poly& b) {
  std::vector<Vec> d;
  d.reserve(a.size() * b.size());
  for (const Vec& p : a)
    for (const Vec& q : b) d.push_back(p - q);
  return d;
}

double point_segment_distance(const Vec& p, const Poly& seg) {
  if (seg.size() == 1) return (p - seg[0]).norm();
  const Vec d = seg[1] - seg[0];
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp((p - seg[0]).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (seg[0] + t * d)).norm();
}

// Whether p lies in hull(v), decided exactly on the doubles by separation.h (distance zero).
bool in_hull(const Vec& p, const Poly& v) {
  return geometry::separate(points3({p}), points3(v), 0.0).verdict != Separation::Disjoint;
}

// Signed distance of a world point to a cylinder or halfsphere leaf (negative: depth inside).
double closed_signed_distance(const Leaf& l, const Vec& world) {
  const Vec v = l.frame.inverse() * world;
  const double rho = std::hypot(v.x(), v.y());
  if (l.closed == Closed::Cylinder) {
    const double out_r = rho - l.r;
    const double out_z = std::max(l.zlo - v.z(), v.z() - l.zhi);
    if (out_r <= 0 && out_z <= 0) return std::max(out_r, out_z);
    return std::hypot(std::max(out_r, 0.0), std::max(out_z, 0.0));
  }
  // halfsphere
  const double n = v.norm();
  if (v.z() >= 0) {
    if (n <= l.r) return -std::min(l.r - n, v.z());
    return n - l.r;
  }
  if (rho <= l.r) return -v.z();
  return std::hypot(rho - l.r, v.z());
}

double margin_of(const Leaf& a, const Leaf& b) { return kRel * std::max(a.scale, b.scale); }

// Whether ball(p, t) lies inside the leaf (t >= 0), or p lies within -t of it (t < 0); true only when proved.
bool within(const Leaf& l, const Vec& p, double t) {
  const double m = kRel * std::max(l.scale, 1 + p.cwiseAbs().maxCoeff());
  switch (l.kind) {
    case LeafKind::Poly: {
      if (!l.faces.empty()) {
        double v = -std::numeric_limits<double>::infinity();
        for (const Halfspace& h : l.faces) v = std::max(v, h.n.dot(p) - h.b);
        if (v <= -std::max(t, 0.0) - m) return true;
        if (t >= 0) return false;
      } else if (t > 0) {
        // ball(p, t) is inside the cube of half-side t around p, which is inside the hull if its corners are.
        for (int c = 0; c < 8; ++c) {
          const Vec q = p + t * Vec(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
          if (!in_hull(q, l.core)) return false;
        }
        return true;
      } else if (in_hull(p, l.core)) {
        return true;
      }
      if (t >= 0) return false;
      std::vector<Vec> d;
      for (const Vec& v : l.core) d.push_back(v - p);
      return distance_bounds(d).hi <= -t - m;
    }
    case LeafKind::Swept: return point_segment_distance(p, l.core) <= l.radius - t - m;
    case LeafKind::Curved:
      if (l.closed == Closed::Hull) {
        // The signed distance to the hull is at most -t - m: within that distance, or a ball that deep inside.
        const double d = -t - m;
        if (d >= 0 ? l.hull->within(p, d) : l.hull->contains_ball(p, -d)) return true;
      } else if (l.closed != Closed::None) {
        return closed_signed_distance(l, p) <= -t - m;
      }
      for (const Poly& piece : l.inner) {
        Leaf pl;
        pl.core = piece;
        pl.scale = l.scale;
        if (within(pl, p, t)) return true;
      }
      return false;
  }
  return false;
}

// Whether p is farther than s from the leaf; true only when proved.
bool outside(const Leaf& l, const Vec& p, double s) {
  const double m = kRel * std::max(l.scale, 1 + p.cwiseAbs().maxCoeff());
  auto far_from_hull = [&](const Poly& v) {
    std::vector<Vec> d;
    for (const Vec& q : v) d.push_back(q - p);
    return distance_bounds(d).lo > s + m;
  };
  switch (l.kind) {
    case LeafKind::Poly: {
      double v = -std::numeric_limits<double>::infinity();
      for (const Halfspace& h : l.faces) v = std::max(v, h.n.dot(p) - h.b);
      if (v > s + m) return true;
      return far_from_hull(l.core);
    }
    case LeafKind::Swept: return point_segment_distance(p, l.core) - l.radius > s + m;
    case LeafKind::Curved:
      if (l.closed == Closed::Hull) {
        if (l.hull->farther_than(p, s + m)) return true;
      } else if (l.closed != Closed::None) {
        return closed_signed_distance(l, p) > s + m;
      }
      return std::all_of(l.outer.begin(), l.outer.end(), far_from_hull);
  }
  return false;
}

// ---- building the leaves ------------------------------------------------------------------------------

bool finite_shape(const PlacedShape& s) { return s.all_finite(); }
double scalar(const PlacedShape& s, std::size_t i) { return s.scalar(i); }

void finish(Leaf& l) {
  double big = l.radius;
  auto grow = [&](const Poly& p) {
    for (const Vec& v : p) big = std::max(big, v.cwiseAbs().maxCoeff());
  };
  grow(l.core);
  for (const Poly& p : l.outer) grow(p);
  l.scale = 1 + big;
  if (l.kind == LeafKind::Poly) {
    l.outer = {l.core};
    l.inner = {l.core};
  }
}

// A polytope given by local vertices and local faces (n . v <= b, n unit).
Leaf local_poly(const PlacedShape& s, const Poly& local, const std::vector<Halfspace>& local_faces) {
  Leaf l;
  l.kind = LeafKind::Poly;
  l.name = frontend::shape_name(s.kind);
  for (const Vec& v : local) l.core.push_back(s.frame * v);
  for (const Halfspace& h : local_faces) {
    Vec n = s.frame.linear() * h.n;
    const double len = n.norm();
    if (!(len > 0)) continue;
    n /= len;
    l.faces.push_back({n, h.b / len + n.dot(s.frame.translation())});
  }
  finish(l);
  return l;
}

Leaf box_leaf(const PlacedShape& s, const Vec& c, const Vec& half) {
  Poly v;
  for (int k = 0; k < 8; ++k)
    v.push_back(c + Vec(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z()));
  std::vector<Halfspace> f;
  for (int q = 0; q < 3; ++q) {
    const Vec e = Vec::Unit(q);
    f.push_back({e, c[q] + half[q]});
    f.push_back({-e, -c[q] + half[q]});
  }
  return local_poly(s, v, f);
}

// A circle of radius rad at height z in local coordinates: circumscribed (tangent at the angles k*2pi/n,
// vertices grown for rounding) or inscribed (vertices on the circle, at those angles).
void circle(Poly& out, double rad, double z, bool circumscribed) {
  for (int k = 0; k < kSides; ++k) {
    const double a = (k + (circumscribed ? 0.5 : 0.0)) * 2 * kPi / kSides;
    const double r = circumscribed ? rad / std::cos(kPi / kSides) * (1 + 1e-12) : rad;
    out.push_back(Vec(r * std::cos(a), r * std::sin(a), z));
  }
}

Poly to_world(const PlacedShape& s, const Poly& local) {
  Poly r;
  for (const Vec& v : local) r.push_back(s.frame * v);
  return r;
}

// The annular sector r1 <= rho <= r2, angle in [lo, hi], 0 <= z <= h, as convex pieces around it and inside it.
void annulus_pieces(const PlacedShape& s, double r1, double r2, double h, double lo, double hi, Leaf& l) {
  const double span = hi - lo;
  const int n = std::max(1, static_cast<int>(std::ceil(span / (2 * kPi / kSides) - 1e-9)));
  const double step = span / n;
  const double c = std::cos(step / 2);
  const double zm = 1e-12 * (1 + std::fabs(h));
  for (int k = 0; k < n; ++k) {
    const double a0 = lo + k * step, a1 = a0 + step, am = a0 + step / 2;
    auto at = [](double rad, double a, double z) { return Vec(rad * std::cos(a), rad * std::sin(a), z); };
    Poly out, in;
    const double ri = r1 * (1 - 1e-12), ro = r2 * (1 + 1e-12);
    for (const double z : {-zm, h + zm}) {
      out.push_back(at(ri, a0, z));
      out.push_back(at(ro, a0, z));
      out.push_back(at(ro / c, am, z));
      out.push_back(at(ro, a1, z));
      out.push_back(at(ri, a1, z));
    }
    l.outer.push_back(to_world(s, out));
    if (r1 / c <= r2) {
      for (const double z : {0.0, h}) {
        in.push_back(at(r1 / c, a0, z));
        in.push_back(at(r2, a0, z));
        in.push_back(at(r2, a1, z));
        in.push_back(at(r1 / c, a1, z));
      }
      l.inner.push_back(to_world(s, in));
    }
  }
}

// Swept leaves get polytopes too (around and inside the swept ball), for the generic test.
void swept_polytopes(Leaf& l) {
  Poly out, in;
  for (const Vec& c : l.core) {
    for (const Vec& v : ball_outer_vertices()) out.push_back(c + l.radius * (1 + 1e-12) * v);
    for (const Vec& d : ball_directions()) in.push_back(c + l.radius * d);
  }
  l.outer = {out};
  l.inner = {in};
}

void flatten(const PlacedShape& s, Flat& f);

std::optional<Leaf> hull_leaf(const PlacedShape& s, Flat& f) {
  Flat parts;
  for (const PlacedShape& p : s.parts) flatten(p, parts);
  if (!parts.error.empty()) {
    f.error = parts.error;
    return std::nullopt;
  }
  Poly pts;
  for (const Vec& p : s.points) pts.push_back(s.frame * p);
  Leaf l;
  l.name = "hull";
  const bool all_poly = std::all_of(parts.leaves.begin(), parts.leaves.end(), [](const Leaf& x) { return x.kind == LeafKind::Poly; });
  if (all_poly) {
    l.kind = LeafKind::Poly;
    l.core = pts;
    for (const Leaf& x : parts.leaves) l.core.insert(l.core.end(), x.core.begin(), x.core.end());
    if (l.core.empty()) {
      f.error = "an empty hull";
      return std::nullopt;
    }
    finish(l);
    return l;
  }
  l.kind = LeafKind::Curved;
  Poly out = pts, in = pts;
  for (const Leaf& x : parts.leaves) {
    const Poly o = concat(x.outer), i = concat(x.inner);
    out.insert(out.end(), o.begin(), o.end());
    in.insert(in.end(), i.begin(), i.end());
  }
  l.outer = {out};
  if (!in.empty()) l.inner = {in};
  auto hull = std::make_shared<const geometry::HullMembership>(s);
  if (hull->error().empty()) {
    l.closed = Closed::Hull;
    l.hull = std::move(hull);
  }
  finish(l);
  return l;
}

bool enough(const PlacedShape& s, std::size_t scalars, std::size_t points, Flat& f) {
  if (s.scalars.size() >= scalars && s.points.size() >= points) return true;
  f.error = std::string(frontend::shape_name(s.kind)) + " with too few arguments";
  return false;
}

void flatten(const PlacedShape& s, Flat& f) {
  if (!f.error.empty()) return;
  const char* name = frontend::shape_name(s.kind);
  auto negative = [&](const char* what) { f.error = std::string(name) + " with a negative " + what; };
  switch (s.kind) {
    case ShapeKind::Union:
      for (const PlacedShape& p : s.parts) flatten(p, f);
      return;
    case ShapeKind::Hull: {
      if (auto l = hull_leaf(s, f)) f.leaves.push_back(std::move(*l));
      return;
    }
    case ShapeKind::Box:
    case ShapeKind::BoxCorners: {
      if (!enough(s, 0, 2, f)) return;
      const Vec& p0 = s.points[0];
      const Vec& p1 = s.points[1];
      const Vec c = s.kind == ShapeKind::Box ? p0 : Vec((p0 + p1) / 2);
      const Vec h = s.kind == ShapeKind::Box ? Vec(p1.cwiseAbs()) : Vec((p1 - p0).cwiseAbs() / 2);
      const Vec half = h + Vec(scalar(s, 0), scalar(s, 1), scalar(s, 2));
      if (half.minCoeff() < 0) return negative("extent");
      f.leaves.push_back(box_leaf(s, c, half));
      return;
    }
    case ShapeKind::HexPrism: {
      if (!enough(s, 3, 0, f)) return;
      const double d1 = s.scalars[0], d2 = s.scalars[1], h = s.scalars[2];
      if (d1 < 0 || d2 < 0) return negative("distance");
      if (h < 0) return negative("height");
      std::vector<Halfspace> lines;
      for (int k = 0; k < 6; ++k) {
        const double a = k * kPi / 3;
        lines.push_back({Vec(std::cos(a), std::sin(a), 0), k % 2 == 0 ? d2 : d1});
      }
      // The polygon's corners: the intersections of two lines that satisfy all six (some lines are
      // redundant when d1 and d2 differ much).
      Poly corners;
      const double tol = 1e-12 * (1 + std::max(d1, d2));
      for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) {
          Eigen::Matrix2d a;
          a << lines[i].n.x(), lines[i].n.y(), lines[j].n.x(), lines[j].n.y();
          if (std::fabs(a.determinant()) < 1e-9) continue;
          const Eigen::Vector2d x = a.inverse() * Eigen::Vector2d(lines[i].b, lines[j].b);
          const Vec p(x.x(), x.y(), 0);
          if (std::all_of(lines.begin(), lines.end(), [&](const Halfspace& l) { return l.n.dot(p) <= l.b + tol; }))
            corners.push_back(p);
        }
      Poly v;
      for (const Vec& c : corners) {
        v.push_back(c);
        v.push_back(c + Vec(0, 0, h));
      }
      lines.push_back({Vec(0, 0, -1), 0});
      lines.push_back({Vec(0, 0, 1), h});
      f.leaves.push_back(local_poly(s, v, lines));
      return;
    }
    case ShapeKind::Prism: {
      if (!enough(s, 1, 3, f)) return;
      const double h = s.scalars[0];
      if (h < 0) return negative("height");
      // A convex polygon of either orientation (as shape_membership.cpp reads it); faces from its edges.
      const std::vector<Vec>& p = s.points;
      int sign = 0;
      std::vector<Halfspace> faces;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec& a = p[i];
        const Vec& b = p[(i + 1) % p.size()];
        const Vec& c = p[(i + 2) % p.size()];
        const double cross = (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
        const int sg = cross > 0 ? 1 : cross < 0 ? -1 : 0;
        if (sg != 0 && sign != 0 && sg != sign) {
          f.error = "prism with a polygon that is not convex";
          return;
        }
        if (sg != 0) sign = sg;
      }
      if (sign == 0) {
        f.error = "prism with a degenerate polygon";
        return;
      }
      Poly v;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec& a = p[i];
        const Vec& b = p[(i + 1) % p.size()];
        v.push_back(Vec(a.x(), a.y(), 0));
        v.push_back(Vec(a.x(), a.y(), h));
        const Vec e(b.x() - a.x(), b.y() - a.y(), 0);
        Vec n = sign > 0 ? Vec(e.y(), -e.x(), 0) : Vec(-e.y(), e.x(), 0);  // outward
        const double len = n.norm();
        if (!(len > 0)) continue;
        n /= len;
        faces.push_back({n, n.dot(Vec(a.x(), a.y(), 0))});
      }
      faces.push_back({Vec(0, 0, -1), 0});
      faces.push_back({Vec(0, 0, 1), h});
      f.leaves.push_back(local_poly(s, v, faces));
      return;
    }
    case ShapeKind::Sphere:
    case ShapeKind::Capsule: {
      if (!enough(s, s.kind == ShapeKind::Sphere ? 1 : 2, 0, f)) return;
      const double r = s.scalars[0];
      if (r < 0) return negative("radius");
      Leaf l;
      l.kind = LeafKind::Swept;
      l.name = name;
      l.radius = r;
      l.core.push_back(s.frame * Vec::Zero());
      if (s.kind == ShapeKind::Capsule) l.core.push_back(s.frame * Vec(0, 0, s.scalars[1]));
      swept_polytopes(l);
      finish(l);
      f.leaves.push_back(std::move(l));
      return;
    }
    case ShapeKind::Cylinder: {
      if (!enough(s, 2, 0, f)) return;
      const double e = scalar(s, 2);
      Leaf l;
      l.kind = LeafKind::Curved;
      l.name = name;
      l.closed = Closed::Cylinder;
      l.frame = s.frame;
      l.r = s.scalars[0] + e;
      l.zlo = -e;
      l.zhi = s.scalars[1] + e;
      if (l.r < 0) return negative("radius");
      if (l.zhi < l.zlo) return negative("height");
      Poly out, in;
      const double zm = 1e-12 * (1 + std::fabs(l.zlo) + std::fabs(l.zhi));
      circle(out, l.r, l.zlo - zm, true);
      circle(out, l.r, l.zhi + zm, true);
      circle(in, l.r, l.zlo, false);
      circle(in, l.r, l.zhi, false);
      l.outer = {to_world(s, out)};
      l.inner = {to_world(s, in)};
      finish(l);
      f.leaves.push_back(std::move(l));
      return;
    }
    case ShapeKind::HalfSphere: {
      if (!enough(s, 1, 0, f)) return;
      Leaf l;
      l.kind = LeafKind::Curved;
      l.name = name;
      l.closed = Closed::HalfSphere;
      l.frame = s.frame;
      l.r = s.scalars[0];
      if (l.r < 0) return negative("radius");
      Poly out, in;
      const double zm = 1e-12 * (1 + l.r);
      circle(out, l.r, -zm, true);
      circle(out, l.r, l.r * (1 + 1e-12) + zm, true);
      for (const Vec& d : ball_directions())
        if (d.z() >= 0) in.push_back(l.r * d);
      l.outer = {to_world(s, out)};
      l.inner = {to_world(s, in)};
      finish(l);
      f.leaves.push_back(std::move(l));
      return;
    }
    case ShapeKind::Ring:
    case ShapeKind::Sector: {
      if (!enough(s, s.kind == ShapeKind::Ring ? 3 : 5, 0, f)) return;
      const double r1 = s.scalars[0], r2 = s.scalars[1], h = s.scalars[2];
      if (r1 < 0 || r2 < r1) {
        f.error = std::string(name) + " with radii that are not 0 <= r1 <= r2";
        return;
      }
      if (h < 0) return negative("height");
      double lo = 0, hi = 2 * kPi;
      if (s.kind == ShapeKind::Sector) {
        lo = std::min(s.scalars[3], s.scalars[4]);
        hi = std::max(s.scalars[3], s.scalars[4]);
        if (hi - lo >= 2 * kPi) hi = lo + 2 * kPi;
      }
      Leaf l;
      l.kind = LeafKind::Curved;
      l.name = name;
      l.convex = false;
      annulus_pieces(s, r1, r2, h, lo, hi, l);
      finish(l);
      f.leaves.push_back(std::move(l));
      return;
    }
  }
  f.error = std::string("unsupported shape ") + name;
}

Flat flatten_checked(const PlacedShape& s) {
  Flat f;
  if (!finite_shape(s)) {
    f.error = std::string("a non-finite number in ") + frontend::shape_name(s.kind);
    return f;
  }
  flatten(s, f);
  return f;
}

// ---- pairs of leaves ----------------------------------------------------------------------------------

OverlapResult make_result(Overlap v, std::string why) { return {v, std::move(why)}; }

OverlapResult poly_poly(const Leaf& a, const Leaf& b, double slack) {
  const geometry::SeparationResult r = geometry::separate(points3(a.core), points3(b.core), slack);
  const std::string what = a.name + " and " + b.name;
  switch (r.verdict) {
    case Separation::Disjoint: return make_result(Overlap::Disjoint, what + " apart (distance >= " + num(r.distance) + ")");
    case Separation::Touching: return make_result(Overlap::Touching, what + " share only boundary (within the slack)");
    case Separation::Overlapping: return make_result(Overlap::Overlapping, what + " overlap (no plane within the slack)");
  }
  return make_result(Overlap::Unknown, what + ": no separation verdict");
}

// Cores (vertices or segments) swept by radii ra and rb; at least one radius may be zero, not both cores
// polytopes with zero radius (poly_poly).
OverlapResult swept_pair(const Leaf& a, const Leaf& b, double slack) {
  const std::string what = a.name + " and " + b.name;
  const double m = margin_of(a, b);
  const double rr = a.radius + b.radius;
  const Bounds d = distance_bounds(difference(a.core, b.core));
  if (d.lo > rr + m) return make_result(Overlap::Disjoint, what + " apart (gap >= " + num(d.lo - rr) + ")");
  // The penetration depth is rr - (core distance) when the cores are apart, at least rr when they meet.
  if (rr - d.hi > slack + m) return make_result(Overlap::Overlapping, what + " overlap by " + num(rr - d.hi) + " or more");
  if (d.lo > 0 && rr - d.lo <= slack - m)
    return make_result(Overlap::Touching, what + " meet within the slack (overlap <= " + num(std::max(rr - d.lo, 0.0)) + ")");
  if (d.hi <= m && rr < slack) {
    // The cores meet: the depth is rr plus the cores' own.
    const geometry::SeparationResult s = geometry::separate(points3(a.core), points3(b.core), slack - rr - m);
    if (s.verdict == Separation::Overlapping && rr + m <= slack)
      return make_result(Overlap::Overlapping, what + " overlap (cores meet, no plane within the slack)");
    if (s.verdict != Separation::Overlapping) return make_result(Overlap::Touching, what + " meet within the slack");
  }
  return make_result(Overlap::Unknown, what + ": contact within rounding (core distance in [" + num(d.lo) + ", " + num(d.hi) +
                                       "], radii " + num(rr) + ")");
}

// Through the polytopes around and inside the shapes.
OverlapResult generic_pair(const Leaf& a, const Leaf& b, double slack) {
  const std::string what = a.name + " and " + b.name;
  const double m = margin_of(a, b);
  const geometry::SeparationResult hull = geometry::separate(points3(concat(a.outer)), points3(concat(b.outer)), slack);
  if (hull.verdict == Separation::Disjoint) return make_result(Overlap::Disjoint, what + " apart (their circumscribed polytopes are)");
  if (a.outer.size() > 1 || b.outer.size() > 1) {
    bool apart = true;
    for (const Poly& p : a.outer)
      for (const Poly& q : b.outer)
        apart = apart && geometry::separate(points3(p), points3(q), 0.0).verdict == Separation::Disjoint;
    if (apart) return make_result(Overlap::Disjoint, what + " apart (every piece of their circumscribed polytopes is)");
  }
  bool meet = false;
  for (const Poly& p : a.inner)
    for (const Poly& q : b.inner) {
      const geometry::SeparationResult r = geometry::separate(points3(p), points3(q), slack + 2 * m);
      if (r.verdict == Separation::Overlapping)
        return make_result(Overlap::Overlapping, what + " overlap (their inscribed polytopes do)");
      if (r.verdict == Separation::Touching || r.distance <= m) meet = true;
    }
  if (hull.verdict == Separation::Touching && meet)
    return make_result(Overlap::Touching, what + " meet within the slack (inscribed polytopes meet, circumscribed ones within the slack)");
  return make_result(Overlap::Unknown, what + " near contact: no exact test for " + a.name + " vs " + b.name +
                                       ", and the circumscribed and inscribed polytopes do not decide");
}

OverlapResult leaf_pair(const Leaf& a, const Leaf& b, double slack) {
  if (a.kind == LeafKind::Poly && b.kind == LeafKind::Poly) return poly_poly(a, b, slack);
  if (a.kind != LeafKind::Curved && b.kind != LeafKind::Curved) return swept_pair(a, b, slack);
  return generic_pair(a, b, slack);
}

Vec centroid(const Leaf& l) {
  const Poly pts = l.kind == LeafKind::Curved ? concat(l.inner.empty() ? l.outer : l.inner) : l.core;
  Vec c = Vec::Zero();
  for (const Vec& p : pts) c += p;
  return pts.empty() ? c : Vec(c / static_cast<double>(pts.size()));
}

bool in_some(const std::vector<Leaf>& ls, const Vec& p, double t) {
  return std::any_of(ls.begin(), ls.end(), [&](const Leaf& l) { return within(l, p, t); });
}

// A cube of half-side > slack/2 whose eight corners lie in both unions: then no plane separates the unions
// within the slack (their intersection is wider than the slack in every direction).
std::optional<Vec> deep_witness(const std::vector<Leaf>& a, const std::vector<Leaf>& b, const std::vector<Vec>& centres,
                                double slack, double m) {
  const double half = slack / 2 * (1 + 1e-9) + 2 * m;
  for (const Vec& c : centres) {
    bool all = true;
    for (int k = 0; k < 8 && all; ++k) {
      const Vec q = c + half * Vec(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
      all = in_some(a, q, 0.0) && in_some(b, q, 0.0);  // within() keeps its own margin
    }
    if (all) return c;
  }
  return std::nullopt;
}

std::string point_text(const Vec& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
  return buf;
}

OverlapResult overlap_impl(const PlacedShape& sa, const PlacedShape& sb, double slack) {
  if (!std::isfinite(slack) || slack < 0) return make_result(Overlap::Unknown, "the slack is not a finite number >= 0");
  const Flat fa = flatten_checked(sa), fb = flatten_checked(sb);
  if (!fa.error.empty()) return make_result(Overlap::Unknown, fa.error);
  if (!fb.error.empty()) return make_result(Overlap::Unknown, fb.error);
  const std::vector<Leaf>& a = fa.leaves;
  const std::vector<Leaf>& b = fb.leaves;
  if (a.empty() || b.empty()) return make_result(Overlap::Disjoint, "an empty union");
  if (a.size() == 1 && b.size() == 1) return leaf_pair(a[0], b[0], slack);

  double scale = 1;
  for (const Leaf& l : a) scale = std::max(scale, l.scale);
  for (const Leaf& l : b) scale = std::max(scale, l.scale);
  const double m = kRel * scale;

  std::optional<OverlapResult> first_touch, first_unknown;
  std::vector<Vec> centres;
  for (const Leaf& x : a) centres.push_back(centroid(x));
  for (const Leaf& y : b) centres.push_back(centroid(y));
  for (const Leaf& x : a)
    for (const Leaf& y : b) {
      const OverlapResult r = leaf_pair(x, y, slack);
      if (r.verdict == Overlap::Overlapping) return make_result(Overlap::Overlapping, "parts " + r.why);
      if (r.verdict == Overlap::Disjoint) continue;
      centres.push_back((centroid(x) + centroid(y)) / 2);
      if (r.verdict == Overlap::Touching && !first_touch) first_touch = r;
      if (r.verdict == Overlap::Unknown && !first_unknown) first_unknown = r;
    }
  if (!first_touch && !first_unknown) return make_result(Overlap::Disjoint, "every pair of parts is apart");
  if (!first_unknown) {
    // Every pair is apart or touching: touching as wholes needs one plane for both footprints.
    Poly oa, ob;
    for (const Leaf& x : a) {
      const Poly p = concat(x.outer);
      oa.insert(oa.end(), p.begin(), p.end());
    }
    for (const Leaf& y : b) {
      const Poly p = concat(y.outer);
      ob.insert(ob.end(), p.begin(), p.end());
    }
    const geometry::SeparationResult whole = geometry::separate(points3(oa), points3(ob), slack);
    if (whole.verdict == Separation::Disjoint) return make_result(Overlap::Disjoint, "the footprints' hulls are apart");
    if (whole.verdict == Separation::Touching)
      return make_result(Overlap::Touching, "one plane separates the footprints within the slack; " + first_touch->why);
  }
  if (const auto w = deep_witness(a, b, centres, slack, m))
    return make_result(Overlap::Overlapping, "the footprints share a region wider than the slack around " + point_text(*w));
  if (first_unknown) return make_result(Overlap::Unknown, "parts " + first_unknown->why);
  return make_result(Overlap::Unknown, "parts touch pairwise (" + first_touch->why +
                                           "), but no single plane separates the footprints within the slack and no shared region wider than the slack was found");
}

// ---- containment --------------------------------------------------------------------------------------

// Whether leaf `in` lies inside convex leaf `out` grown by slack.
bool leaf_inside(const Leaf& in, const Leaf& out, double slack) {
  if (!out.convex) {
    // Each convex piece inside the shape separately (the hull of points in two pieces may leave it).
    for (const Poly& piece : out.inner) {
      Leaf p;
      p.core = piece;
      p.scale = out.scale;
      finish(p);
      if (leaf_inside(in, p, slack)) return true;
    }
    return false;
  }
  const Poly pts = in.kind == LeafKind::Curved ? concat(in.outer) : in.core;
  const double r = in.kind == LeafKind::Swept ? in.radius : 0.0;
  if (pts.empty()) return false;
  // ball(p, r) inside out grown by slack: ball(p, r - slack) inside out (r >= slack), else p within slack - r.
  return std::all_of(pts.begin(), pts.end(), [&](const Vec& p) { return within(out, p, r - slack); });
}

ContainmentResult contained_impl(const PlacedShape& si, const PlacedShape& so, double slack) {
  if (!std::isfinite(slack) || slack < 0) return {Containment::Unknown, "the slack is not a finite number >= 0"};
  const Flat fi = flatten_checked(si), fo = flatten_checked(so);
  if (!fi.error.empty()) return {Containment::Unknown, fi.error};
  if (!fo.error.empty()) return {Containment::Unknown, fo.error};
  const std::vector<Leaf>& in = fi.leaves;
  const std::vector<Leaf>& out = fo.leaves;
  bool all = true;
  for (const Leaf& l : in)
    all = all && std::any_of(out.begin(), out.end(), [&](const Leaf& o) { return leaf_inside(l, o, slack); });
  if (all) return {Containment::Inside, in.size() == 1 ? "inside" : "every part inside one part of the outer shape"};
  for (const Leaf& l : in) {
    Poly witnesses = l.kind == LeafKind::Curved ? concat(l.inner) : l.core;
    if (l.kind == LeafKind::Swept) {
      const Poly p = concat(l.inner);
      witnesses.insert(witnesses.end(), p.begin(), p.end());
    }
    for (const Vec& w : witnesses) {
      if (std::all_of(out.begin(), out.end(), [&](const Leaf& o) { return outside(o, w, slack); }))
        return {Containment::NotInside, "the point " + point_text(w) + " of the " + l.name + " is outside"};
    }
  }
  return {Containment::Unknown,
          "not every part lies inside one convex part of the outer shape, and no point outside was found"};
}

}  // namespace

OverlapResult overlap(const PlacedShape& a, const PlacedShape& b, double slack) {
  try {
    return overlap_impl(a, b, slack);
  } catch (const std::exception& e) {
    return {Overlap::Unknown, std::string("internal error: ") + e.what()};
  } catch (...) {
    return {Overlap::Unknown, "internal error"};
  }
}

ContainmentResult contained(const PlacedShape& inner, const PlacedShape& outer, double slack) {
  try {
    return contained_impl(inner, outer, slack);
  } catch (const std::exception& e) {
    return {Containment::Unknown, std::string("internal error: ") + e.what()};
  } catch (...) {
    return {Containment::Unknown, "internal error"};
  }
}

}  // namespace pgcd::runtime
