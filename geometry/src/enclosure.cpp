// Sound polytope enclosures of symbolic shapes over a box of states; see enclosure.h.
//
// Outer enclosure, the argument in full. For a kind, `local_pieces` gives convex pieces as lists of
// interval boxes V_k in the shape's frame such that, for EVERY value of the arguments within their
// intervals, the shape is contained in the union over pieces of hull{v_k} for some choice of real
// vertices v_k in V_k (each box contains one exact vertex of a circumscribed polytope; all constants
// such as cos(2 pi k / N) are themselves interval enclosures). At a state s of the box the world shape is
// R(s) S + t(s), and R(s) v_k + t(s) lies in the interval box [R][V_k] + [t] (interval arithmetic with
// outward rounding), which is the hull of its eight corners; so hull{corners of all boxes} contains
// R(s) hull{v_k} + t(s) for every state s: the union of these hulls contains the shape on the whole box.
//
// Inner test: the shape's membership conditions (shape_membership.cpp) are evaluated directly with
// interval arithmetic over the box on the local coordinates R(s)^T (p - t(s)) of every point p; where the
// set is convex (all kinds but ring and sector) the conditions are convex in the point, so all points
// certainly inside imply the hull certainly inside. Ring and sector are tested against convex subsets:
// a half-plane n . v >= r1 |n| (which excludes the hole) cut by the disk of radius r2 and, for a sector,
// a wedge of angle < pi inside its angular range.
#include "pgcd/geometry/enclosure.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "pgcd/geometry/separation.h"

namespace pgcd::geometry {
namespace {

using frontend::ShapeKind;
using solver::Interval;
using solver::TermId;
using IV = std::array<Interval, 3>;
using LocalPiece = std::vector<IV>;


Interval P(double v) { return Interval::point(v); }

// The corners of an interval box (one value per zero-width interval).
void box_corners(const IV& w, std::vector<Point3>& out) {
  const int nx = w[0].is_point() ? 1 : 2, ny = w[1].is_point() ? 1 : 2, nz = w[2].is_point() ? 1 : 2;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) out.push_back({i ? w[0].hi : w[0].lo, j ? w[1].hi : w[1].lo, k ? w[2].hi : w[2].lo});
    }
  }
}

// The exact angle 2 pi k / n (as an enclosure).
Interval turn(double k, int n) { return solver::pi_interval() * P(2.0 * k) / P(n); }

// Enclosure of both the real cos / sin of k pi / 3 and the doubles shape_membership computes for them.
// Computed once (k = 0..5): every hexagonal prism of every box reads them.
struct HexTrig {
  std::array<Interval, 6> cos, sin;
};
const HexTrig& hex_trig() {
  static const HexTrig t = [] {
    HexTrig h;
    for (int i = 0; i < 6; ++i) {
      const Interval a = solver::pi_interval() * P(i) / P(3);
      h.cos[static_cast<std::size_t>(i)] = solver::hull(solver::cos(a), P(std::cos(i * M_PI / 3)));
      h.sin[static_cast<std::size_t>(i)] = solver::hull(solver::sin(a), P(std::sin(i * M_PI / 3)));
    }
    return h;
  }();
  return t;
}
Interval hex_cos(int k) { return hex_trig().cos[static_cast<std::size_t>(k)]; }
Interval hex_sin(int k) { return hex_trig().sin[static_cast<std::size_t>(k)]; }

// The intervals of the shape's terms over a box, computed on demand: the context is shared by every VC
// of a model (tens of thousands of terms), and a shape reads only a few hundred of them.
class Values {
 public:
  Values(const solver::Context& ctx, const solver::Box& box) : ctx_(ctx), box_(box) {}
  // The interval of a term; an empty interval (undefined somewhere on the box) marks failure.
  Interval operator()(TermId t) {
    if (t < 0 || static_cast<std::size_t>(t) >= ctx_.term_count()) {
      ok_ = false;
      return P(0);
    }
    const Interval v = value(t);
    // Empty: undefined somewhere on the box. A bound at the wrong infinity ([inf, inf], [-inf, -inf]):
    // the term is no real number at any state (an overflow, a division by zero folded to infinity), so
    // nothing about the shape can be shown (an unbounded but real range, [lo, inf], is fine).
    if (v.is_empty() || v.lo == std::numeric_limits<double>::infinity() ||
        v.hi == -std::numeric_limits<double>::infinity()) {
      ok_ = false;
      return P(0);
    }
    return v;
  }
  Interval scalar(const SymShape& s, std::size_t i, double absent = 0.0) {
    return i < s.scalars.size() ? (*this)(s.scalars[i]) : P(absent);
  }
  IV point(const SymPoint& p) { return {(*this)(p.c[0]), (*this)(p.c[1]), (*this)(p.c[2])}; }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  Interval value(TermId t) {
    if (const Interval* known = memo_.find(t)) return *known;
    const solver::TermNode& n = ctx_.term(t);
    Interval v;
    if (n.op == solver::Op::Var) {
      v = box_[static_cast<std::size_t>(n.n)];
    } else {
      const Interval none = Interval::empty();
      const Interval a = n.a >= 0 ? value(n.a) : none;
      const Interval b = n.b >= 0 ? value(n.b) : none;
      v = solver::apply(n, a, b);
    }
    memo_.insert(t, v);
    return v;
  }

  // Open addressing with linear probing (term ids are >= 0; -1 marks a free slot): a shape reads a few
  // hundred terms, and a node-based map spent more time in malloc than in the arithmetic.
  class Memo {
   public:
    const Interval* find(TermId t) const {
      if (slots_.empty()) return nullptr;
      for (std::size_t i = hash(t);; i = (i + 1) & mask()) {
        if (slots_[i].first == t) return &slots_[i].second;
        if (slots_[i].first < 0) return nullptr;
      }
    }
    void insert(TermId t, const Interval& v) {
      if (2 * (count_ + 1) > slots_.size()) grow();
      std::size_t i = hash(t);
      while (slots_[i].first >= 0 && slots_[i].first != t) i = (i + 1) & mask();
      if (slots_[i].first < 0) ++count_;
      slots_[i] = {t, v};
    }

   private:
    [[nodiscard]] std::size_t mask() const { return slots_.size() - 1; }
    [[nodiscard]] std::size_t hash(TermId t) const {
      return (static_cast<std::size_t>(t) * 0x9E3779B97F4A7C15ull >> 20) & mask();
    }
    void grow() {
      std::vector<std::pair<TermId, Interval>> old;
      old.swap(slots_);
      slots_.assign(old.empty() ? 256 : 2 * old.size(), {TermId{-1}, Interval()});
      count_ = 0;
      for (const auto& [t, v] : old) {
        if (t >= 0) insert(t, v);
      }
    }
    std::vector<std::pair<TermId, Interval>> slots_;
    std::size_t count_ = 0;
  };

  const solver::Context& ctx_;
  const solver::Box& box_;
  Memo memo_;
  bool ok_ = true;
};

int segments(const EnclosureOptions& o) { return std::max(3, o.circle_segments); }

// ---------------------------------------------------------------------------------------------------
// Outer enclosures in local coordinates.

