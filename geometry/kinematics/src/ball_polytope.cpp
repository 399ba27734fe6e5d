#include "pgcd/geometry/ball_polytope.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace pgcd::geometry {

using Vec = Eigen::Vector3d;

const std::vector<Vec>& ball_directions() {
  static const std::vector<Vec> d = [] {
    std::vector<Vec> r;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          if (i || j || k) r.push_back(Vec(i, j, k).normalized());
    return r;
  }();
  return d;
}

const std::vector<Vec>& ball_outer_vertices() {
  static const std::vector<Vec> v = [] {
    const std::vector<Vec>& d = ball_directions();
    std::vector<Vec> r;
    for (std::size_t i = 0; i < d.size(); ++i)
      for (std::size_t j = i + 1; j < d.size(); ++j)
        for (std::size_t k = j + 1; k < d.size(); ++k) {
          Eigen::Matrix3d a;
          a.row(0) = d[i];
          a.row(1) = d[j];
          a.row(2) = d[k];
          if (std::fabs(a.determinant()) < 1e-9) continue;
          const Vec x = a.inverse() * Vec(1, 1, 1);
          if (!std::all_of(d.begin(), d.end(), [&](const Vec& n) { return n.dot(x) <= 1 + 1e-9; })) continue;
          if (std::none_of(r.begin(), r.end(), [&](const Vec& y) { return (y - x).norm() < 1e-9; })) r.push_back(x);
        }
    for (Vec& x : r) x *= 1 + 1e-9;
    return r;
  }();
  return v;
}

}  // namespace pgcd::geometry
