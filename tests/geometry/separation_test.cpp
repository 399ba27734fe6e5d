// Exact separation of convex point sets: verdicts on touching, nearly touching, overlapping and
// rotated polytopes, and the timing of separate() on enclosure-sized point sets.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "pgcd/geometry/separation.h"

namespace pgcd::geometry {
namespace {

std::vector<Point3> cube(double x0, double y0, double z0, double side) {
  std::vector<Point3> r;
  for (int m = 0; m < 8; ++m) {
    r.push_back({x0 + ((m & 1) ? side : 0), y0 + ((m & 2) ? side : 0), z0 + ((m & 4) ? side : 0)});
  }
  return r;
}

std::vector<Point3> rotated(const std::vector<Point3>& s, double angle, const Point3& shift) {
  std::vector<Point3> r;
  const double c = std::cos(angle), sn = std::sin(angle);
  for (const Point3& p : s) r.push_back({c * p[0] - sn * p[1] + shift[0], sn * p[0] + c * p[1] + shift[1], p[2] + shift[2]});
  return r;
}

TEST(Separation, EmptyIsDisjoint) {
  EXPECT_EQ(separate({}, cube(0, 0, 0, 1), 0).verdict, Separation::Disjoint);
  EXPECT_EQ(separate(cube(0, 0, 0, 1), {}, 0).verdict, Separation::Disjoint);
}

TEST(Separation, FarCubesAreDisjointWithDistanceBound) {
  const SeparationResult r = separate(cube(0, 0, 0, 1), cube(3, 0, 0, 1), 0);
  ASSERT_EQ(r.verdict, Separation::Disjoint);
  EXPECT_LE(r.distance, 2.0);
  EXPECT_GT(r.distance, 1.9);
  // Diagonal: true distance sqrt(3) * 1.
  const SeparationResult d = separate(cube(0, 0, 0, 1), cube(2, 2, 2, 1), 0);
  ASSERT_EQ(d.verdict, Separation::Disjoint);
  EXPECT_LE(d.distance, std::sqrt(3.0));
  EXPECT_GT(d.distance, 0.5);
}

TEST(Separation, TouchingCubes) {
  const auto a = cube(0, 0, 0, 1);
  const auto b = cube(1, 0.2, 0.3, 1);  // shares part of the face x = 1
  EXPECT_EQ(separate(a, b, 1e-9).verdict, Separation::Touching);
  EXPECT_EQ(separate(a, b, 0).verdict, Separation::Overlapping);
  // Edge and corner contact.
  EXPECT_EQ(separate(a, cube(1, 1, 0, 1), 1e-9).verdict, Separation::Touching);
  EXPECT_EQ(separate(a, cube(1, 1, 1, 1), 1e-9).verdict, Separation::Touching);
}

TEST(Separation, NearlyTouchingCubesAreDisjoint) {
  const auto a = cube(0, 0, 0, 1);
  const SeparationResult r = separate(a, cube(1 + 1e-9, 0.5, 0.5, 1), 0);
  ASSERT_EQ(r.verdict, Separation::Disjoint);
  EXPECT_GT(r.distance, 0);
  EXPECT_LE(r.distance, 1e-9);
  // The smallest gap there is: one ulp past 1.
  const SeparationResult u = separate(a, cube(std::nextafter(1.0, 2.0), 0, 0, 1), 0);
  EXPECT_EQ(u.verdict, Separation::Disjoint);
  EXPECT_LE(u.distance, 3e-16);
}

TEST(Separation, OverlappingCubes) {
  const auto a = cube(0, 0, 0, 1);
  EXPECT_EQ(separate(a, cube(0.5, 0.5, 0.5, 1), 0).verdict, Separation::Overlapping);
  EXPECT_EQ(separate(a, cube(0.5, 0.5, 0.5, 1), 0.1).verdict, Separation::Overlapping);
  // Overlap of 1e-3 along x: Touching only when the slack covers it.
  const auto b = cube(1 - 1e-3, 0, 0, 1);
  EXPECT_EQ(separate(a, b, 1e-4).verdict, Separation::Overlapping);
  EXPECT_EQ(separate(a, b, 2e-3).verdict, Separation::Touching);
}

TEST(Separation, TetrahedronAndPoints) {
  const std::vector<Point3> t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(separate(t, {{0.1, 0.1, 0.1}}, 0).verdict, Separation::Overlapping);  // inside
  EXPECT_EQ(separate(t, {{1.0 / 3, 1.0 / 3, 1.0 / 3 + 1e-12}}, 0).verdict, Separation::Disjoint);
  EXPECT_EQ(separate(t, {{0.25, 0.25, 0.5}}, 0).verdict, Separation::Overlapping);  // on the slanted face
  EXPECT_EQ(separate(t, {{0.25, 0.25, 0.5}}, 1e-12).verdict, Separation::Touching);
  EXPECT_EQ(separate(t, {{0, 0, 0}}, 0).verdict, Separation::Overlapping);  // a vertex
  const SeparationResult far = separate(t, {{1, 1, 1}}, 0);
  ASSERT_EQ(far.verdict, Separation::Disjoint);
  // Distance from (1,1,1) to the face x + y + z = 1 is 2 / sqrt(3).
  EXPECT_LE(far.distance, 2 / std::sqrt(3.0));
  EXPECT_GT(far.distance, 0.5);
}

TEST(Separation, RotatedBoxes) {
  const std::vector<Point3> base = cube(-0.5, -0.5, -0.5, 1);
  // A unit cube rotated by 45 degrees has half-width sqrt(2)/2 along x.
  const auto a = rotated(base, M_PI / 4, {0, 0, 0});
  EXPECT_EQ(separate(a, cube(0.71, -0.1, -0.1, 0.2), 0).verdict, Separation::Disjoint);
  EXPECT_EQ(separate(a, cube(0.70, -0.1, -0.1, 0.2), 0).verdict, Separation::Overlapping);
  // Two rotated boxes face to face: separating plane is a face normal, not an axis or centroid line.
  const auto b = rotated(base, 0.3, {0, 0, 0});
  const double c = std::cos(0.3), s = std::sin(0.3);
  const auto near = rotated(cube(-0.5, -0.5, -0.5, 1), 0.3, {c * (1 + 1e-9) + s * 0.3, s * (1 + 1e-9) - c * 0.3, 0});
  EXPECT_EQ(separate(b, near, 0).verdict, Separation::Disjoint);
  const auto deep = rotated(cube(-0.5, -0.5, -0.5, 1), 0.3, {c * 0.9 + s * 0.3, s * 0.9 - c * 0.3, 0});
  EXPECT_EQ(separate(b, deep, 0.05).verdict, Separation::Overlapping);
  EXPECT_EQ(separate(b, deep, 0.2).verdict, Separation::Touching);
}

TEST(Separation, RandomAgreesWithSampledWitnesses) {
  // Random point clouds: whenever the verdict is Disjoint, no convex combination may coincide; whenever
  // two sample points are equal (shared point), the verdict cannot be Disjoint.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int disjoint = 0, other = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Point3> a, b;
    const Point3 shift{u(rng) * 2.5, u(rng) * 2.5, u(rng) * 2.5};
    for (int i = 0; i < 20; ++i) a.push_back({u(rng), u(rng), u(rng)});
    for (int i = 0; i < 20; ++i) b.push_back({u(rng) + shift[0], u(rng) + shift[1], u(rng) + shift[2]});
    const SeparationResult r = separate(a, b, 0);
    // A common point (the midpoint of a's first point and ...) would be a witness; use the exact
    // criterion instead: the distance bound must not exceed the distance of any pair of points.
    if (r.verdict == Separation::Disjoint) {
      ++disjoint;
      for (const Point3& p : a) {
        for (const Point3& q : b) {
          EXPECT_LE(r.distance, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
        }
      }
    } else {
      ++other;
    }
    // A shared point forbids Disjoint.
    std::vector<Point3> b2 = b;
    b2.push_back(a[3]);
    EXPECT_NE(separate(a, b2, 0).verdict, Separation::Disjoint);
  }
  EXPECT_GT(disjoint, 20);
  EXPECT_GT(other, 20);
}

// separated() decides most pairs without the exact distance (certified axes, Frank-Wolfe, GJK's
// tetrahedra about the origin and its separating directions, separation.cpp); separate() always asks
// the exact distance where the cheap axes fail. With no slack the two must agree on every pair, also
// on clouds placed so that they nearly touch or overlap a little, where a wrongly oriented or wrongly
// certified GJK step would show.
TEST(Separation, SeparatedAgreesWithTheExactDistance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int apart = 0, meeting = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::vector<Point3> a, b;
    const int na = 4 + trial % 13, nb = 4 + (trial / 13) % 11;
    for (int i = 0; i < na; ++i) a.push_back({u(rng), u(rng), u(rng)});
    const double scale = trial % 3 == 0 ? 2.5 : 1.0 + 0.1 * u(rng);  // a third far, the rest near contact
    const Point3 dir{u(rng), u(rng), u(rng)};
    const double len = std::hypot(dir[0], dir[1], dir[2]);
    for (int i = 0; i < nb; ++i) {
      b.push_back({u(rng) * 0.5 + dir[0] / len * scale, u(rng) * 0.5 + dir[1] / len * scale, u(rng) * 0.5 + dir[2] / len * scale});
    }
    const bool exact_apart = separate(a, b, 0).verdict == Separation::Disjoint;
    EXPECT_EQ(separated(a, b, 0), exact_apart) << "trial " << trial;
    (exact_apart ? apart : meeting) += 1;
  }
  EXPECT_GT(apart, 300);
  EXPECT_GT(meeting, 300);
}

TEST(Separation, ExtremePointsKeepTheHull) {
  std::vector<Point3> c = cube(0, 0, 0, 1);
  c.push_back({0.5, 0.5, 0.5});
  c.push_back({0.5, 0.5, 1});  // on a face
  c.push_back({1, 0.5, 1});    // on an edge
  EXPECT_EQ(extreme_points(c).size(), 8u);
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  std::vector<Point3> cloud;
  for (int i = 0; i < 500; ++i) cloud.push_back({g(rng), g(rng), 0.3 * g(rng)});
  const std::vector<Point3> e = extreme_points(cloud);
  EXPECT_LT(e.size(), cloud.size());
  EXPECT_GT(e.size(), 10u);
  for (const Point3& p : cloud) EXPECT_NE(separate(e, {p}, 0).verdict, Separation::Disjoint);
  for (const Point3& p : e) EXPECT_NE(std::find(cloud.begin(), cloud.end(), p), cloud.end());
  // Coplanar input is fine too.
  std::vector<Point3> flat{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  const std::vector<Point3> fe = extreme_points(flat);
  for (const Point3& p : flat) EXPECT_NE(separate(fe, {p}, 0).verdict, Separation::Disjoint);
}

TEST(Separation, Timing) {
  // Enclosure-sized sets: 100-200 points on two spheres, disjoint and overlapping.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  auto ball = [&](double cx, int n) {
    std::vector<Point3> r;
    for (int i = 0; i < n; ++i) {
      double x = g(rng), y = g(rng), z = g(rng);
      const double l = std::sqrt(x * x + y * y + z * z);
      r.push_back({cx + x / l, y / l, z / l});
    }
    return r;
  };
  for (const double gap : {0.5, 0.0, -0.5}) {
    const auto a = ball(0, 150), b = ball(2 + gap, 150);
    const int reps = 200;
    const auto t0 = std::chrono::steady_clock::now();
    Separation v{};
    for (int i = 0; i < reps; ++i) v = separate(a, b, 0).verdict;
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
    std::printf("separate 150 vs 150 points, centre gap %.1f: verdict %d, %.1f us per call\n", gap, static_cast<int>(v), us);
    const auto e0 = std::chrono::steady_clock::now();
    std::size_t kept = 0;
    for (int i = 0; i < 20; ++i) kept = extreme_points(a).size();
    const double eus = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - e0).count() / 20;
    std::printf("  extreme_points of 150: %zu kept, %.1f us\n", kept, eus);
    if (gap > 0) {
      EXPECT_EQ(v, Separation::Disjoint);
    }
    if (gap < 0) {
      EXPECT_EQ(v, Separation::Overlapping);
    }
  }
}

}  // namespace
}  // namespace pgcd::geometry
