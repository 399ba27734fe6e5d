// Numeric membership in the convex hull of placed shapes (hull_membership.h): closed-form support
// functions of the parts, Gilbert's algorithm for the distance, certified margins on every answer.
#include "pgcd/geometry/hull_membership.h"

#include "pgcd/geometry/ball_polytope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Dense>

#include "pgcd/frontend/model_builtins.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::geometry {
namespace {

using frontend::ShapeKind;
using Vec = Eigen::Vector3d;
using Part = HullMembership::Part;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRel = 1e-11;    // eta = kRel * (1 + the largest coordinate or size)
constexpr int kMaxSteps = 64;     // GJK steps per query
constexpr double kInf = std::numeric_limits<double>::infinity();

bool finite_shape(const PlacedShape& s) { return s.all_finite(); }
double scalar(const PlacedShape& s, std::size_t i) { return s.scalar(i); }

// The corners of the convex polygon {v : n_i . v <= b_i} (unit normals spanning every direction): the
// intersections of two lines that satisfy all (within a rounding tolerance far below eta).
std::vector<Eigen::Vector2d> polygon_vertices(const std::vector<Eigen::Vector2d>& n, const std::vector<double>& b) {
  double big = 1;
  for (double v : b) big = std::max(big, std::fabs(v));
  const double tol = 1e-13 * big;
  std::vector<Eigen::Vector2d> r;
  for (std::size_t i = 0; i < n.size(); ++i)
    for (std::size_t j = i + 1; j < n.size(); ++j) {
      Eigen::Matrix2d m;
      m << n[i].x(), n[i].y(), n[j].x(), n[j].y();
      if (std::fabs(m.determinant()) < 1e-9) continue;
      const Eigen::Vector2d x = m.inverse() * Eigen::Vector2d(b[i], b[j]);
      bool ok = x.allFinite();
      for (std::size_t k = 0; k < n.size() && ok; ++k) ok = n[k].dot(x) <= b[k] + tol;
      if (ok && std::none_of(r.begin(), r.end(), [&](const Eigen::Vector2d& y) { return (y - x).norm() <= tol; })) r.push_back(x);
    }
  return r;
}

// A prism part's world vertices from its polygon and z range (empty when the polygon is).
void prism_points(Part& p, const std::vector<Eigen::Vector2d>& corners) {
  p.points.clear();
  for (const Eigen::Vector2d& c : corners)
    for (const double z : {p.zlo, p.zhi}) p.points.push_back(p.linear * Vec(c.x(), c.y(), z) + p.translation);
}

// The parts of a shape's convex hull. An empty part (a negative radius or extent: shape_membership.cpp
// puts no point in it) contributes nothing.
class Reader {
 public:
  explicit Reader(std::vector<Part>& parts) : parts_(parts) {}

  std::string error;
  double size = 0;  // the largest coordinate or size met