// The regular n-gon circumscribed about the circle of radius `radius` (>= 0) at height z, vertices at
// angles 2 pi k / n.
// The enclosures cos(pi / n) and cos / sin of turn(k, n), k < n, that circumscribed_polygon reads: the
// same intervals every time, computed once per thread and n (every enclosure of a circle needs them).
struct UnitPolygon {
  Interval cos_half_step;
  std::vector<std::pair<Interval, Interval>> cos_sin;
};

const UnitPolygon& unit_polygon(int n) {
  thread_local std::unordered_map<int, UnitPolygon> cache;
  const auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  UnitPolygon u;
  u.cos_half_step = solver::cos(solver::pi_interval() / P(n));
  for (int k = 0; k < n; ++k) {
    const Interval a = turn(k, n);
    u.cos_sin.emplace_back(solver::cos(a), solver::sin(a));
  }
  return cache.emplace(n, std::move(u)).first->second;
}

// The vertices are doubles (points, which halve the interval products of every placement of them): the
// n-gon of vertex radius rho' = rho (1 + 1e-12), rho = radius / cos(pi / n), has inradius radius (1 +
// 1e-12), and rounding its vertices moves each by less than 1e-15 rho'. A convex polygon whose vertices
// move by at most d holds the old one shrunk by any d' > d (a point outside it would have a point of
// that ball farther than d from the new one), so the rounded polygon still holds the circle.
void circumscribed_polygon(double radius, Interval z, int n, LocalPiece& out) {
  const UnitPolygon& u = unit_polygon(n);
  const double rho = (P(radius) / u.cos_half_step * P(1 + 1e-12)).hi;
  for (int k = 0; k < n; ++k) {
    const auto& [c, s] = u.cos_sin[static_cast<std::size_t>(k)];
    out.push_back({P(rho * c.mid()), P(rho * s.mid()), z});
  }
}

// Half of a ball of radius `radius` centred at height z0, towards +z (dir = 1) or -z (dir = -1): the
// solid of revolution of the meridian polygon with vertices at latitudes phi_j = j * delta (j = 0..bands,
// delta = (pi/2) / bands) on the circle of radius radius / cos(delta / 2), whose edges are tangent to the
// circle of radius `radius`; each latitude circle is replaced by its circumscribed n-gon (the solid of
// revolution is the hull of its latitude circles, each inside its polygon). At phi = 0 the ring radius is
// radius / cos(delta / 2) >= radius, so the equatorial disk is covered too.
void half_ball(double radius, double z0, int dir, int bands, int n, LocalPiece& out) {
  const Interval delta = solver::pi_interval() / P(2.0 * bands);
  const Interval big = P(radius) / solver::cos(delta / P(2));
  for (int j = 0; j <= bands; ++j) {
    const Interval phi = delta * P(j);
    const Interval z = P(z0) + P(dir) * big * solver::sin(phi);
    if (j == bands) {
      out.push_back({P(0), P(0), z});  // the pole: a ring of radius 0 (cos(pi/2) enclosure contains 0)
      continue;
    }
    const Interval ring = big * solver::cos(phi);
    circumscribed_polygon(solver::max(ring, P(0)).hi, z, n, out);
  }
}

int half_bands(const EnclosureOptions& o) { return std::max(1, (o.sphere_bands + 1) / 2); }

// Annular sectors between the real angles th[j] and th[j+1] (each step <= 2 pi / n < pi), radii
// r_in <= rho <= r_out, 0 <= z <= h: per step the hull of the inner chord's endpoints (the inner arc lies
// beyond the chord) and of the outer arc's endpoints and the intersection of its end tangents (the outer
// arc lies inside them), at both heights.
void annular_pieces(double r_in, double r_out, double h, const std::vector<Interval>& th, const Interval& step,
                    std::vector<LocalPiece>& out) {
  const Interval tangent = P(r_out) / solver::cos(step / P(2));
  // cos and sin of each angle once (each is an end of two pieces, at two heights).
  std::vector<Interval> c(th.size()), s(th.size());
  for (std::size_t j = 0; j < th.size(); ++j) {
    c[j] = solver::cos(th[j]);
    s[j] = solver::sin(th[j]);
  }
  for (std::size_t j = 0; j + 1 < th.size(); ++j) {
    LocalPiece piece;
    const Interval mid = th[j] + step / P(2);
    const Interval cm = solver::cos(mid), sm = solver::sin(mid);
    for (const double z : {0.0, h}) {
      for (const std::size_t e : {j, j + 1}) {
        piece.push_back({P(r_in) * c[e], P(r_in) * s[e], P(z)});
        piece.push_back({P(r_out) * c[e], P(r_out) * s[e], P(z)});
      }
      piece.push_back({tangent * cm, tangent * sm, P(z)});
    }
    out.push_back(std::move(piece));
  }
}

void ring_pieces(double r_in, double r_out, double h, int n, std::vector<LocalPiece>& out) {
  std::vector<Interval> th;
  for (int k = 0; k <= n; ++k) th.push_back(turn(k, n));
  annular_pieces(r_in, r_out, h, th, turn(1, n), out);
}

// An axis-aligned box [lo, hi] (already rounded outward).
LocalPiece box_piece(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  LocalPiece piece;
  for (int m = 0; m < 8; ++m) {
    piece.push_back({P((m & 1) ? hi[0] : lo[0]), P((m & 2) ? hi[1] : lo[1]), P((m & 4) ? hi[2] : lo[2])});
  }
  return piece;
}

// Whether the polygon p (xy) is certainly not collinear at any state: some triple has a cross product
// bounded away from 0 (then in_polygon's "same side of every edge" set lies in the hull of the vertices).
bool certainly_proper(const std::vector<IV>& p) {
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    for (std::size_t k = i + 1; k < p.size(); ++k) {
      const Interval c = (p[i][0] - p[0][0]) * (p[k][1] - p[0][1]) - (p[i][1] - p[0][1]) * (p[k][0] - p[0][0]);
      if (c.lo > 0 || c.hi < 0) return true;
    }
  }
  return false;
}

class Outer {
 public:
  Outer(const solver::Context& ctx, const solver::Box& box, const EnclosureOptions& o, std::string* error)
      : val_(ctx, box), o_(o), error_(error) {}

  // With `boxes`, every piece also gets the list of interval boxes whose corners are its points (an
  // empty list for a hull piece, whose points come from elsewhere), in the order of the pieces.
  void capture(std::vector<std::vector<IV>>* boxes) { boxes_ = boxes; }
  // Without sorting, the points keep their duplicates (same hull, same bounds; no extreme_points either).
  void set_sorted(bool sorted) { sorted_ = sorted; }

  // The shape's convex pieces in its own frame (every kind but hull and union), as vertex boxes.
  bool local(const SymShape& s, std::vector<LocalPiece>& out) {
    return s.kind != ShapeKind::Hull && s.kind != ShapeKind::Union && local_pieces(s, out) && val_.ok();
  }
  Values& values() { return val_; }

