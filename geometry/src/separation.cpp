// Exact separation of convex point sets: the only CGAL translation unit.
//
// separate() first tries cheap floating-point separating-axis tests with a rigorous rounding margin along
// a few directions (centroid difference, axes, then Frank-Wolfe iterations towards the closest points of
// the Minkowski difference). Any direction whose certified gap is positive proves disjointness. Only when
// that fails does it compute the exact distance with CGAL::Polytope_distance_d over Gmpzf (the input
// doubles are exact in it); at distance zero it searches a plane within the slack among the axes, the
// centroid difference and the facet normals of both hulls (CGAL::convex_hull_3, exact predicates).
// separated() (the enclosures' question: separated or not) skips the exact distance where its answer is
// already certain: a plane within the slack along the cheap directions, or four points of the Minkowski
// difference whose tetrahedron certainly contains the origin (filtered orientation signs), which makes
// the distance 0.
#include "pgcd/geometry/separation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/Polytope_distance_d.h>
#include <CGAL/Polytope_distance_d_traits_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

namespace pgcd::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = K::Point_3;
using Traits = CGAL::Polytope_distance_d_traits_3<K, CGAL::Gmpzf, double>;
using Distance = CGAL::Polytope_distance_d<Traits>;
// The same with the pricing in exact arithmetic too: Traits prices in doubles, which overflow (or lose
// everything to underflow) when the coordinates are far from 1 (a radius of 1e150 gave a positive
// distance between a box and the prism around it). Slower; used only for such coordinates.
using ExactTraits = CGAL::Polytope_distance_d_traits_3<K, CGAL::Gmpzf, CGAL::Gmpzf>;
using ExactDistance = CGAL::Polytope_distance_d<ExactTraits>;

// Whether every nonzero coordinate lies within [2^-80, 2^80] in magnitude, where the doubles of the
// pricing (products of a few coordinates) neither overflow nor underflow.
bool moderate(const std::vector<Point3>& s) {
  constexpr double kBig = 0x1p80, kSmall = 0x1p-80;
  return std::all_of(s.begin(), s.end(), [&](const Point3& p) {
    return std::all_of(p.begin(), p.end(), [&](double x) {
      const double m = std::fabs(x);
      return m == 0 || (m >= kSmall && m <= kBig);
    });
  });
}

// The exact squared distance of hull(a) and hull(b) as numerator / denominator.
std::pair<CGAL::Gmpzf, CGAL::Gmpzf> exact_squared_distance(const std::vector<Point3>& a, const std::vector<Point3>& b,
                                                           const std::vector<CPoint>& pa, const std::vector<CPoint>& pb) {
  if (moderate(a) && moderate(b)) {
    const Distance d(pa.begin(), pa.end(), pb.begin(), pb.end());
    return {d.squared_distance_numerator(), d.squared_distance_denominator()};
  }
  const ExactDistance d(pa.begin(), pa.end(), pb.begin(), pb.end());
  return {d.squared_distance_numerator(), d.squared_distance_denominator()};
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// Error of a rounded 3-term dot product: |fl(d) - d| <= gamma_3 * sum |n_i x_i| (gamma_3 ~ 3.3e-16), plus
// the rounding of the bound itself and of d -/+ err: 1e-15 relative covers all of it. kAbs covers
// underflow of the products (each at most 2^-1074 off).
constexpr double kRel = 1e-15;
constexpr double kAbs = 1e-300;

double down(double v) { return std::nextafter(v, -kInf); }
double up(double v) { return std::nextafter(v, kInf); }

struct Support {
  double min_lo = kInf;   // <= min over the set of n . x
  double max_hi = -kInf;  // >= max over the set of n . x
  std::size_t argmin = 0;
  std::size_t argmax = 0;
};

// n scaled by a power of two (exact) so that its largest component lies in [0.5, 1): |n|^2 then neither
// overflows nor underflows, and every product n_i x_i stays finite for finite x. nullopt for a zero or
// non-finite direction (nothing sound can be said along it).
std::optional<Point3> normalized(const Point3& n) {
  const double big = std::max({std::fabs(n[0]), std::fabs(n[1]), std::fabs(n[2])});
  if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2]) || !(big > 0)) return std::nullopt;
  int e = 0;
  std::frexp(big, &e);  // big = f 2^e, f in [0.5, 1)
  Point3 r;
  for (std::size_t i = 0; i < 3; ++i) r[i] = std::ldexp(n[i], -e);  // exact unless a component underflows
  // A component that underflows loses bits: the direction is then another one, which is fine (the
  // certificates below are computed along r itself), as long as it is not zero.
  return r;
}