  void read(const PlacedShape& s) {
    if (!error.empty()) return;
    const char* name = frontend::shape_name(s.kind);
    switch (s.kind) {
      case ShapeKind::Hull: {
        Part p;
        p.kind = Part::Kind::Points;
        for (const Vec& q : s.points) p.points.push_back(s.frame * q);
        for (const Vec& q : p.points) grow(q.cwiseAbs().maxCoeff());
        if (!p.points.empty()) parts_.push_back(std::move(p));
        for (const PlacedShape& q : s.parts) read(q);
        return;
      }
      case ShapeKind::Union:
        for (const PlacedShape& q : s.parts) read(q);
        return;
      case ShapeKind::Box:
      case ShapeKind::BoxCorners: {
        if (!need(s, 0, 2)) return;
        const Vec& p0 = s.points[0];
        const Vec& p1 = s.points[1];
        const Vec c = s.kind == ShapeKind::Box ? p0 : Vec((p0 + p1) / 2);
        const Vec h = s.kind == ShapeKind::Box ? Vec(p1.cwiseAbs()) : Vec((p1 - p0).cwiseAbs() / 2);
        const Vec half = h + Vec(scalar(s, 0), scalar(s, 1), scalar(s, 2));
        if (half.minCoeff() < 0) return;
        Part p;
        p.normals = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        p.offsets = {c.x() + half.x(), -c.x() + half.x(), c.y() + half.y(), -c.y() + half.y()};
        p.zlo = c.z() - half.z();
        p.zhi = c.z() + half.z();
        const std::vector<Eigen::Vector2d> corners{{c.x() - half.x(), c.y() - half.y()}, {c.x() + half.x(), c.y() - half.y()},
                                                   {c.x() + half.x(), c.y() + half.y()}, {c.x() - half.x(), c.y() + half.y()}};
        add_prism(std::move(p), s, corners);
        return;
      }
      case ShapeKind::HexPrism: {
        if (!need(s, 3, 0)) return;
        const double d1 = s.scalars[0], d2 = s.scalars[1], h = s.scalars[2];
        if (h < 0) return;
        Part p;
        for (int k = 0; k < 6; ++k) {
          const double a = k * kPi / 3;
          p.normals.emplace_back(std::cos(a), std::sin(a));
          p.offsets.push_back(k % 2 == 0 ? d2 : d1);
        }
        p.zlo = 0;
        p.zhi = h;
        const std::vector<Eigen::Vector2d> corners = polygon_vertices(p.normals, p.offsets);
        if (corners.empty()) return;
        add_prism(std::move(p), s, corners);
        return;
      }
      case ShapeKind::Prism: {
        if (!need(s, 1, 3)) return;
        const double h = s.scalars[0];
        if (h < 0) return;
        const int sign = orientation(s.points);
        if (sign == 0) {
          error = "prism with a polygon that is not convex";
          return;
        }
        Part p;
        std::vector<Eigen::Vector2d> corners;
        for (std::size_t i = 0; i < s.points.size(); ++i) {
          const Eigen::Vector2d a = s.points[i].head<2>(), b = s.points[(i + 1) % s.points.size()].head<2>();
          corners.push_back(a);
          const Eigen::Vector2d e = b - a;
          Eigen::Vector2d n = sign > 0 ? Eigen::Vector2d(e.y(), -e.x()) : Eigen::Vector2d(-e.y(), e.x());  // outward
          if (!(n.norm() > 0)) continue;
          n.normalize();
          p.normals.push_back(n);
          p.offsets.push_back(n.dot(a));
        }
        p.zlo = 0;
        p.zhi = h;
        add_prism(std::move(p), s, corners);
        return;
      }
      case ShapeKind::Sphere:
      case ShapeKind::Capsule: {
        if (!need(s, s.kind == ShapeKind::Sphere ? 1 : 2, 0)) return;
        const double r = s.scalars[0];
        if (r < 0) return;
        Part p;
        p.kind = Part::Kind::Swept;
        p.radius = r;
        p.points.push_back(s.frame * Vec::Zero());
        if (s.kind == ShapeKind::Capsule) p.points.push_back(s.frame * Vec(0, 0, s.scalars[1]));
        for (const Vec& q : p.points) grow(q.cwiseAbs().maxCoeff() + r);
        parts_.push_back(std::move(p));
        return;
      }
      case ShapeKind::Cylinder: {
        if (!need(s, 2, 0)) return;
        const double e = scalar(s, 2);
        Part p;
        p.kind = Part::Kind::Cylinder;
        p.radius = s.scalars[0] + e;
        p.zlo = -e;
        p.zhi = s.scalars[1] + e;
        if (p.radius < 0 || p.zhi < p.zlo) return;
        const double extent = p.radius + std::max(std::fabs(p.zlo), std::fabs(p.zhi));
        add_framed(std::move(p), s, extent);
        return;
      }
      case ShapeKind::HalfSphere: {
        if (!need(s, 1, 0)) return;
        Part p;
        p.kind = Part::Kind::HalfSphere;
        p.radius = s.scalars[0];
        if (p.radius < 0) return;
        const double extent = p.radius;
        add_framed(std::move(p), s, extent);
        return;
      }
      case ShapeKind::Ring:
      case ShapeKind::Sector: {
        if (!need(s, s.kind == ShapeKind::Ring ? 3 : 5, 0)) return;
        const double r1 = std::max(s.scalars[0], 0.0), r2 = s.scalars[1], h = s.scalars[2];
        if (r2 < r1 || h < 0) return;
        Part p;
        p.radius = r2;
        p.inner = r1;
        p.zlo = 0;
        p.zhi = h;
        p.kind = Part::Kind::Cylinder;  // a ring, or a sector of a full turn: every angle at radius r2
        if (s.kind == ShapeKind::Sector) {
          p.lo = std::min(s.scalars[3], s.scalars[4]);
          p.hi = std::max(s.scalars[3], s.scalars[4]);
          if (p.hi - p.lo < 2 * kPi) p.kind = Part::Kind::Sector;
        }
        add_framed(std::move(p), s, r2 + h);
        return;
      }
    }
    error = std::string("unsupported shape ") + name;
  }