  bool world(const SymShape& s, std::vector<ConvexPiece>& out) {
    if (s.kind == ShapeKind::Union) {
      for (const SymShape& part : s.parts) {
        if (!world(part, out)) return false;
      }
      return true;
    }
    if (s.kind == ShapeKind::Hull) {
      std::vector<ConvexPiece> parts;
      std::vector<std::vector<IV>>* const boxes = boxes_;
      boxes_ = nullptr;  // the parts' boxes are not this piece's
      for (const SymShape& part : s.parts) {
        if (!world(part, parts)) {
          boxes_ = boxes;
          return false;
        }
      }
      boxes_ = boxes;
      ConvexPiece piece;
      for (ConvexPiece& p : parts) piece.points.insert(piece.points.end(), p.points.begin(), p.points.end());
      for (const SymPoint& p : s.points) corners(val_.point(p), piece.points);
      if (!val_.ok()) return fail("a term of the shape is undefined on the box");
      if (boxes_ != nullptr) boxes_->emplace_back();
      return finish(piece, out);
    }
    std::vector<LocalPiece> local;
    if (!local_pieces(s, local)) return false;
    std::array<Interval, 9> r;
    IV t;
    for (int i = 0; i < 9; ++i) r[static_cast<std::size_t>(i)] = val_(s.frame.r[static_cast<std::size_t>(i)]);
    for (int i = 0; i < 3; ++i) t[static_cast<std::size_t>(i)] = val_(s.frame.t[static_cast<std::size_t>(i)]);
    if (!val_.ok()) return fail("a term of the shape's frame is undefined on the box");
    for (const LocalPiece& lp : local) {
      ConvexPiece piece;
      std::vector<IV> ws;
      // r v + t = (r0 v0 + r1 v1) + (r2 v2 + t): the vertices of a piece come in layers of one height v2
      // (a polygon's ring at the bottom, then at the top), so the second part is computed once per layer.
      Interval layer = Interval::empty();
      IV lifted;
      for (const IV& v : lp) {
        if (!(v[2] == layer)) {
          layer = v[2];
          for (std::size_t i = 0; i < 3; ++i) lifted[i] = r[3 * i + 2] * v[2] + t[i];
        }
        IV w;
        for (std::size_t i = 0; i < 3; ++i) w[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + lifted[i];
        corners(w, piece.points);
        if (boxes_ != nullptr) ws.push_back(w);
      }
      if (boxes_ != nullptr) boxes_->push_back(std::move(ws));
      if (!finish(piece, out)) return false;
    }
    return true;
  }

 private:
  bool fail(const std::string& message) {
    if (error_ != nullptr) *error_ = message;
    return false;
  }

  static void corners(const IV& w, std::vector<Point3>& out) { box_corners(w, out); }

  bool finish(ConvexPiece& piece, std::vector<ConvexPiece>& out) {
    for (const Point3& p : piece.points) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        return fail("the shape is unbounded on the box");
      }
    }
    if (sorted_) {
      std::sort(piece.points.begin(), piece.points.end());
      piece.points.erase(std::unique(piece.points.begin(), piece.points.end()), piece.points.end());
      // Most box corners are interior: keeping only the hull's vertices (exact predicates, same hull)
      // makes every later separate() on the piece cheaper.
      if (piece.points.size() > o_.reduce_above) piece.points = extreme_points(piece.points);
    }
    out.push_back(std::move(piece));
    return true;
  }

  bool local_pieces(const SymShape& s, std::vector<LocalPiece>& out) {
    const int n = segments(o_);
    switch (s.kind) {
      case ShapeKind::Box:
      case ShapeKind::BoxCorners: {
        if (s.points.size() < 2) return fail("box without its two points");
        const IV a = val_.point(s.points[0]);
        const IV b = val_.point(s.points[1]);
        std::array<double, 3> lo{}, hi{};
        for (std::size_t q = 0; q < 3; ++q) {
          const Interval e = val_.scalar(s, q);
          if (s.kind == ShapeKind::Box) {
            // |v - c| <= |h| + e  =>  v in [c.lo - ext, c.hi + ext], ext >= |h| + e for all arguments.
            const double ext = std::max(0.0, (solver::abs(b[q]) + e).hi);
            lo[q] = solver::add_down(a[q].lo, -ext);
            hi[q] = solver::add_up(a[q].hi, ext);
          } else {
            // v in [min(a, b) - e, max(a, b) + e].
            lo[q] = solver::add_down(std::min(a[q].lo, b[q].lo), -e.hi);
            hi[q] = solver::add_up(std::max(a[q].hi, b[q].hi), e.hi);
            if (lo[q] > hi[q]) lo[q] = hi[q];  // empty for every argument: any point will do
          }
        }
        out.push_back(box_piece(lo, hi));
        break;
      }
      case ShapeKind::Cylinder: {
        // -e <= z <= h + e, rho <= r + e.
        const Interval r = val_.scalar(s, 0), h = val_.scalar(s, 1), e = val_.scalar(s, 2);
        const double radius = std::max(0.0, (r + e).hi);
        const double bottom = -e.hi;
        const double top = std::max(bottom, (h + e).hi);
        LocalPiece piece;
        circumscribed_polygon(radius, P(bottom), n, piece);
        circumscribed_polygon(radius, P(top), n, piece);
        out.push_back(std::move(piece));
        break;
      }
      case ShapeKind::Sphere:
      case ShapeKind::HalfSphere: {
        const double radius = std::max(0.0, val_.scalar(s, 0).hi);
        LocalPiece piece;
        half_ball(radius, 0.0, 1, half_bands(o_), n, piece);
        if (s.kind == ShapeKind::Sphere) half_ball(radius, 0.0, -1, half_bands(o_), n, piece);
        out.push_back(std::move(piece));
        break;
      }
      case ShapeKind::Capsule: {
        // The ball of radius r swept along the z axis from min(0, h) to max(0, h): the lower half ball at
        // the lowest centre, the upper one at the highest (their equators span the cylinder between).
        const double radius = std::max(0.0, val_.scalar(s, 0).hi);
        const Interval h = val_.scalar(s, 1);
        LocalPiece piece;
        half_ball(radius, std::min(0.0, h.lo), -1, half_bands(o_), n, piece);
        half_ball(radius, std::max(0.0, h.hi), 1, half_bands(o_), n, piece);
        out.push_back(std::move(piece));
        break;
      }
      case ShapeKind::HexPrism: {
        // {n_k . v <= d_k} grows with the d_k, so use their upper bounds (>= 0: a negative one empties the
        // set). With d1 <= 2 d2 and d2 <= 2 d1 no constraint is redundant and the hexagon is the hull of
        // the intersections of consecutive lines; clamping to that range does not change the set (a line
        // at distance >= twice the other kind's misses the triangle of the other three).
        double d1 = std::max(0.0, val_.scalar(s, 0).hi), d2 = std::max(0.0, val_.scalar(s, 1).hi);
        const double h = std::max(0.0, val_.scalar(s, 2).hi);
        const double c1 = std::min(d1, 2 * d2), c2 = std::min(d2, 2 * d1);
        d1 = c1;
        d2 = c2;
        LocalPiece piece;
        for (int k = 0; k < 6; ++k) {
          const int k1 = (k + 1) % 6;
          const Interval dk = P(k % 2 == 0 ? d2 : d1), dn = P(k1 % 2 == 0 ? d2 : d1);
          // Cramer on [cos a_k, sin a_k; cos a_k1, sin a_k1] x = [dk; dn] (determinant sin(pi/3)), with
          // interval normals enclosing both the exact and shape_membership's rounded ones.
          const Interval det = hex_cos(k) * hex_sin(k1) - hex_sin(k) * hex_cos(k1);
          const Interval x = (dk * hex_sin(k1) - dn * hex_sin(k)) / det;
          const Interval y = (dn * hex_cos(k) - dk * hex_cos(k1)) / det;
          piece.push_back({x, y, P(0)});
          piece.push_back({x, y, P(h)});
        }
        out.push_back(std::move(piece));
        break;
      }
      case ShapeKind::Prism: {
        const double h = std::max(0.0, val_.scalar(s, 0).hi);
        std::vector<IV> poly;
        for (const SymPoint& p : s.points) poly.push_back(val_.point(p));
        if (!val_.ok()) break;
        if (!certainly_proper(poly)) return fail("prism polygon may be degenerate (collinear) on the box");
        LocalPiece piece;
        for (const IV& p : poly) {
          piece.push_back({p[0], p[1], P(0)});
          piece.push_back({p[0], p[1], P(h)});
        }
        out.push_back(std::move(piece));
        break;
      }
      case ShapeKind::Ring:
      case ShapeKind::Sector: {
        const double r_in = std::max(0.0, val_.scalar(s, 0).lo);
        const double r_out = std::max(0.0, val_.scalar(s, 1).hi);
        const double h = std::max(0.0, val_.scalar(s, 2).hi);
        if (s.kind == ShapeKind::Ring) {
          ring_pieces(r_in, r_out, h, n, out);
          break;
        }
        const Interval a1 = val_.scalar(s, 3), a2 = val_.scalar(s, 4);
        if (!val_.ok()) break;
        // The angles of the sector at any argument lie in [lo, hi] (mod 2 pi); widened for the rounding
        // of atan2 and of the 2 pi shifts in shape_membership.
        const double margin = 1e-12 * (1 + std::fabs(a1.lo) + std::fabs(a1.hi) + std::fabs(a2.lo) + std::fabs(a2.hi));
        const double lo = std::min(a1.lo, a2.lo) - margin, hi = std::max(a1.hi, a2.hi) + margin;
        if (!(hi - lo < 2 * M_PI - 1e-9)) {
          ring_pieces(r_in, r_out, h, n, out);
          break;
        }
        const Interval width = P(hi) - P(lo);
        const int m = std::max(1, static_cast<int>(std::ceil(width.hi / (2 * M_PI / n) * (1 + 1e-12))));
        const Interval step = width / P(m);
        std::vector<Interval> th;
        for (int j = 0; j <= m; ++j) th.push_back(P(lo) + width * P(j) / P(m));
        annular_pieces(r_in, r_out, h, th, step, out);
        break;
      }
      case ShapeKind::Hull:
      case ShapeKind::Union: break;  // handled by world()
    }
    if (!val_.ok()) return fail("a term of the shape is undefined on the box");
    return true;
  }

  Values val_;
  const EnclosureOptions& o_;
  std::string* error_;
  std::vector<std::vector<IV>>* boxes_ = nullptr;
  bool sorted_ = true;
};