// The bounds of n . x over the set, with rounding margins. The sum of the three products may overflow
// for huge coordinates (then the rounded value says nothing): the support is then the whole line.
Support support(const std::vector<Point3>& s, const Point3& n) {
  Support r;
  double best_min = kInf;
  double best_max = -kInf;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Point3& x = s[i];
    const double d = n[0] * x[0] + n[1] * x[1] + n[2] * x[2];
    const double m = std::fabs(n[0] * x[0]) + std::fabs(n[1] * x[1]) + std::fabs(n[2] * x[2]);
    if (!std::isfinite(d) || !std::isfinite(m)) {
      r.min_lo = -kInf;
      r.max_hi = kInf;
      return r;
    }
    const double err = m * kRel + kAbs;
    r.min_lo = std::min(r.min_lo, d - err);
    r.max_hi = std::max(r.max_hi, d + err);
    if (d < best_min) best_min = d, r.argmin = i;
    if (d > best_max) best_max = d, r.argmax = i;
  }
  return r;
}

// Upper and lower bounds of |n|.
double norm_up(const Point3& n) { return up(up(std::sqrt(up(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * (1 + 1e-15)))); }
double norm_down(const Point3& n) {
  return std::max(0.0, down(down(std::sqrt(down(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * (1 - 1e-15)))));
}

// A certified positive gap along n (either orientation): a lower bound of the distance, else 0. n must
// be normalized() (|n|^2 in [0.25, 3]: no overflow, no underflow in norm_up).
double certified_gap(const Support& sa, const Support& sb, const Point3& n) {
  double gap = std::max(sb.min_lo - sa.max_hi, sa.min_lo - sb.max_hi);
  if (!(gap > 0)) return 0.0;
  gap = down(gap);
  const double nu = norm_up(n);
  if (!(gap > 0) || !(nu > 0) || !std::isfinite(nu)) return 0.0;
  return std::max(0.0, down(gap / nu));
}

// Whether the sets overlap by at most `slack` across a plane normal to n (either orientation); n as for
// certified_gap (a norm that overflowed would allow any overlap).
bool within_slack(const Support& sa, const Support& sb, const Point3& n, double slack) {
  const double nd = norm_down(n);
  if (!std::isfinite(nd)) return false;
  const double allowed = down(slack * nd);
  if (!(allowed > 0) || !std::isfinite(allowed)) return false;
  const double over1 = up(sa.max_hi - sb.min_lo);
  const double over2 = up(sb.max_hi - sa.min_lo);
  return over1 <= allowed || over2 <= allowed;
}

// The two tests along any direction: normalized first, nothing along a zero or non-finite one.
double gap_along(const std::vector<Point3>& a, const std::vector<Point3>& b, const Point3& dir) {
  const auto n = normalized(dir);
  if (!n) return 0.0;
  return certified_gap(support(a, *n), support(b, *n), *n);
}
bool slack_along(const std::vector<Point3>& a, const std::vector<Point3>& b, const Point3& dir, double slack) {
  const auto n = normalized(dir);
  if (!n) return false;
  return within_slack(support(a, *n), support(b, *n), *n, slack);
}

Point3 centroid(const std::vector<Point3>& s) {
  Point3 c{0, 0, 0};
  for (const Point3& p : s) {
    for (int i = 0; i < 3; ++i) c[i] += p[i];
  }
  for (int i = 0; i < 3; ++i) c[i] /= static_cast<double>(s.size());
  return c;
}

bool finite(const std::vector<Point3>& s) {
  return std::all_of(s.begin(), s.end(), [](const Point3& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  });
}

std::vector<CPoint> to_cgal(const std::vector<Point3>& s) {
  std::vector<CPoint> r;
  r.reserve(s.size());
  for (const Point3& p : s) r.emplace_back(p[0], p[1], p[2]);
  return r;
}

// Facet normals of hull(s) in doubles (any direction is fine: each is re-checked with margins).
Point3 plane_normal(const CPoint& p, const CPoint& q, const CPoint& r) {
  const double ux = q.x() - p.x(), uy = q.y() - p.y(), uz = q.z() - p.z();
  const double vx = r.x() - p.x(), vy = r.y() - p.y(), vz = r.z() - p.z();
  return {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
}

void facet_normals(const std::vector<CPoint>& s, std::vector<Point3>& out) {
  if (s.size() < 3) return;
  // convex_hull_3's vertex/face output needs a full-dimensional set: a flat set (a footprint piece on a
  // plane, e.g. a disk of zero height) contributes its plane's normal, a collinear one nothing.
  std::size_t i1 = 1;
  while (i1 < s.size() && s[i1] == s[0]) ++i1;
  std::size_t i2 = i1 + 1;
  while (i2 < s.size() && CGAL::collinear(s[0], s[i1], s[i2])) ++i2;
  if (i1 >= s.size() || i2 >= s.size()) return;
  std::size_t i3 = i2 + 1;
  while (i3 < s.size() && CGAL::orientation(s[0], s[i1], s[i2], s[i3]) == CGAL::COPLANAR) ++i3;
  if (i3 >= s.size()) {
    const Point3 n = plane_normal(s[0], s[i1], s[i2]);
    if (n[0] != 0 || n[1] != 0 || n[2] != 0) out.push_back(n);
    return;
  }
  // CGAL 5.5 has no (range, points, faces) overload; (first, last, vertices, faces) would bind to the
  // polygon-mesh one with a vector as the mesh. A Surface_mesh is the documented output.
  CGAL::Surface_mesh<CPoint> mesh;
  CGAL::convex_hull_3(s.begin(), s.end(), mesh);
  for (const auto f : mesh.faces()) {
    std::vector<CPoint> corner;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) corner.push_back(mesh.point(v));
    if (corner.size() < 3) continue;
    const Point3 n = plane_normal(corner[0], corner[1], corner[2]);
    if (n[0] != 0 || n[1] != 0 || n[2] != 0) out.push_back(n);
  }
}

// A point of the Minkowski difference hull(a) - hull(b): a[i] - b[j], or the origin (both null).
struct MinkowskiPoint {
  const Point3* a = nullptr;
  const Point3* b = nullptr;
};

// The sign of det[q - p, r - p, s - p] (orientation of the four points) when it is certain in spite of
// the rounding of the differences and of the determinant (0: not certain). Each entry is
// (q_a - q_b) - (p_a - p_b), within 3.01 u m of the real one, m the sum of the four magnitudes; the
// determinant's error is then below ~18 u times the permanent of the m matrix: 1e-13 times that
// (about 450 u) is far beyond it.
int certain_orientation(const MinkowskiPoint& p, const MinkowskiPoint& q, const MinkowskiPoint& r,
                        const MinkowskiPoint& s) {
  double e[3][3];
  double m[3][3];
  const MinkowskiPoint* rows[3] = {&q, &r, &s};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double xa = rows[i]->a ? (*rows[i]->a)[k] : 0.0, xb = rows[i]->b ? (*rows[i]->b)[k] : 0.0;
      const double pa = p.a ? (*p.a)[k] : 0.0, pb = p.b ? (*p.b)[k] : 0.0;
      e[i][k] = (xa - xb) - (pa - pb);
      m[i][k] = std::fabs(xa) + std::fabs(xb) + std::fabs(pa) + std::fabs(pb);
    }
  }
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                     e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                     e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  const double perm = m[0][0] * (m[1][1] * m[2][2] + m[1][2] * m[2][1]) +
                      m[0][1] * (m[1][0] * m[2][2] + m[1][2] * m[2][0]) +
                      m[0][2] * (m[1][0] * m[2][1] + m[1][1] * m[2][0]);
  if (!std::isfinite(det) || !std::isfinite(perm) || perm < 1e-250) return 0;
  const double bound = 1e-13 * perm;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return 0;
}