 private:
  bool need(const PlacedShape& s, std::size_t scalars, std::size_t points) {
    if (s.scalars.size() >= scalars && s.points.size() >= points) return true;
    error = std::string(frontend::shape_name(s.kind)) + " with too few arguments";
    return false;
  }

  void grow(double v) { size = std::max(size, std::fabs(v)); }

  void add_framed(Part p, const PlacedShape& s, double local_size) {
    p.linear = s.frame.linear();
    p.translation = s.frame.translation();
    grow(p.translation.cwiseAbs().maxCoeff() + local_size * std::max(1.0, p.linear.cwiseAbs().rowwise().sum().maxCoeff()));
    parts_.push_back(std::move(p));
  }

  void add_prism(Part p, const PlacedShape& s, const std::vector<Eigen::Vector2d>& corners) {
    p.kind = Part::Kind::Prism;
    p.linear = s.frame.linear();
    p.translation = s.frame.translation();
    prism_points(p, corners);
    for (const Vec& q : p.points) grow(q.cwiseAbs().maxCoeff());
    parts_.push_back(std::move(p));
  }

  // +1 or -1 for a convex polygon of that orientation (every vertex on the inner side of, or on, every
  // edge's line, and some strictly), 0 for any other: shape_membership.cpp's same-side test means exactly
  // such a polygon; for a non-convex or self-crossing one it does not mean the vertices' hull.
  static int orientation(const std::vector<Vec>& p) {
    int sign = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec& a = p[i];
      const Vec& b = p[(i + 1) % p.size()];
      for (const Vec& q : p) {
        const double cross = (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x());
        const int sg = cross > 0 ? 1 : cross < 0 ? -1 : 0;
        if (sg == 0) continue;
        if (sign != 0 && sg != sign) return 0;
        sign = sg;
      }
    }
    return sign;
  }

  std::vector<Part>& parts_;
};