// ---------------------------------------------------------------------------------------------------
// Inner test.

class Inner {
 public:
  Inner(const solver::Context& ctx, const solver::Box& box, const EnclosureOptions& o) : val_(ctx, box), o_(o) {}

  bool inside(const std::vector<Point3>& points, const SymShape& s) {
    std::vector<IV> boxes;
    boxes.reserve(points.size());
    for (const Point3& p : points) boxes.push_back({P(p[0]), P(p[1]), P(p[2])});
    return inside(boxes, s);
  }

  // Every point of every box (world coordinates) inside s at every state: the same test with the box's
  // intervals in place of a point's coordinates (local coordinates and membership conditions are
  // evaluated with interval arithmetic, so they enclose those of every point in the box).
  bool inside(const std::vector<IV>& points, const SymShape& s) {
    // A point at infinity (or NaN) is inside nothing: the comparisons below would pass vacuously.
    for (const IV& p : points) {
      for (const Interval& x : p) {
        if (!std::isfinite(x.lo) || !std::isfinite(x.hi) || x.is_empty()) return false;
      }
    }
    if (s.kind == ShapeKind::Union) {
      return std::any_of(s.parts.begin(), s.parts.end(), [&](const SymShape& p) { return inside(points, p); });
    }
    if (s.kind == ShapeKind::Hull) return false;  // would need a convex-combination witness
    // Local coordinates R^T (p - t): at each state R is a rotation, so this is the inverse transform.
    std::array<Interval, 9> r;
    IV t;
    for (std::size_t i = 0; i < 9; ++i) r[i] = val_(s.frame.r[i]);
    for (std::size_t i = 0; i < 3; ++i) t[i] = val_(s.frame.t[i]);
    if (!val_.ok()) return false;
    std::vector<IV> local;
    local.reserve(points.size());
    for (const IV& p : points) {
      const IV d{p[0] - t[0], p[1] - t[1], p[2] - t[2]};
      IV l;
      for (std::size_t j = 0; j < 3; ++j) l[j] = r[j] * d[0] + r[3 + j] * d[1] + r[6 + j] * d[2];
      local.push_back(l);
    }
    const bool in = local_inside(local, s);
    return in && val_.ok();
  }

  // Every corner of every box (world coordinates) inside s at every state, box by box: a box inside as a
  // whole needs none of its corners tested, and the first corner shown outside nothing more. The same
  // answer as inside(all corners, s) or better, where s is a union of convex kinds whose membership is a
  // test per point (all but ring, sector and prism, whose inner sets are chosen for all points at once):
  // all corners in one convex part put their hull there.
  bool inside_box_by_box(const std::vector<IV>& boxes, const SymShape& s) {
    if (s.kind == ShapeKind::Union) {
      return std::any_of(s.parts.begin(), s.parts.end(), [&](const SymShape& p) { return inside_box_by_box(boxes, p); });
    }
    switch (s.kind) {
      case ShapeKind::Box:
      case ShapeKind::BoxCorners:
      case ShapeKind::Cylinder:
      case ShapeKind::Sphere:
      case ShapeKind::HalfSphere:
      case ShapeKind::Capsule:
      case ShapeKind::HexPrism: break;
      default: return inside(boxes, s) || inside(corners_of(boxes), s);
    }
    if (inside(boxes, s)) return true;  // all of them whole at once: one pass where the piece is well inside
    std::vector<IV> one(1);
    for (const IV& b : boxes) {
      one[0] = b;
      if (inside(one, s)) continue;
      if (!inside(corners_of(one), s)) return false;
    }
    return true;
  }

 private:
  static std::vector<Point3> corners_of(const std::vector<IV>& boxes) {
    std::vector<Point3> out;
    out.reserve(8 * boxes.size());
    for (const IV& w : boxes) box_corners(w, out);
    return out;
  }