// Whether the origin lies strictly inside the tetrahedron of four Minkowski points (certain signs):
// then hull(a) and hull(b) share a point, and their exact distance is 0.
bool origin_inside(const MinkowskiPoint& p0, const MinkowskiPoint& p1, const MinkowskiPoint& p2,
                   const MinkowskiPoint& p3) {
  const MinkowskiPoint o;
  const int s = certain_orientation(p0, p1, p2, p3);
  if (s == 0) return false;
  return certain_orientation(o, p1, p2, p3) == s && certain_orientation(p0, o, p2, p3) == s &&
         certain_orientation(p0, p1, o, p3) == s && certain_orientation(p0, p1, p2, o) == s;
}

// The point of the Minkowski difference farthest along n: a's farthest point minus b's nearest.
MinkowskiPoint minkowski_support(const std::vector<Point3>& a, const std::vector<Point3>& b, const Point3& n) {
  auto extreme = [&](const std::vector<Point3>& s, double sign) {
    std::size_t best = 0;
    double value = -kInf;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double d = sign * (n[0] * s[i][0] + n[1] * s[i][1] + n[2] * s[i][2]);
      if (d > value) value = d, best = i;
    }
    return &s[best];
  };
  return {extreme(a, 1.0), extreme(b, -1.0)};
}