// A convex set inside the part's hull eroded by r (every point of it has its r-ball in the part's hull),
// or nothing. Exact for polygon prisms, cylinders and swept balls.
std::optional<Part> eroded(const Part& p, double r) {
  Part e = p;
  switch (p.kind) {
    case Part::Kind::Points:
    case Part::Kind::Sector: return std::nullopt;
    case Part::Kind::Prism: {
      // A ball of radius r whose disc lies in the polygon and whose z range lies in the prism's lies in it.
      for (double& b : e.offsets) b -= r;
      e.zlo += r;
      e.zhi -= r;
      if (e.zhi < e.zlo) return std::nullopt;
      const std::vector<Eigen::Vector2d> corners = polygon_vertices(e.normals, e.offsets);
      if (corners.empty()) return std::nullopt;
      prism_points(e, corners);
      return e;
    }
    case Part::Kind::Swept:
      e.radius -= r;
      if (e.radius < 0) return std::nullopt;
      return e;
    case Part::Kind::Cylinder:
      e.radius -= r;
      e.zlo += r;
      e.zhi -= r;
      if (e.radius < 0 || e.zhi < e.zlo) return std::nullopt;
      return e;
    case Part::Kind::HalfSphere:
      // {|v - r z| <= R - 2r, z >= r}: |v| <= R - r and z >= r, so its r-ball is in {|v| <= R, z >= 0}.
      e.radius -= 2 * r;
      if (e.radius < 0) return std::nullopt;
      e.translation += p.linear * Vec(0, 0, r);
      return e;
  }
  return std::nullopt;
}

// A farthest point of one part in world direction n.
Vec part_support(const Part& p, const Vec& n) {
  switch (p.kind) {
    case Part::Kind::Points:
    case Part::Kind::Prism: {
      std::size_t best = 0;
      for (std::size_t i = 1; i < p.points.size(); ++i)
        if (n.dot(p.points[i]) > n.dot(p.points[best])) best = i;
      return p.points[best];
    }
    case Part::Kind::Swept: {
      const Vec& c = p.points.size() == 2 && n.dot(p.points[1]) > n.dot(p.points[0]) ? p.points[1] : p.points[0];
      const double len = n.norm();
      return len > 0 ? Vec(c + p.radius / len * n) : c;
    }
    case Part::Kind::Cylinder:
    case Part::Kind::HalfSphere:
    case Part::Kind::Sector: break;
  }
  // The support of A * X + t in direction n is A * (X's support in direction A^T n) + t.
  const Vec u = p.linear.transpose() * n;
  const double l = std::hypot(u.x(), u.y());
  Vec x;
  if (p.kind == Part::Kind::Cylinder) {
    x = Vec(l > 0 ? p.radius * u.x() / l : p.radius, l > 0 ? p.radius * u.y() / l : 0, u.z() >= 0 ? p.zhi : p.zlo);
  } else if (p.kind == Part::Kind::HalfSphere) {
    if (u.z() >= 0) {
      const double len = u.norm();
      x = len > 0 ? Vec(p.radius / len * u) : Vec(p.radius, 0, 0);
    } else {
      x = l > 0 ? Vec(p.radius * u.x() / l, p.radius * u.y() / l, 0) : Vec(0, 0, 0);
    }
  } else {
    // Sector: the angle in [lo, hi] nearest to u's (cos(theta - phi) largest); the outer arc when that
    // cosine is >= 0, else the inner one.
    const double z = u.z() >= 0 ? p.zhi : p.zlo;
    double theta = p.lo, m = 1;
    if (l > 0) {
      const double phi = std::atan2(u.y(), u.x());
      double in_range = p.lo + std::fmod(phi - p.lo, 2 * kPi);
      if (in_range < p.lo) in_range += 2 * kPi;
      if (in_range <= p.hi) {
        theta = in_range;
      } else {
        const double c_lo = std::cos(p.lo - phi), c_hi = std::cos(p.hi - phi);
        theta = c_lo >= c_hi ? p.lo : p.hi;
        m = std::max(c_lo, c_hi);
      }
    }
    const double rho = m >= 0 ? p.radius : p.inner;
    x = Vec(rho * std::cos(theta), rho * std::sin(theta), z);
  }
  return p.linear * x + p.translation;
}