  static bool le(const Interval& a, const Interval& b) { return a.hi <= b.lo; }  // certainly a <= b
  static Interval sq2(const IV& v) { return solver::sqr(v[0]) + solver::sqr(v[1]); }
  // Certainly |.|^2 <= r^2 for a term r (with r >= 0).
  static bool within(const Interval& sq, const Interval& r) {
    return r.lo >= 0 && sq.hi <= solver::mul_down(r.lo, r.lo);
  }
  static bool z_between(const IV& v, const Interval& h) { return v[2].lo >= 0 && le(v[2], h); }

  bool local_inside(const std::vector<IV>& local, const SymShape& s) {
    auto all = [&](auto&& f) { return std::all_of(local.begin(), local.end(), f); };
    switch (s.kind) {
      case ShapeKind::Box:
      case ShapeKind::BoxCorners: {
        if (s.points.size() < 2) return false;
        const IV a = val_.point(s.points[0]);
        const IV b = val_.point(s.points[1]);
        IV c, half;
        for (std::size_t q = 0; q < 3; ++q) {
          const Interval e = val_.scalar(s, q);
          if (s.kind == ShapeKind::Box) {
            c[q] = a[q];
            half[q] = solver::abs(b[q]) + e;
          } else {
            c[q] = (a[q] + b[q]) / P(2);
            half[q] = solver::abs(b[q] - a[q]) / P(2) + e;
          }
        }
        return all([&](const IV& v) {
          for (std::size_t q = 0; q < 3; ++q) {
            if (!le(solver::abs(v[q] - c[q]), half[q])) return false;
          }
          return true;
        });
      }
      case ShapeKind::Cylinder: {
        const Interval r = val_.scalar(s, 0), h = val_.scalar(s, 1), e = val_.scalar(s, 2);
        return all([&](const IV& v) { return le(-e, v[2]) && le(v[2], h + e) && within(sq2(v), r + e); });
      }
      case ShapeKind::Sphere:
      case ShapeKind::HalfSphere: {
        const Interval r = val_.scalar(s, 0);
        const bool half = s.kind == ShapeKind::HalfSphere;
        return all([&](const IV& v) { return (!half || v[2].lo >= 0) && within(sq2(v) + solver::sqr(v[2]), r); });
      }
      case ShapeKind::Capsule: {
        const Interval r = val_.scalar(s, 0), h = val_.scalar(s, 1);
        const Interval lo = solver::min(P(0), h), hi = solver::max(P(0), h);
        return all([&](const IV& v) {
          const Interval excess = solver::max(v[2] - hi, P(0)) + solver::max(lo - v[2], P(0));
          return within(sq2(v) + solver::sqr(excess), r);
        });
      }
      case ShapeKind::HexPrism: {
        const Interval d1 = val_.scalar(s, 0), d2 = val_.scalar(s, 1), h = val_.scalar(s, 2);
        return all([&](const IV& v) {
          if (!z_between(v, h)) return false;
          for (int k = 0; k < 6; ++k) {
            if (!le(hex_cos(k) * v[0] + hex_sin(k) * v[1], k % 2 == 0 ? d2 : d1)) return false;
          }
          return true;
        });
      }
      case ShapeKind::Prism: {
        const Interval h = val_.scalar(s, 0);
        std::vector<IV> poly;
        for (const SymPoint& p : s.points) poly.push_back(val_.point(p));
        if (poly.empty() || !all([&](const IV& v) { return z_between(v, h); })) return false;
        // One orientation for every point and state: the set where every edge's cross product has that
        // sign (or is 0) is convex and lies in in_polygon's set.
        for (const int sign : {1, -1}) {
          const bool ok = all([&](const IV& v) {
            for (std::size_t i = 0; i < poly.size(); ++i) {
              const IV& a = poly[i];
              const IV& b = poly[(i + 1) % poly.size()];
              const Interval cross = (b[0] - a[0]) * (v[1] - a[1]) - (b[1] - a[1]) * (v[0] - a[0]);
              if (sign > 0 ? cross.lo < 0 : cross.hi > 0) return false;
            }
            return true;
          });
          if (ok) return true;
        }
        return false;
      }
      case ShapeKind::Ring:
      case ShapeKind::Sector: return annular_inside(local, s);
      case ShapeKind::Hull:
      case ShapeKind::Union: return false;
    }
    return false;
  }

  // Ring / sector: all points in {n . v >= max(r1, 0) |n|} (outside the hole: |v| >= n.v / |n| >= r1),
  // in the disk of radius r2, 0 <= z <= h and, for a sector, in a wedge [wa, wb] of angle < pi within
  // its angular range, for one choice of n and wedge.
  bool annular_inside(const std::vector<IV>& local, const SymShape& s) {
    const Interval r1 = val_.scalar(s, 0), r2 = val_.scalar(s, 1), h = val_.scalar(s, 2);
    const bool sector = s.kind == ShapeKind::Sector;
    for (const IV& v : local) {
      if (!z_between(v, h) || !within(sq2(v), r2)) return false;
    }
    const double r_in = std::max(0.0, r1.hi);
    auto outside_hole = [&](double nx, double ny) {
      // n . v >= r1 |n| shows |v| >= r1 only for n != 0: a shape centred on the axis has centroid
      // direction (0, 0), where every dot product is 0 >= 0.
      if (!std::isfinite(nx) || !std::isfinite(ny) || (nx == 0 && ny == 0)) return false;
      const Interval norm = solver::sqrt(solver::sqr(P(nx)) + solver::sqr(P(ny)));
      if (!(norm.lo > 0) || !std::isfinite(norm.hi)) return false;
      const double need = (P(r_in) * norm).hi;
      for (const IV& v : local) {
        const double dot = (P(nx) * v[0] + P(ny) * v[1]).lo;
        // A sector also excludes the origin, whose angle shape_membership takes as 0.
        if (dot < need || (sector && !(dot > 0))) return false;
      }
      return true;
    };
    double cx = 0, cy = 0;
    for (const IV& v : local) cx += v[0].mid(), cy += v[1].mid();
    std::vector<std::array<double, 2>> dirs{{cx, cy}};
    if (!sector) {
      if (r_in == 0) return true;
      const int n = segments(o_);
      for (int k = 0; k < n; ++k) dirs.push_back({std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)});
      return std::any_of(dirs.begin(), dirs.end(), [&](const auto& d) { return outside_hole(d[0], d[1]); });
    }
    const Interval a1 = val_.scalar(s, 3), a2 = val_.scalar(s, 4);
    const Interval lo = solver::min(a1, a2), hi = solver::max(a1, a2);
    if (!val_.ok()) return false;
    if ((hi - lo).lo >= 2 * M_PI + 1e-9) {
      // A full ring at every state; the origin is in it only when r1 <= 0.
      dirs.clear();
      dirs.push_back({cx, cy});
      const int n = segments(o_);
      for (int k = 0; k < n; ++k) dirs.push_back({std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)});
      return std::any_of(dirs.begin(), dirs.end(), [&](const auto& d) { return outside_hole(d[0], d[1]); });
    }
    const double margin = 1e-12 * (1 + std::fabs(lo.hi) + std::fabs(hi.lo));
    const double wa = lo.hi + margin, wb = hi.lo - margin;
    if (!(wb >= wa)) return false;
    constexpr double kMaxWedge = M_PI - 0.01;
    std::vector<std::array<double, 2>> wedges;
    if (wb - wa <= kMaxWedge) {
      wedges.push_back({wa, wb});
    } else {
      constexpr int kSteps = 8;
      for (int k = 0; k <= kSteps; ++k) {
        const double start = wa + (wb - wa - kMaxWedge) * k / kSteps;
        wedges.push_back({start, std::min(wb, start + kMaxWedge)});
      }
    }
    for (const auto& w : wedges) {
      // cross(u_wa, v) >= 0 and cross(v, u_wb) >= 0: the wedge from wa to wb (< pi), u exact enclosures.
      const Interval ca = solver::cos(P(w[0])), sa = solver::sin(P(w[0]));
      const Interval cb = solver::cos(P(w[1])), sb = solver::sin(P(w[1]));
      const bool in_wedge = std::all_of(local.begin(), local.end(), [&](const IV& v) {
        return (ca * v[1] - sa * v[0]).lo >= 0 && (v[0] * sb - v[1] * cb).lo >= 0;
      });
      if (!in_wedge) continue;
      const double mid = (w[0] + w[1]) / 2;
      if (outside_hole(std::cos(mid), std::sin(mid)) || outside_hole(cx, cy)) return true;
    }
    return false;
  }

  Values val_;
  const EnclosureOptions& o_;
};

