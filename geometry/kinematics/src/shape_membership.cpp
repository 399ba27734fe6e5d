#include "pgcd/geometry/shape_membership.h"

#include <algorithm>
#include <cmath>

namespace pgcd::geometry {
namespace {

double margin(const PlacedShape& s, std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : 0.0; }

bool in_polygon(const Eigen::Vector3d& v, const std::vector<Eigen::Vector3d>& vertices) {
  // Convex polygon of either orientation: v is inside when it is on the same side of every edge.
  int sign = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d& a = vertices[i];
    const Eigen::Vector3d& b = vertices[(i + 1) % vertices.size()];
    const double cross = (b.x() - a.x()) * (v.y() - a.y()) - (b.y() - a.y()) * (v.x() - a.x());
    const int s = cross > 0 ? 1 : cross < 0 ? -1 : 0;
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

}  // namespace

std::optional<bool> contains(const PlacedShape& s, const Eigen::Vector3d& world_point) {
  const Eigen::Vector3d v = s.frame.inverse() * world_point;
  const double rho = std::hypot(v.x(), v.y());
  switch (s.kind) {
    case frontend::ShapeKind::Box: {
      const Eigen::Vector3d& c = s.points.at(0);
      const Eigen::Vector3d& h = s.points.at(1);
      for (int q = 0; q < 3; ++q) {
        if (std::fabs(v[q] - c[q]) > std::fabs(h[q]) + margin(s, q)) return false;
      }
      return true;
    }
    case frontend::ShapeKind::BoxCorners: {
      const Eigen::Vector3d& a = s.points.at(0);
      const Eigen::Vector3d& b = s.points.at(1);
      for (int q = 0; q < 3; ++q) {
        if (std::fabs(v[q] - (a[q] + b[q]) / 2) > std::fabs(b[q] - a[q]) / 2 + margin(s, q)) return false;
      }
      return true;
    }
    case frontend::ShapeKind::Cylinder: {
      const double r = s.scalars.at(0), h = s.scalars.at(1), e = margin(s, 2);
      return -e <= v.z() && v.z() <= h + e && rho <= r + e;
    }
    case frontend::ShapeKind::Sphere: return v.norm() <= s.scalars.at(0);
    case frontend::ShapeKind::HalfSphere: return v.norm() <= s.scalars.at(0) && v.z() >= 0;
    case frontend::ShapeKind::Capsule: {
      const double r = s.scalars.at(0), h = s.scalars.at(1);
      const double z = std::clamp(v.z(), std::min(0.0, h), std::max(0.0, h));
      return (v - Eigen::Vector3d(0, 0, z)).norm() <= r;
    }
    case frontend::ShapeKind::HexPrism: {
      const double d1 = s.scalars.at(0), d2 = s.scalars.at(1), h = s.scalars.at(2);
      if (v.z() < 0 || v.z() > h) return false;
      for (int k = 0; k < 6; ++k) {
        const double angle = k * M_PI / 3;
        const double d = k % 2 == 0 ? d2 : d1;
        if (std::cos(angle) * v.x() + std::sin(angle) * v.y() > d) return false;
      }
      return true;
    }
    case frontend::ShapeKind::Prism: {
      const double h = s.scalars.at(0);
      return 0 <= v.z() && v.z() <= h && in_polygon(v, s.points);
    }
    case frontend::ShapeKind::Ring:
    case frontend::ShapeKind::Sector: {
      const double r1 = s.scalars.at(0), r2 = s.scalars.at(1), h = s.scalars.at(2);
      if (v.z() < 0 || v.z() > h || rho < r1 || rho > r2) return false;
      if (s.kind == frontend::ShapeKind::Ring) return true;
      const double lo = std::min(s.scalars.at(3), s.scalars.at(4));
      const double hi = std::max(s.scalars.at(3), s.scalars.at(4));
      if (hi - lo >= 2 * M_PI) return true;
      double phi = std::atan2(v.y(), v.x());
      while (phi < lo) phi += 2 * M_PI;
      while (phi > lo + 2 * M_PI) phi -= 2 * M_PI;
      return phi <= hi;
    }
    case frontend::ShapeKind::Union: {
      bool unknown = false;
      for (const PlacedShape& part : s.parts) {
        const std::optional<bool> in = contains(part, world_point);
        if (in && *in) return true;
        if (!in) unknown = true;
      }
      if (unknown) return std::nullopt;
      return false;
    }
    case frontend::ShapeKind::Hull: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace pgcd::geometry