// The point of hull(w) nearest to p, over every subset of at most four of the points (their affine
// nearest point where its weights are >= 0): the weights (summing to 1) replace `lambda`, the points
// with zero weight are dropped. Any choice gives a point of the hull (the weights are checked), so
// rounding costs optimality at worst, never soundness.
void nearest_in_simplex(std::vector<Vec>& w, std::vector<double>& lambda, const Vec& p) {
  const int k = static_cast<int>(w.size());
  double best = kInf;
  std::vector<int> best_idx;
  std::vector<double> best_mu;
  for (int mask = 1; mask < (1 << k); ++mask) {
    std::vector<int> idx;
    for (int i = 0; i < k; ++i)
      if (mask & (1 << i)) idx.push_back(i);
    if (idx.size() > 4) continue;
    const int m = static_cast<int>(idx.size());
    std::vector<double> mu(static_cast<std::size_t>(m), 0.0);
    if (m == 1) {
      mu[0] = 1;
    } else {
      const Vec y0 = w[static_cast<std::size_t>(idx[0])] - p;
      Eigen::MatrixXd e(3, m - 1);
      for (int j = 1; j < m; ++j) e.col(j - 1) = w[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] - w[static_cast<std::size_t>(idx[0])];
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(e);
      if (qr.rank() < m - 1) continue;
      const Eigen::VectorXd alpha = qr.solve(Eigen::VectorXd(-y0));
      if (!alpha.allFinite()) continue;
      mu[0] = 1 - alpha.sum();
      for (int j = 1; j < m; ++j) mu[static_cast<std::size_t>(j)] = alpha(j - 1);
      if (std::any_of(mu.begin(), mu.end(), [](double v) { return !(v >= 0); })) continue;
    }
    Vec y = Vec::Zero();
    double total = 0;
    for (int j = 0; j < m; ++j) total += mu[static_cast<std::size_t>(j)];
    for (int j = 0; j < m; ++j) y += mu[static_cast<std::size_t>(j)] / total * (w[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] - p);
    if (y.norm() < best) {
      best = y.norm();
      best_idx = idx;
      best_mu = mu;
    }
  }
  std::vector<Vec> nw;
  std::vector<double> nl;
  for (std::size_t j = 0; j < best_idx.size(); ++j) {
    if (best_mu[j] <= 0) continue;
    nw.push_back(w[static_cast<std::size_t>(best_idx[j])]);
    nl.push_back(best_mu[j]);
  }
  if (nw.empty()) {  // every weight zero: cannot happen (they sum to 1); keep the newest point
    nw.assign(1, w.back());
    nl.assign(1, 1.0);
  }
  w = std::move(nw);
  lambda = std::move(nl);
}

Vec combination(const std::vector<Vec>& w, const std::vector<double>& lambda) {
  double total = 0;
  for (double l : lambda) total += l;
  Vec x = Vec::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) x += lambda[i] / total * w[i];
  return x;
}

}  // namespace

HullMembership::HullMembership(const PlacedShape& shape) {
  if (!finite_shape(shape)) {
    error_ = std::string("a non-finite number in ") + frontend::shape_name(shape.kind);
    return;
  }
  Reader reader(parts_);
  reader.read(shape);
  error_ = reader.error;
  if (!error_.empty()) parts_.clear();
  eta_ = kRel * (1 + reader.size);
}