// Whether the Minkowski points farthest along the four directions of a regular tetrahedron (in a few
// orientations), or some four of the Frank-Wolfe vertices (the last few distinct ones), surround the
// origin.
// The distance from the origin to the nearest face plane of the tetrahedron p (the origin inside it):
// a ball of that radius about the origin lies in the tetrahedron. Floating point, made smaller by a
// margin far beyond its rounding; 0 when a face is degenerate.
double inner_radius(const std::array<MinkowskiPoint, 4>& p) {
  auto at = [](const MinkowskiPoint& m) {
    return Point3{(*m.a)[0] - (*m.b)[0], (*m.a)[1] - (*m.b)[1], (*m.a)[2] - (*m.b)[2]};
  };
  const std::array<Point3, 4> q{at(p[0]), at(p[1]), at(p[2]), at(p[3])};
  double r = kInf, scale = 0;
  for (const Point3& v : q) scale = std::max({scale, std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
  for (int skip = 0; skip < 4; ++skip) {
    std::array<Point3, 3> f;
    for (int i = 0, k = 0; i < 4; ++i)
      if (i != skip) f[static_cast<std::size_t>(k++)] = q[static_cast<std::size_t>(i)];
    const Point3 u{f[1][0] - f[0][0], f[1][1] - f[0][1], f[1][2] - f[0][2]};
    const Point3 v{f[2][0] - f[0][0], f[2][1] - f[0][1], f[2][2] - f[0][2]};
    const Point3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0) || !std::isfinite(len)) return 0.0;
    r = std::min(r, std::fabs(n[0] * f[0][0] + n[1] * f[0][1] + n[2] * f[0][2]) / len);
  }
  return std::max(0.0, r * (1 - 1e-6) - 1e-9 * (1 + scale));
}