// `seen`: the terms visited (a set, not a flag per term of the context: the context holds the whole
// model, and a shape reads a few hundred terms).
void collect(const solver::Context& ctx, TermId t, std::unordered_set<TermId>& seen, std::vector<int>& vars) {
  std::vector<TermId> stack{t};
  while (!stack.empty()) {
    const TermId u = stack.back();
    stack.pop_back();
    if (u < 0 || static_cast<std::size_t>(u) >= ctx.term_count() || !seen.insert(u).second) continue;
    const solver::TermNode& node = ctx.term(u);
    if (node.op == solver::Op::Var) vars.push_back(node.n);
    if (node.op == solver::Op::Const || node.op == solver::Op::Var) continue;
    stack.push_back(node.a);
    stack.push_back(node.b);
  }
}

void collect_shape(const solver::Context& ctx, const SymShape& s, std::unordered_set<TermId>& seen, std::vector<int>& vars) {
  if (s.kind != ShapeKind::Hull && s.kind != ShapeKind::Union) {
    for (const TermId t : s.frame.r) collect(ctx, t, seen, vars);
    for (const TermId t : s.frame.t) collect(ctx, t, seen, vars);
  }
  for (const TermId t : s.scalars) collect(ctx, t, seen, vars);
  for (const SymPoint& p : s.points) {
    for (const TermId t : p.c) collect(ctx, t, seen, vars);
  }
  for (const SymShape& part : s.parts) collect_shape(ctx, part, seen, vars);
}

}  // namespace

std::optional<std::vector<ConvexPiece>> outer_enclosure(const solver::Context& ctx, const SymShape& shape,
                                                        const solver::Box& box, const EnclosureOptions& options,
                                                        std::string* error) {
  Outer outer(ctx, box, options, error);
  std::vector<ConvexPiece> pieces;
  if (!outer.world(shape, pieces)) return std::nullopt;
  return pieces;
}

bool certainly_inside(const solver::Context& ctx, const std::vector<Point3>& points, const SymShape& shape,
                      const solver::Box& box, const EnclosureOptions& options) {
  if (points.empty()) return true;
  Inner inner(ctx, box, options);
  return inner.inside(points, shape);
}

std::optional<bool> enclosure_inside(const solver::Context& ctx, const SymShape& inner_shape, const SymShape& outer_shape,
                                     const solver::Box& box, const EnclosureOptions& options, std::string* error) {
  std::vector<std::vector<IV>> boxes;
  Outer outer(ctx, box, options, error);
  outer.capture(&boxes);
  outer.set_sorted(false);
  std::vector<ConvexPiece> pieces;
  if (!outer.world(inner_shape, pieces)) return std::nullopt;
  Inner inner(ctx, box, options);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (pieces[i].points.empty()) continue;
    // The vertex boxes whole first (their corners are the piece's points: inside when the boxes are);
    // where that is too coarse (a rotated frame), the corners of the boxes that are not, as
    // certainly_inside does for all of them.
    if (i < boxes.size() && !boxes[i].empty()) {
      if (!inner.inside_box_by_box(boxes[i], outer_shape)) return false;
      continue;
    }
    if (!inner.inside(pieces[i].points, outer_shape)) return false;
  }
  return true;
}

namespace {

// The point `world` (an interval box) carried into inner's frame through the inverse of each factor of
// inner's frame, first factor first: local = fn^-1 ... f1^-1 world. nullopt: a factor of another kind.
std::optional<IV> into_own_frame(Values& val, const std::vector<FrameFactor>& chain, IV q,
                                 std::size_t count = std::numeric_limits<std::size_t>::max()) {
  for (std::size_t k = 0; k < chain.size() && k < count; ++k) {
    const FrameFactor& f = chain[k];
    if (f.axis < 0) {
      for (std::size_t i = 0; i < 3; ++i) q[i] = q[i] - val(f.t[i]);
      continue;
    }
    if (f.axis > 2) return std::nullopt;
    // R(a)^T on the rotated plane (p, q') as in SymbolicModel's rotation(): (c x + s y, -s x + c y).
    const Interval a = val(f.angle);
    const Interval c = solver::cos(a), sn = solver::sin(a);
    const std::size_t p = f.axis == 0 ? 1 : f.axis == 1 ? 2 : 0;
    const std::size_t r = (p + 1) % 3;
    const Interval x = q[p], y = q[r];
    q[p] = c * x + sn * y;
    q[r] = c * y - sn * x;
  }
  return q;
}

bool turns_about_z_only(const std::shared_ptr<const std::vector<FrameFactor>>& chain) {
  return chain && std::all_of(chain->begin(), chain->end(), [](const FrameFactor& f) { return f.axis < 0 || f.axis == 2; });
}

}  // namespace