HullMembership::Nearest HullMembership::nearest(const std::vector<Part>& parts, const Eigen::Vector3d& p) const {
  Nearest r{kInf, -kInf};
  if (!error_.empty() || !p.allFinite()) return r;
  if (parts.empty()) {  // an empty hull is far from every point
    r.gap_lo = kInf;
    return r;
  }
  const double scale = eta_ / kRel;
  auto support = [&](const Vec& n) {
    Vec best = part_support(parts.front(), n);
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const Vec x = part_support(parts[i], n);
      if (n.dot(x) > n.dot(best)) best = x;
    }
    return best;
  };
  const Vec anchor = support(Vec::UnitX());
  std::vector<Vec> w{(p - anchor).norm() > 0 ? support(p - anchor) : anchor};
  std::vector<double> lambda{1.0};
  for (int step = 0; step <= kMaxSteps; ++step) {
    const Vec x = combination(w, lambda);
    const Vec v = p - x;
    const double nv = v.norm();
    // x is a convex combination of support points, each within rounding (far below eta) of the hull.
    r.dist_hi = std::min(r.dist_hi, nv * (1 + 1e-14) + eta_);
    if (nv <= 1e-15 * scale || step == kMaxSteps) break;
    const Vec n = v / nv;
    const Vec s = support(n);
    // Every point y of the hull has n . y <= n . s (up to eta), so p is at least n . (p - s) - eta away.
    r.gap_lo = std::max(r.gap_lo, n.dot(p - s) - eta_);
    if (n.dot(s - x) <= 1e-14 * scale) break;  // no support point brings the hull closer: x is nearest
    if (std::any_of(w.begin(), w.end(), [&](const Vec& q) { return (q - s).norm() <= 1e-15 * scale; })) break;
    w.push_back(s);
    lambda.push_back(0.0);
    nearest_in_simplex(w, lambda, p);
  }
  return r;
}

bool HullMembership::within(const Eigen::Vector3d& p, double distance) const {
  return distance >= 0 && nearest(parts_, p).dist_hi <= distance;
}

bool HullMembership::farther_than(const Eigen::Vector3d& p, double distance) const {
  return distance >= 0 && nearest(parts_, p).gap_lo > distance;
}

bool HullMembership::contains_ball(const Eigen::Vector3d& p, double radius) const {
  if (!error_.empty() || parts_.empty() || !(radius >= 0) || !std::isfinite(radius) || !p.allFinite()) return false;
  // p cannot be deeper than -gap_lo: give up early where the ball cannot fit.
  if (nearest(parts_, p).gap_lo > -radius) return false;
  const double delta = 4 * eta_;
  // Every point of the hull of the parts eroded by radius + 2 delta has that ball in the hull (the hull
  // of the eroded parts, grown back, lies in the hull of the parts); p within delta of such a point (the
  // eroded parts' rounding is far below delta) has its radius-ball in the hull.
  std::vector<Part> inner;
  for (const Part& part : parts_)
    if (auto e = eroded(part, radius + 2 * delta)) inner.push_back(std::move(*e));
  if (!inner.empty() && nearest(inner, p).dist_hi <= delta) return true;
  // Each vertex c of the polytope around ball(p, rho) is within delta of a point of the hull; the hull of
  // those points lies in the hull and contains the polytope shrunk by delta, hence ball(p, rho - delta),
  // and rho - delta - (the rounding of c, far below delta) >= radius.
  const double rho = radius + 2 * delta;
  for (const Vec& v : ball_outer_vertices()) {
    if (nearest(parts_, p + rho * v).dist_hi > delta) return false;
  }
  return true;
}

std::optional<bool> HullMembership::contains(const Eigen::Vector3d& p) const {
  if (!error_.empty()) return std::nullopt;
  if (farther_than(p, 0)) return false;
  if (contains_ball(p, 0)) return true;
  return std::nullopt;
}

std::optional<bool> membership(const PlacedShape& shape, const Eigen::Vector3d& world_point) {
  switch (shape.kind) {
    case ShapeKind::Union: {
      bool unknown = false;
      for (const PlacedShape& part : shape.parts) {
        const std::optional<bool> in = membership(part, world_point);
        if (in && *in) return true;
        if (!in) unknown = true;
      }
      if (unknown) return std::nullopt;
      return false;
    }
    case ShapeKind::Hull: {
      for (const PlacedShape& part : shape.parts) {
        const std::optional<bool> in = membership(part, world_point);
        if (in && *in) return true;
      }
      for (const Vec& q : shape.points)
        if (shape.frame * q == world_point) return true;
      return HullMembership(shape).contains(world_point);
    }
    default: return contains(shape, world_point);
  }
}

}  // namespace pgcd::geometry