// Whether the Frank-Wolfe vertices or four support points certainly surround the origin; `found` gets
// such a tetrahedron.
bool certainly_intersect(const std::vector<Point3>& a, const std::vector<Point3>& b,
                         const std::vector<MinkowskiPoint>& visited, std::array<MinkowskiPoint, 4>* found = nullptr) {
  const double c = std::sqrt(0.5);
  const std::array<std::array<Point3, 4>, 4> sets{{
      {{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}},
      {{{-1, -1, -1}, {-1, 1, 1}, {1, -1, 1}, {1, 1, -1}}},
      {{{0, 2 * c, 1}, {2 * c, 0, -1}, {0, -2 * c, 1}, {-2 * c, 0, -1}}},
      {{{0, 2 * c, -1}, {2 * c, 0, 1}, {0, -2 * c, -1}, {-2 * c, 0, 1}}},
  }};
  for (const auto& set : sets) {
    const MinkowskiPoint p0 = minkowski_support(a, b, set[0]), p1 = minkowski_support(a, b, set[1]);
    const MinkowskiPoint p2 = minkowski_support(a, b, set[2]), p3 = minkowski_support(a, b, set[3]);
    if (origin_inside(p0, p1, p2, p3)) {
      if (found != nullptr) *found = {p0, p1, p2, p3};
      return true;
    }
  }
  std::vector<MinkowskiPoint> last;
  for (std::size_t i = visited.size(); i-- > 0 && last.size() < 8;) {
    const bool seen = std::any_of(last.begin(), last.end(), [&](const MinkowskiPoint& q) {
      return q.a == visited[i].a && q.b == visited[i].b;
    });
    if (!seen) last.push_back(visited[i]);
  }
  const std::size_t n = last.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k)
        for (std::size_t l = k + 1; l < n; ++l)
          if (origin_inside(last[i], last[j], last[k], last[l])) {
            if (found != nullptr) *found = {last[i], last[j], last[k], last[l]};
            return true;
          }
  return false;
}

// GJK on the Minkowski difference a - b (a simplex of support points moved towards the origin), in
// floating point. Its answers are only candidates: `tetrahedron` is set to four support points that
// seemed to surround the origin (origin_inside() certifies them or not), `direction` to the last search
// direction when a support point fell short of the origin along it (a separating direction to certify
// with gap_along). The face normals are oriented against the opposite vertex, so a wrong orientation
// from rounding costs iterations, never a verdict.
struct GjkResult {
  enum Kind { Undecided, Surrounds, Apart } kind = Undecided;
  std::array<MinkowskiPoint, 4> tetrahedron{};
  Point3 direction{};
};