std::optional<double> ball_excess_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ball,
                                               const solver::Box& box, const EnclosureOptions& options) {
  if (ball.kind != ShapeKind::Sphere || ball.scalars.empty() || !inner.frame.chain) return std::nullopt;
  std::string ignored;
  Outer outer(ctx, box, options, &ignored);
  Values& val = outer.values();
  // The ball's centre (its frame's origin) in inner's frame.
  const auto centre = into_own_frame(val, *inner.frame.chain, {val(ball.frame.t[0]), val(ball.frame.t[1]), val(ball.frame.t[2])});
  if (!centre) return std::nullopt;
  const IV& q = *centre;
  const Interval radius = val(ball.scalars[0]);
  std::vector<LocalPiece> pieces;
  if (!outer.local(inner, pieces) || !val.ok()) return std::nullopt;
  if (!(radius.lo >= 0)) return std::numeric_limits<double>::infinity();
  const double r2 = solver::mul_down(radius.lo, radius.lo);
  // The ball is convex: a piece is inside when all of its vertex boxes are (every vertex of the piece at
  // every state lies in one of them).
  double excess = -std::numeric_limits<double>::infinity();
  for (const LocalPiece& piece : pieces) {
    for (const IV& v : piece) {
      const Interval d = solver::sqr(v[0] - q[0]) + solver::sqr(v[1] - q[1]) + solver::sqr(v[2] - q[2]);
      if (!(d.hi <= r2)) excess = std::max(excess, std::isnan(d.hi) ? std::numeric_limits<double>::infinity() : d.hi - r2);
    }
  }
  return excess;
}

namespace {

// ring_excess_in_own_frame's two answers: `shown` the largest violation of the better test per piece
// (-inf: inside), `to_split` the disk test's alone (what splitting the box can make small: the box test
// also reads inner's heading, and splitting the heading only helps it where the disk test suffices).
struct RingExcess {
  double shown = 0;
  double to_split = 0;
};

std::optional<RingExcess> ring_excess(const solver::Context& ctx, const SymShape& inner, const SymShape& ring,
                                      const solver::Box& box, const EnclosureOptions& options) {
  if (ring.kind != ShapeKind::Ring || ring.scalars.size() < 3) return std::nullopt;
  if (!turns_about_z_only(inner.frame.chain) || !turns_about_z_only(ring.frame.chain)) return std::nullopt;
  std::string ignored;
  Outer outer(ctx, box, options, &ignored);
  Values& val = outer.values();
  // Both frames turn about z only, so the ring's axis is inner's z axis, and the ring, symmetric about
  // its axis, is the same set in inner's frame about its origin carried there.
  const auto centre = into_own_frame(val, *inner.frame.chain, {val(ring.frame.t[0]), val(ring.frame.t[1]), val(ring.frame.t[2])});
  if (!centre) return std::nullopt;
  const IV& c = *centre;
  const Interval r1 = val(ring.scalars[0]), r2 = val(ring.scalars[1]), h = val(ring.scalars[2]);
  std::vector<LocalPiece> pieces;
  if (!outer.local(inner, pieces) || !val.ok()) return std::nullopt;
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(r2.lo >= 0)) return RingExcess{inf, inf};
  // Ring membership (shape_membership): r1 <= |p_xy| <= r2 and 0 <= p_z <= h about its origin. Each
  // piece is tested through its bounding box in inner's frame (it lies inside it): the box's farthest
  // point from the centre within r2 (a disk is convex), its z range within [c_z, c_z + h], and its
  // nearest point at least r1 away (the hole is a disk, the box convex: its distance to the centre,
  // exact per axis for an axis-aligned box). The largest violation is returned, -inf when none.
  RingExcess excess{-inf, -inf};
  auto violated = [&](double by, double to_split) {
    if (std::isnan(by)) by = inf;
    if (std::isnan(to_split)) to_split = inf;
    if (by > 0) excess.shown = std::max(excess.shown, by);
    if (to_split > 0) excess.to_split = std::max(excess.to_split, to_split);
  };
  const double r2_sq = solver::mul_down(r2.lo, r2.lo);
  const double r1_sq = r1.hi > 0 ? solver::mul_up(r1.hi, r1.hi) : 0.0;
  // The distance between the two vertical axes, from the world origins of the frames: the same in every
  // frame that turns about z, so the heading of inner does not enter it (the carried centre's interval
  // grows with the heading's range; this does not).
  const Interval d = solver::sqrt(solver::sqr(val(ring.frame.t[0]) - val(inner.frame.t[0])) +
                                  solver::sqr(val(ring.frame.t[1]) - val(inner.frame.t[1])));
  if (!val.ok()) return std::nullopt;
  for (const LocalPiece& piece : pieces) {
    if (piece.empty()) continue;
    IV bb{piece[0][0], piece[0][1], piece[0][2]};
    Interval rho = P(0);  // the piece's largest distance from inner's z axis
    for (const IV& v : piece) {
      for (std::size_t i = 0; i < 3; ++i) bb[i] = solver::hull(bb[i], v[i]);
      rho = solver::max(rho, solver::sqrt(solver::sqr(v[0]) + solver::sqr(v[1])));
    }
    // z, in both tests: inner's z axis is the ring's, its origin c[2] above the ring's floor.
    const double below = c[2].hi - bb[2].lo, above = bb[2].hi - (c[2] + h).lo;
    violated(below, below);
    violated(above, above);
    // (1) The piece's bounding box about the carried centre.
    double by_box = -inf;
    auto box_violated = [&](double by) {
      if (std::isnan(by)) by = inf;
      if (by > 0) by_box = std::max(by_box, by);
    };
    const Interval far = solver::sqr(solver::max(solver::abs(P(bb[0].lo) - c[0]), solver::abs(P(bb[0].hi) - c[0]))) +
                         solver::sqr(solver::max(solver::abs(P(bb[1].lo) - c[1]), solver::abs(P(bb[1].hi) - c[1])));
    box_violated(far.hi - r2_sq);
    // How far the centre lies outside the box along x and y, at least (0 where it may be inside).
    const Interval gx = solver::max(P(0), solver::max(P(bb[0].lo) - c[0], c[0] - P(bb[0].hi)));
    const Interval gy = solver::max(P(0), solver::max(P(bb[1].lo) - c[1], c[1] - P(bb[1].hi)));
    const Interval near = solver::sqr(gx) + solver::sqr(gy);
    box_violated(r1_sq - near.lo);
    // (2) The piece within rho of inner's axis, whose distance from the ring's axis is d: every point of
    // it lies between d - rho and d + rho from the ring's axis, at any heading.
    double by_disk = -inf;
    const double out = (d + rho).hi - r2.lo, in = r1.hi - (d - rho).lo;
    if (std::isnan(out) || out > 0) by_disk = std::max(by_disk, std::isnan(out) ? inf : out);
    if (std::isnan(in) || in > 0) by_disk = std::max(by_disk, std::isnan(in) ? inf : in);
    // To split: the disk test's violation and the width of d, which only the position's variables narrow
    // (a box around the ring's centre has d.lo = 0 whatever half of x is taken: without the width, the
    // heading, the widest variable, would win the tie and be split for nothing).
    violated(std::min(by_box, by_disk), by_disk == -inf ? by_disk : by_disk + d.width());
  }
  return excess;
}

}  // namespace

std::optional<double> ring_excess_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ring,
                                               const solver::Box& box, const EnclosureOptions& options) {
  const auto e = ring_excess(ctx, inner, ring, box, options);
  if (!e) return std::nullopt;
  return e->to_split;
}