GjkResult gjk(const std::vector<Point3>& a, const std::vector<Point3>& b, const Point3& start) {
  using V = Point3;
  auto sub = [](const V& x, const V& y) { return V{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  auto dot = [](const V& x, const V& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  auto cross = [](const V& x, const V& y) {
    return V{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  auto neg = [](const V& x) { return V{-x[0], -x[1], -x[2]}; };
  auto at = [](const MinkowskiPoint& m) { return V{(*m.a)[0] - (*m.b)[0], (*m.a)[1] - (*m.b)[1], (*m.a)[2] - (*m.b)[2]}; };
  auto zero = [&](const V& x) { return !(dot(x, x) > 0) || !std::isfinite(dot(x, x)); };
  GjkResult r;
  std::vector<MinkowskiPoint> simplex;  // the newest point last
  V d = zero(start) ? V{1, 0, 0} : start;
  simplex.push_back(minkowski_support(a, b, d));
  d = neg(at(simplex[0]));
  for (int it = 0; it < 48; ++it) {
    if (zero(d)) return r;  // the origin on the simplex: the exact phase decides
    const auto n = normalized(d);
    if (!n) return r;
    d = *n;
    const MinkowskiPoint p = minkowski_support(a, b, d);
    if (dot(at(p), d) < 0) {
      r.kind = GjkResult::Apart;
      r.direction = d;
      return r;
    }
    for (const MinkowskiPoint& q : simplex) {
      if (q.a == p.a && q.b == p.b) return r;  // no progress
    }
    simplex.push_back(p);
    const V A = at(simplex.back()), AO = neg(A);
    if (simplex.size() == 2) {
      const V AB = sub(at(simplex[0]), A);
      if (dot(AB, AO) > 0) {
        d = cross(cross(AB, AO), AB);
      } else {
        simplex.erase(simplex.begin());
        d = AO;
      }
      continue;
    }
    // The triangle (or the faces of the tetrahedron through A) nearest the origin: reduce to it.
    auto triangle = [&](std::size_t i, std::size_t j) {  // the triangle simplex[i], simplex[j], A
      const MinkowskiPoint pi = simplex[i], pj = simplex[j], pa = simplex.back();
      const V B = at(pi), C = at(pj), AB = sub(B, A), AC = sub(C, A);
      V ABC = cross(AB, AC);
      if (dot(cross(ABC, AC), AO) > 0) {
        if (dot(AC, AO) > 0) {
          simplex = {pj, pa};
          d = cross(cross(AC, AO), AC);
          return;
        }
      } else if (dot(cross(AB, ABC), AO) <= 0) {
        simplex = {pi, pj, pa};
        d = dot(ABC, AO) > 0 ? ABC : neg(ABC);
        return;
      }
      if (dot(AB, AO) > 0) {
        simplex = {pi, pa};
        d = cross(cross(AB, AO), AB);
      } else {
        simplex = {pa};
        d = AO;
      }
    };
    if (simplex.size() == 3) {
      triangle(0, 1);
      continue;
    }
    // A tetrahedron: the origin beyond one of the three faces through A (outward normals, oriented
    // against the vertex opposite each face), or inside.
    const std::array<std::array<std::size_t, 3>, 3> faces{{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}}};
    bool outside = false;
    for (const auto& f : faces) {
      const V B = at(simplex[f[0]]), C = at(simplex[f[1]]), D = at(simplex[f[2]]);
      V normal = cross(sub(B, A), sub(C, A));
      if (dot(normal, sub(D, A)) > 0) normal = neg(normal);
      if (dot(normal, AO) > 0) {
        simplex = {simplex[f[0]], simplex[f[1]], simplex[3]};
        triangle(0, 1);
        outside = true;
        break;
      }
    }
    if (outside) continue;
    r.kind = GjkResult::Surrounds;
    r.tetrahedron = {simplex[0], simplex[1], simplex[2], simplex[3]};
    return r;
  }
  return r;
}

}  // namespace

namespace {

// separate(); with `any_plane`, a plane within the slack along the cheap directions (the centroid
// difference, the axes, the Frank-Wolfe direction) is accepted before the exact phase: the verdict is then
// Touching even where the exact distance is positive (separated() does not tell the two apart).
SeparationResult separate_impl(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack, bool any_plane) {
  SeparationResult result;
  if (a.empty() || b.empty()) {
    result.verdict = Separation::Disjoint;
    result.distance = kInf;
    return result;
  }
  if (!finite(a) || !finite(b)) return result;  // nothing sound to say

  // Cheap phase: certified separating axes.
  const Point3 ca = centroid(a);
  const Point3 cb = centroid(b);
  std::vector<Point3> directions{{cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Point3& n : directions) {
    const double gap = gap_along(a, b, n);
    if (gap > 0) return {Separation::Disjoint, gap};
  }
  // GJK next (a few iterations where Frank-Wolfe takes all of its 24): a certified gap, or, without slack,
  // a certified tetrahedron about the origin (the hulls meet: Overlapping, the exact distance being 0).
  // Otherwise, and for the slack's planes, Frank-Wolfe and the exact phase below as before.
  const GjkResult early = gjk(a, b, directions[0]);
  if (early.kind == GjkResult::Apart) {
    const double gap = gap_along(a, b, early.direction);
    if (gap > 0) return {Separation::Disjoint, gap};
  } else if (early.kind == GjkResult::Surrounds && any_plane && !(slack > 0) &&
             origin_inside(early.tetrahedron[0], early.tetrahedron[1], early.tetrahedron[2], early.tetrahedron[3])) {
    result.verdict = Separation::Overlapping;
    return result;
  }
  // Frank-Wolfe on the Minkowski difference a - b: v approaches its point closest to the origin, and
  // -v is then the best separating direction.
  Point3 v{ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]};
  std::vector<MinkowskiPoint> visited;  // the Frank-Wolfe vertices
  for (int it = 0; it < 24; ++it) {
    const auto normal = normalized({-v[0], -v[1], -v[2]});
    if (!normal) break;  // zero, or overflowed: no better direction from here
    const Point3& n = *normal;
    const Support sa = support(a, n);
    const Support sb = support(b, n);
    const double gap = certified_gap(sa, sb, n);
    if (gap > 0) return {Separation::Disjoint, gap};
    const Point3& pa = a[sa.argmax];  // minimises v . x over a
    const Point3& pb = b[sb.argmin];  // maximises v . y over b
    if (any_plane) visited.push_back({&pa, &pb});
    const Point3 s{pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
    const Point3 d{v[0] - s[0], v[1] - s[1], v[2] - s[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double vd = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
    const double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (!(dd > 0) || !std::isfinite(dd) || vd <= 1e-12 * vv) break;  // converged: the floating-point gap is no better
    const double lambda = std::min(1.0, vd / dd);
    for (int i = 0; i < 3; ++i) v[i] -= lambda * d[i];
  }

  if (any_plane && slack > 0) {
    directions.push_back({-v[0], -v[1], -v[2]});
    for (const Point3& n : directions) {
      if (slack_along(a, b, n, slack)) {
        result.verdict = Separation::Touching;
        return result;
      }
    }
    directions.pop_back();
  }

  // Exact phase. Where four Frank-Wolfe vertices certainly surround the origin, the hulls share a
  // point: the exact distance is 0 without computing it.
  const std::vector<CPoint> pa = to_cgal(a);
  const std::vector<CPoint> pb = to_cgal(b);
  std::array<MinkowskiPoint, 4> around{};
  bool meet = any_plane && certainly_intersect(a, b, visited, &around);
  if (!meet && early.kind == GjkResult::Surrounds &&
      origin_inside(early.tetrahedron[0], early.tetrahedron[1], early.tetrahedron[2], early.tetrahedron[3])) {
    // GJK's tetrahedron of support points about the origin: the hulls meet, no exact distance needed.
    meet = any_plane;
    around = early.tetrahedron;
  }
  std::pair<CGAL::Gmpzf, CGAL::Gmpzf> exact{CGAL::Gmpzf(0), CGAL::Gmpzf(1)};
  if (!meet) exact = exact_squared_distance(a, b, pa, pb);
  const CGAL::Gmpzf& num = exact.first;
  if (!CGAL::is_zero(num)) {
    const CGAL::Gmpzf& den = exact.second;
    const std::pair<double, double> n = CGAL::to_interval(num);
    const std::pair<double, double> m = CGAL::to_interval(den);
    double sq = m.second > 0 ? down(n.first / m.second) : 0.0;
    sq = std::max(0.0, sq);
    result.verdict = Separation::Disjoint;
    result.distance = std::max(0.0, down(down(std::sqrt(sq))));
    return result;
  }
  // Overlapping by more than the slack across every plane: a ball of radius > slack about the origin lies
  // in the Minkowski difference a - b (inside a tetrahedron of its points), so along every unit n both
  // overlaps, h(n) and h(-n) of a - b, exceed the slack. The facet normals (two convex hulls) could not
  // help; this only spares them (a wrong call here would leave a box undecided, never decide one).
  if (slack > 0 && meet && inner_radius(around) > 2 * slack) {
    result.verdict = Separation::Overlapping;
    return result;
  }
  if (slack > 0) {
    directions.push_back({-v[0], -v[1], -v[2]});
    facet_normals(pa, directions);
    facet_normals(pb, directions);
    for (const Point3& n : directions) {
      if (slack_along(a, b, n, slack)) {
        result.verdict = Separation::Touching;
        return result;
      }
    }
  }
  result.verdict = Separation::Overlapping;
  return result;
}

}  // namespace

SeparationResult separate(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack) {
  return separate_impl(a, b, slack, false);
}

bool separated(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack) {
  return separate_impl(a, b, slack, true).verdict != Separation::Overlapping;
}

Separation classify(const std::vector<Point3>& a, const std::vector<Point3>& b, double slack) {
  return separate_impl(a, b, slack, true).verdict;
}

std::vector<Point3> extreme_points(const std::vector<Point3>& points) {
  if (points.size() <= 4 || !finite(points)) return points;
  const std::vector<CPoint> in = to_cgal(points);
  std::vector<CPoint> out;
  try {
    CGAL::extreme_points_3(in, std::back_inserter(out));
  } catch (...) {
    return points;
  }
  if (out.empty()) return points;
  std::vector<Point3> r;
  r.reserve(out.size());
  for (const CPoint& p : out) r.push_back({p.x(), p.y(), p.z()});  // Epick stores the input doubles
  return r;
}

}  // namespace pgcd::geometry