std::optional<std::vector<RingFramePieces>> pieces_about_ring_axis(const solver::Context& ctx, const SymShape& shape,
                                                                  const SymShape& ring, const solver::Box& box,
                                                                  const EnclosureOptions& options) {
  if (ring.kind != ShapeKind::Ring || ring.scalars.size() < 3 || !turns_about_z_only(ring.frame.chain)) return std::nullopt;
  const std::vector<const SymShape*> parts = union_parts(shape);
  std::string ignored;
  Outer outer(ctx, box, options, &ignored);
  Values& val = outer.values();
  std::vector<LocalPiece> ring_local;
  if (!outer.local(ring, ring_local) || !val.ok()) return std::nullopt;
  const IV ring_origin{val(ring.frame.t[0]), val(ring.frame.t[1]), val(ring.frame.t[2])};
  std::vector<RingFramePieces> out;
  for (const SymShape* part : parts) {
    if (part->kind == ShapeKind::Hull || !part->frame.chain) return std::nullopt;
    const std::vector<FrameFactor>& chain = *part->frame.chain;
    // The leading factors that turn about z (or translate): P. The part is F = P S; the suffix S is
    // applied to its local pieces with interval arithmetic, the ring carried through P^-1.
    std::size_t k = 0;
    while (k < chain.size() && (chain[k].axis < 0 || chain[k].axis == 2)) ++k;
    const auto centre = into_own_frame(val, chain, ring_origin, k);
    if (!centre) return std::nullopt;
    std::vector<LocalPiece> local;
    if (!outer.local(*part, local) || !val.ok()) return std::nullopt;
    RingFramePieces r;
    for (LocalPiece& piece : local) {
      ConvexPiece cp;
      for (IV v : piece) {
        for (std::size_t f = chain.size(); f-- > k;) {
          const FrameFactor& factor = chain[f];
          if (factor.axis < 0) {
            for (std::size_t i = 0; i < 3; ++i) v[i] = v[i] + val(factor.t[i]);
            continue;
          }
          if (factor.axis > 2) return std::nullopt;
          // R(a) on the rotated plane (p, q) as in SymbolicModel's rotation(): (c x - s y, s x + c y).
          const Interval a = val(factor.angle);
          const Interval c = solver::cos(a), sn = solver::sin(a);
          const std::size_t p = factor.axis == 0 ? 1 : factor.axis == 1 ? 2 : 0;
          const std::size_t q = (p + 1) % 3;
          const Interval x = v[p], y = v[q];
          v[p] = c * x - sn * y;
          v[q] = sn * x + c * y;
        }
        box_corners(v, cp.points);
      }
      r.part.push_back(std::move(cp));
    }
    for (const LocalPiece& piece : ring_local) {
      ConvexPiece cp;
      for (const IV& v : piece) box_corners({v[0] + (*centre)[0], v[1] + (*centre)[1], v[2] + (*centre)[2]}, cp.points);
      r.ring.push_back(std::move(cp));
    }
    if (!val.ok()) return std::nullopt;
    for (const auto* pieces : {&r.part, &r.ring}) {
      for (const ConvexPiece& cp : *pieces) {
        for (const Point3& x : cp.points) {
          if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) return std::nullopt;
        }
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::optional<bool> inside_ring_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ring,
                                             const solver::Box& box, const EnclosureOptions& options) {
  const auto excess = ring_excess(ctx, inner, ring, box, options);
  if (!excess) return std::nullopt;
  return excess->shown == -std::numeric_limits<double>::infinity();
}

std::optional<bool> inside_ball_in_own_frame(const solver::Context& ctx, const SymShape& inner, const SymShape& ball,
                                             const solver::Box& box, const EnclosureOptions& options) {
  const auto excess = ball_excess_in_own_frame(ctx, inner, ball, box, options);
  if (!excess) return std::nullopt;
  return *excess == -std::numeric_limits<double>::infinity();
}

std::optional<std::vector<ConvexPiece>> outer_points(const solver::Context& ctx, const SymShape& shape,
                                                     const solver::Box& box, const EnclosureOptions& options,
                                                     std::string* error) {
  Outer outer(ctx, box, options, error);
  outer.set_sorted(false);
  std::vector<ConvexPiece> pieces;
  if (!outer.world(shape, pieces)) return std::nullopt;
  return pieces;
}

std::optional<std::array<Point3, 2>> outer_bounds(const solver::Context& ctx, const SymShape& shape,
                                                 const solver::Box& box, const EnclosureOptions& options,
                                                 std::string* error) {
  const auto pieces = outer_points(ctx, shape, box, options, error);
  if (!pieces) return std::nullopt;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<Point3, 2> b{Point3{inf, inf, inf}, Point3{-inf, -inf, -inf}};
  for (const ConvexPiece& piece : *pieces) {
    for (const Point3& p : piece.points) {
      for (std::size_t i = 0; i < 3; ++i) {
        b[0][i] = std::min(b[0][i], p[i]);
        b[1][i] = std::max(b[1][i], p[i]);
      }
    }
  }
  return b;
}

std::optional<std::array<Point3, 2>> shape_bounds(const solver::Context& ctx, const SymShape& shape,
                                                  const solver::Box& box, const EnclosureOptions& options,
                                                  std::string* error) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<Point3, 2> b{Point3{inf, inf, inf}, Point3{-inf, -inf, -inf}};
  auto grow = [&](const std::array<Point3, 2>& part) {
    for (std::size_t i = 0; i < 3; ++i) {
      b[0][i] = std::min(b[0][i], part[0][i]);
      b[1][i] = std::max(b[1][i], part[1][i]);
    }
  };
  const std::vector<const SymShape*> parts = union_parts(shape);
  Values val(ctx, box);
  for (const SymShape* part : parts) {
    if (part->kind != ShapeKind::Cylinder || part->scalars.size() < 3) {
      const auto pb = outer_bounds(ctx, *part, box, options, error);
      if (!pb) return std::nullopt;
      grow(*pb);
      continue;
    }
    // A cylinder: its axis from z0 to z1 in its frame, and its disks, which reach rho sqrt(1 - n_i^2)
    // along world axis i (n = R e_z, the axis' direction; R a rotation at every state).
    const Interval r = val(part->scalars[0]), h = val(part->scalars[1]), e = val(part->scalars[2]);
    const Interval rho = P(std::max(0.0, (r + e).hi));
    const double z0 = -e.hi, z1 = std::max(z0, (h + e).hi);
    std::array<Point3, 2> pb;
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval n = val(part->frame.r[3 * i + 2]), t = val(part->frame.t[i]);
      const Interval end0 = n * P(z0) + t, end1 = n * P(z1) + t;
      const Interval reach = rho * solver::sqrt(solver::max(P(0), P(1) - solver::sqr(n)));
      pb[0][i] = (solver::min(end0, end1) - reach).lo;
      pb[1][i] = (solver::max(end0, end1) + reach).hi;
    }
    if (!val.ok()) {
      if (error != nullptr) *error = "a term of the shape is undefined on the box";
      return std::nullopt;
    }
    grow(pb);
  }
  return b;
}

std::vector<int> shape_variables(const solver::Context& ctx, const SymShape& shape) {
  std::unordered_set<TermId> seen;
  std::vector<int> vars;
  collect_shape(ctx, shape, seen, vars);
  std::sort(vars.begin(), vars.end());
  vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
  return vars;
}

}  // namespace pgcd::geometry
