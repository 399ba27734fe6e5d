// Polytope enclosures of symbolic shapes over boxes of states: soundness by sampling against
// the exact membership of shape_membership.h, tightness, the inner test, and shape_variables.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/separation.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::geometry {
namespace {

using frontend::ShapeKind;
using solver::Interval;
using solver::TermId;

// A context with a few variables and the frame rotz(theta) * rotx(phi), translated by (tx, 0.5, -0.2).
struct Fixture {
  solver::Context ctx;
  TermId theta = ctx.var("theta", {-3, 3});
  TermId phi = ctx.var("phi", {-1, 1});
  TermId tx = ctx.var("tx", {-1, 1});
  TermId r = ctx.var("r", {0.5, 1.5});
  TermId u = ctx.var("u", {-1, 1});

  TermId c(double v) { return ctx.constant(v); }

  SymFrame frame() {
    const TermId ct = ctx.cos(theta), st = ctx.sin(theta), cp = ctx.cos(phi), sp = ctx.sin(phi);
    SymFrame f;
    f.r = {ct, ctx.neg(ctx.mul(st, cp)), ctx.mul(st, sp),  //
           st, ctx.mul(ct, cp),          ctx.neg(ctx.mul(ct, sp)),  //
           c(0), sp,                     cp};
    f.t = {tx, c(0.5), c(-0.2)};
    return f;
  }
  SymPoint pt(TermId x, TermId y, TermId z) { return {{x, y, z}}; }
  SymPoint ptc(double x, double y, double z) { return {{c(x), c(y), c(z)}}; }
  SymShape shape(ShapeKind k, std::vector<TermId> scalars, std::vector<SymPoint> points = {}) {
    SymShape s;
    s.kind = k;
    s.frame = frame();
    s.scalars = std::move(scalars);
    s.points = std::move(points);
    return s;
  }
};

// The placed shape at one state (terms evaluated on the degenerate box; midpoints of the ulp-wide results).
PlacedShape place(const solver::Context& ctx, const SymShape& s, const std::vector<double>& state) {
  solver::Box box;
  for (const double v : state) box.push_back(Interval::point(v));
  std::vector<Interval> val;
  ctx.evaluate(box, val);
  auto at = [&](TermId t) { return val[static_cast<std::size_t>(t)].mid(); };
  std::function<PlacedShape(const SymShape&)> go = [&](const SymShape& x) {
    PlacedShape p;
    p.kind = x.kind;
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m(i, j) = at(x.frame.r[static_cast<std::size_t>(3 * i + j)]);
    }
    p.frame.linear() = m;
    p.frame.translation() = Eigen::Vector3d(at(x.frame.t[0]), at(x.frame.t[1]), at(x.frame.t[2]));
    for (const TermId t : x.scalars) p.scalars.push_back(at(t));
    for (const SymPoint& q : x.points) p.points.emplace_back(at(q.c[0]), at(q.c[1]), at(q.c[2]));
    for (const SymShape& part : x.parts) p.parts.push_back(go(part));
    return p;
  };
  return go(s);
}

bool in_enclosure(const std::vector<ConvexPiece>& pieces, const Eigen::Vector3d& w) {
  for (const ConvexPiece& piece : pieces) {
    if (separate(piece.points, {{w.x(), w.y(), w.z()}}, 0).verdict != Separation::Disjoint) return true;
  }
  return false;
}

// A random sub-box of the domain: each variable fixed, narrow, or wide.
solver::Box random_box(const solver::Context& ctx, std::mt19937& rng, bool degenerate = false) {
  solver::Box box;
  std::uniform_real_distribution<double> unit(0, 1);
  const double widths[] = {0, 1e-6, 1e-2, 0.2};
  for (const solver::Variable& v : ctx.variables()) {
    const double w = degenerate ? 0.0 : widths[rng() % 4] * (v.domain.hi - v.domain.lo);
    const double lo = v.domain.lo + unit(rng) * (v.domain.hi - v.domain.lo - w);
    box.push_back({lo, lo + w});
  }
  return box;
}

std::vector<double> random_state(const solver::Box& box, std::mt19937& rng) {
  std::vector<double> s;
  for (const Interval& i : box) s.push_back(std::uniform_real_distribution<double>(i.lo, i.hi)(rng));
  return s;
}

struct Stats {
  int inside = 0;        // sampled points of the shape (all must be enclosed)
  int far_outside = 0;   // sampled points far outside the shape at every... at the sampled state
  int far_excluded = 0;  // of those, excluded by the enclosure on degenerate boxes
};

// Soundness: points of the exact shape at random states of random boxes lie in the enclosure of the box.
// `extent` bounds the shape in its local frame. Hull shapes, which contains() does not decide, pass
// `member` instead.
Stats check_outer(Fixture& f, const SymShape& s, double extent, int boxes, int states, int samples,
                  const std::function<std::optional<bool>(const PlacedShape&, const Eigen::Vector3d&)>& member = contains) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-extent, extent);
  Stats st;
  for (int b = 0; b < boxes; ++b) {
    const solver::Box box = random_box(f.ctx, rng, b % 4 == 0);
    std::string error;
    const auto pieces = outer_enclosure(f.ctx, s, box, EnclosureOptions{}, &error);
    EXPECT_TRUE(pieces.has_value()) << error;
    if (!pieces) return st;
    const bool degenerate = std::all_of(box.begin(), box.end(), [](const Interval& i) { return i.is_point(); });
    for (int k = 0; k < states; ++k) {
      const std::vector<double> state = random_state(box, rng);
      const PlacedShape placed = place(f.ctx, s, state);
      for (int n = 0; n < samples; ++n) {
        const Eigen::Vector3d local(u(rng), u(rng), u(rng));
        const Eigen::Vector3d w = s.kind == ShapeKind::Hull || s.kind == ShapeKind::Union ? local : placed.frame * local;
        const std::optional<bool> in = member(placed, w);
        EXPECT_TRUE(in.has_value());
        if (!in) return st;
        if (*in) {
          ++st.inside;
          const bool enclosed = in_enclosure(*pieces, w);
          EXPECT_TRUE(enclosed) << "box " << b << " state " << k << " point " << w.transpose();
          if (!enclosed) return st;
        } else if (degenerate) {
          // Tightness: a point 15% of the extent outside (in every direction) must be excluded.
          bool far = true;
          for (int d = 0; d < 26 && far; ++d) {
            const int dx = d % 3 - 1, dy = d / 3 % 3 - 1, dz = d / 9 - 1;
            const Eigen::Vector3d off = Eigen::Vector3d(dx, dy, dz) * 0.15 * extent;
            const Eigen::Vector3d l = (s.kind == ShapeKind::Hull || s.kind == ShapeKind::Union ? w : local) + off;
            const Eigen::Vector3d ww = s.kind == ShapeKind::Hull || s.kind == ShapeKind::Union ? l : placed.frame * l;
            const auto o = member(placed, ww);
            far = o && !*o;
          }
          if (far) {
            ++st.far_outside;
            if (!in_enclosure(*pieces, w)) ++st.far_excluded;
          }
        }
      }
    }
  }
  return st;
}

void expect_sound_and_tight(const Stats& st) {
  EXPECT_GT(st.inside, 200);  // the test sampled the shape
  EXPECT_EQ(st.far_excluded, st.far_outside);
  EXPECT_GT(st.far_outside, 0);
}

constexpr int kBoxes = 40, kStates = 10, kSamples = 80;  // 32000 sampled points per kind

TEST(Enclosure, Box) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Box, {f.c(0.05), f.ctx.mul(f.c(0.1), f.u), f.c(0)},
                             {f.pt(f.u, f.c(0.1), f.c(0)), f.pt(f.c(0.4), f.r, f.c(-0.3))});
  expect_sound_and_tight(check_outer(f, s, 2, kBoxes, kStates, kSamples));
}

TEST(Enclosure, BoxCorners) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::BoxCorners, {f.c(0.0), f.c(0.1), f.c(0.02)},
                             {f.pt(f.u, f.c(-0.5), f.c(0)), f.pt(f.c(0.3), f.r, f.ctx.neg(f.r))});
  expect_sound_and_tight(check_outer(f, s, 2, kBoxes, kStates, kSamples));
}

TEST(Enclosure, Cylinder) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Cylinder, {f.r, f.ctx.add(f.c(1), f.u), f.c(0.05)});
  expect_sound_and_tight(check_outer(f, s, 2.5, kBoxes, kStates, kSamples));
}

TEST(Enclosure, SphereAndHalfSphere) {
  Fixture f;
  expect_sound_and_tight(check_outer(f, f.shape(ShapeKind::Sphere, {f.r}), 1.6, kBoxes, kStates, kSamples));
  expect_sound_and_tight(check_outer(f, f.shape(ShapeKind::HalfSphere, {f.r}), 1.6, kBoxes, kStates, kSamples));
}

TEST(Enclosure, Capsule) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Capsule, {f.ctx.mul(f.c(0.5), f.r), f.u});
  expect_sound_and_tight(check_outer(f, s, 1.8, kBoxes, kStates, kSamples));
}

TEST(Enclosure, HexPrism) {
  Fixture f;
  expect_sound_and_tight(
      check_outer(f, f.shape(ShapeKind::HexPrism, {f.r, f.c(0.8), f.c(0.5)}), 2, kBoxes, kStates, kSamples));
  // d1 > 2 d2: the odd sides are redundant (a triangle).
  expect_sound_and_tight(
      check_outer(f, f.shape(ShapeKind::HexPrism, {f.c(1.5), f.ctx.mul(f.c(0.5), f.r), f.c(0.5)}), 2, kBoxes,
                  kStates, kSamples));
}

TEST(Enclosure, Prism) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Prism, {f.r},
                             {f.ptc(0, 0, 0), f.ptc(1, 0, 0.3), f.pt(f.c(1.2), f.ctx.add(f.c(0.8), f.ctx.mul(f.c(0.2), f.u)), f.c(0)),
                              f.ptc(0.2, 1, 0), f.ptc(-0.5, 0.4, 0)});
  expect_sound_and_tight(check_outer(f, s, 1.6, kBoxes, kStates, kSamples));
  // Collinear polygon: no bounded enclosure.
  const SymShape bad = f.shape(ShapeKind::Prism, {f.r}, {f.ptc(0, 0, 0), f.ptc(1, 0, 0), f.ptc(2, 0, 0)});
  std::string error;
  EXPECT_FALSE(outer_enclosure(f.ctx, bad, f.ctx.domain(), {}, &error).has_value());
  EXPECT_FALSE(error.empty());
}

TEST(Enclosure, RingAndSector) {
  Fixture f;
  expect_sound_and_tight(check_outer(f, f.shape(ShapeKind::Ring, {f.ctx.mul(f.c(0.5), f.r), f.c(1.6), f.c(0.4)}),
                                     1.7, kBoxes, kStates, kSamples));
  expect_sound_and_tight(check_outer(
      f, f.shape(ShapeKind::Sector, {f.c(0.5), f.r, f.c(0.4), f.u, f.c(2.0)}), 1.6, kBoxes, kStates, kSamples));
  // A sector wider than pi, angles given high-to-low.
  expect_sound_and_tight(check_outer(
      f, f.shape(ShapeKind::Sector, {f.c(0.3), f.c(1.0), f.c(0.4), f.c(4.5), f.ctx.mul(f.c(0.5), f.u)}), 1.1,
      kBoxes, kStates, kSamples));
}

TEST(Enclosure, UnionAndHull) {
  Fixture f;
  SymShape un;
  un.kind = ShapeKind::Union;
  un.parts = {f.shape(ShapeKind::Sphere, {f.ctx.mul(f.c(0.5), f.r)}),
              f.shape(ShapeKind::Box, {}, {f.ptc(1, 0, 0), f.ptc(0.3, 0.3, 0.3)})};
  const Stats su = check_outer(f, un, 2.0, kBoxes, kStates, kSamples);
  EXPECT_GT(su.inside, 200);

  // hull(sphere, box, point): membership by sampling convex combinations is not exact, so test that
  // points of the parts, the point and random combinations of them are enclosed.
  SymShape hull;
  hull.kind = ShapeKind::Hull;
  hull.parts = un.parts;
  hull.points = {f.pt(f.tx, f.c(2), f.u)};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  int checked = 0;
  for (int b = 0; b < 40; ++b) {
    const solver::Box box = random_box(f.ctx, rng);
    const auto pieces = outer_enclosure(f.ctx, hull, box, {}, nullptr);
    ASSERT_TRUE(pieces.has_value());
    ASSERT_EQ(pieces->size(), 1u);
    for (int k = 0; k < 5; ++k) {
      const std::vector<double> state = random_state(box, rng);
      const PlacedShape p = place(f.ctx, hull, state);
      const Eigen::Vector3d q = [&] {
        solver::Box pb;
        for (const double v : state) pb.push_back(Interval::point(v));
        std::vector<Interval> val;
        f.ctx.evaluate(pb, val);
        return Eigen::Vector3d(val[static_cast<std::size_t>(hull.points[0].c[0])].mid(),
                               val[static_cast<std::size_t>(hull.points[0].c[1])].mid(),
                               val[static_cast<std::size_t>(hull.points[0].c[2])].mid());
      }();
      for (int n = 0; n < 10; ++n) {
        Eigen::Vector3d a, c;
        do a = Eigen::Vector3d(sym(rng), sym(rng), sym(rng)) * 1.5; while (!*contains(p.parts[0], p.parts[0].frame * a));
        do c = Eigen::Vector3d(sym(rng), sym(rng), sym(rng)) * 1.5; while (!*contains(p.parts[1], p.parts[1].frame * c));
        double l1 = unit(rng), l2 = unit(rng), l3 = unit(rng);
        const double sum = l1 + l2 + l3;
        const Eigen::Vector3d w = (l1 * (p.parts[0].frame * a) + l2 * (p.parts[1].frame * c) + l3 * q) / sum;
        ASSERT_TRUE(in_enclosure(*pieces, w));
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2000);
}

TEST(Enclosure, UndefinedTermIsAnError) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Sphere, {f.ctx.sqrt(f.u)});
  std::string error;
  solver::Box negative = f.ctx.domain();
  negative[4] = {-1, -0.5};
  EXPECT_FALSE(outer_enclosure(f.ctx, s, negative, {}, &error).has_value());
  EXPECT_FALSE(error.empty());
  solver::Box positive = f.ctx.domain();
  positive[4] = {0.25, 1};
  EXPECT_TRUE(outer_enclosure(f.ctx, s, positive, {}, &error).has_value());
}

TEST(Enclosure, PointCountsStaySmall) {
  Fixture f;
  solver::Box box = f.ctx.domain();
  for (Interval& i : box) i = Interval::point(i.mid());
  const auto cyl = outer_enclosure(f.ctx, f.shape(ShapeKind::Cylinder, {f.r, f.c(1)}), box, {}, nullptr);
  ASSERT_TRUE(cyl.has_value());
  ASSERT_EQ(cyl->size(), 1u);
  EXPECT_LE((*cyl)[0].points.size(), 48u * 8);
  const auto ring = outer_enclosure(f.ctx, f.shape(ShapeKind::Ring, {f.c(0.5), f.r, f.c(1)}), box, {}, nullptr);
  ASSERT_TRUE(ring.has_value());
  EXPECT_EQ(ring->size(), 24u);
}

// ---------------------------------------------------------------------------------------------------
// certainly_inside: when it says yes, random states and random points of the hull are inside.

int check_inner(Fixture& f, const SymShape& s, double spread) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  int proved = 0;
  for (int b = 0; b < 200; ++b) {
    solver::Box box = random_box(f.ctx, rng);
    for (Interval& i : box) i.hi = i.lo + (i.hi - i.lo) * 0.05;  // narrow boxes, where proofs happen
    // Four points near a point of the shape at the box's lower corner.
    std::vector<double> corner;
    for (const Interval& i : box) corner.push_back(i.lo);
    const PlacedShape p0 = place(f.ctx, s, corner);
    Eigen::Vector3d centre;
    int tries = 0;
    do centre = Eigen::Vector3d(sym(rng), sym(rng), sym(rng)) * 1.5;
    while (!*contains(p0, p0.frame * centre) && ++tries < 1000);
    if (tries >= 1000) continue;
    std::vector<Point3> pts;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d w = p0.frame * (centre + Eigen::Vector3d(sym(rng), sym(rng), sym(rng)) * spread);
      pts.push_back({w.x(), w.y(), w.z()});
    }
    if (!certainly_inside(f.ctx, pts, s, box, {})) continue;
    ++proved;
    for (int k = 0; k < 30; ++k) {
      const PlacedShape p = place(f.ctx, s, random_state(box, rng));
      double l[4], sum = 0;
      for (double& x : l) sum += (x = unit(rng));
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      for (int j = 0; j < 4; ++j) w += l[j] / sum * Eigen::Vector3d(pts[j][0], pts[j][1], pts[j][2]);
      if (k < 4) w = Eigen::Vector3d(pts[k][0], pts[k][1], pts[k][2]);
      const bool in = *contains(p, w);
      EXPECT_TRUE(in) << "box " << b;
      if (!in) return proved;
    }
  }
  return proved;
}

TEST(CertainlyInside, SoundOnEveryKind) {
  Fixture f;
  std::vector<SymShape> shapes{
      f.shape(ShapeKind::Box, {f.c(0.05), f.c(0), f.c(0.1)}, {f.pt(f.u, f.c(0.1), f.c(0)), f.pt(f.c(0.6), f.r, f.c(-0.5))}),
      f.shape(ShapeKind::BoxCorners, {}, {f.pt(f.u, f.c(-0.5), f.c(0)), f.pt(f.c(0.6), f.r, f.ctx.neg(f.r))}),
      f.shape(ShapeKind::Cylinder, {f.r, f.c(1), f.c(0.05)}),
      f.shape(ShapeKind::Sphere, {f.r}),
      f.shape(ShapeKind::HalfSphere, {f.r}),
      f.shape(ShapeKind::Capsule, {f.ctx.mul(f.c(0.5), f.r), f.u}),
      f.shape(ShapeKind::HexPrism, {f.r, f.c(0.8), f.c(0.5)}),
      f.shape(ShapeKind::Prism, {f.r}, {f.ptc(0, 0, 0), f.ptc(1, 0, 0), f.ptc(1, 1, 0), f.ptc(0, 1, 0)}),
      f.shape(ShapeKind::Ring, {f.ctx.mul(f.c(0.5), f.r), f.c(1.6), f.c(0.8)}),
      f.shape(ShapeKind::Sector, {f.c(0.3), f.c(1.4), f.c(0.8), f.u, f.c(2.0)}),
      f.shape(ShapeKind::Sector, {f.c(0.3), f.c(1.4), f.c(0.8), f.c(4.5), f.ctx.mul(f.c(0.5), f.u)}),
  };
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const int proved = check_inner(f, shapes[i], 0.05);
    EXPECT_GT(proved, 10) << "shape " << i;
  }
  SymShape un;
  un.kind = ShapeKind::Union;
  un.parts = {shapes[3], shapes[0]};
  EXPECT_GT(check_inner(f, un, 0.05), 10);
}

TEST(CertainlyInside, RejectsPointsOutside) {
  Fixture f;
  solver::Box box = f.ctx.domain();
  for (Interval& i : box) i = Interval::point(0.7);  // theta = phi = tx = u = 0.7, r = 0.7
  const SymShape sphere = f.shape(ShapeKind::Sphere, {f.r});
  const PlacedShape p = place(f.ctx, sphere, {0.7, 0.7, 0.7, 0.7, 0.7});
  const Eigen::Vector3d centre = p.frame.translation();
  EXPECT_TRUE(certainly_inside(f.ctx, {{centre.x(), centre.y(), centre.z()}}, sphere, box, {}));
  EXPECT_FALSE(certainly_inside(f.ctx, {{centre.x() + 0.71, centre.y(), centre.z()}}, sphere, box, {}));
  // The hole of a ring: a point set straddling it is not inside even though every point is.
  const SymShape ring = f.shape(ShapeKind::Ring, {f.c(0.3), f.c(1), f.c(1)});
  const Eigen::Vector3d a = p.frame * Eigen::Vector3d(0.6, 0, 0.5), b = p.frame * Eigen::Vector3d(-0.6, 0, 0.5);
  EXPECT_TRUE(certainly_inside(f.ctx, {{a.x(), a.y(), a.z()}}, ring, box, {}));
  EXPECT_TRUE(certainly_inside(f.ctx, {{b.x(), b.y(), b.z()}}, ring, box, {}));
  EXPECT_FALSE(certainly_inside(f.ctx, {{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}}, ring, box, {}));
  SymShape hull;
  hull.kind = ShapeKind::Hull;
  hull.parts = {sphere};
  EXPECT_FALSE(certainly_inside(f.ctx, {{centre.x(), centre.y(), centre.z()}}, hull, box, {}));
}

// enclosure_inside tests a piece box by box (each vertex box whole, else its corners), but all of a
// piece's corners in one convex part of a union: a bar whose two ends lie in two balls and whose middle
// lies in neither is not inside their union, though each corner is inside one of them.
TEST(EnclosureInside, APieceMustLieInOnePartOfAUnion) {
  solver::Context ctx;
  const TermId u = ctx.var("u", {-0.1, 0.1});
  auto ball = [&](double x) {
    SymShape s;
    s.kind = ShapeKind::Sphere;
    s.frame = world_frame(ctx);
    s.frame.t[0] = ctx.constant(x);
    s.scalars = {ctx.constant(0.6)};
    return s;
  };
  SymShape balls;
  balls.kind = ShapeKind::Union;
  balls.parts = {ball(-1), ball(1)};
  auto bar = [&](double lo, double hi) {
    SymShape s;
    s.kind = ShapeKind::BoxCorners;
    s.frame = world_frame(ctx);
    s.frame.t[0] = u;  // moves along x by u
    s.points = {{{ctx.constant(lo), ctx.constant(-0.05), ctx.constant(-0.05)}},
                {{ctx.constant(hi), ctx.constant(0.05), ctx.constant(0.05)}}};
    return s;
  };
  const solver::Box box = ctx.domain();
  std::string error;
  // The bar from x = -1.4 to 1.4, shifted by u: every corner within 0.505 of a centre, the middle 1 away.
  EXPECT_EQ(enclosure_inside(ctx, bar(-1.4, 1.4), balls, box, {}, &error), std::optional<bool>(false)) << error;
  // A bar from 0.7 to 1.35 lies in the right ball at every u (its farthest corner 0.456 from the centre).
  EXPECT_EQ(enclosure_inside(ctx, bar(0.7, 1.35), balls, box, {}, &error), std::optional<bool>(true)) << error;
  // Up to 1.55: at u = 0.1 its end corners lie 0.654 from the centre.
  EXPECT_EQ(enclosure_inside(ctx, bar(0.7, 1.55), balls, box, {}, &error), std::optional<bool>(false)) << error;
}

// pieces_about_ring_axis places a part in the frame after the factors of its frame that turn about z,
// and the ring's centre there: at every state each point keeps its distance from the ring's axis and
// its height above the ring's floor, as in the world (a cylinder on rotz(c) * translate(0, 0, 0.3) *
// roty(b), a ring at (0.3, 0.1, 0)). A rotation the wrong way round, or a centre left unturned, moves
// the points relative to the axis.
TEST(RingAxis, PiecesKeepTheirDistanceFromTheRingsAxis) {
  solver::Context ctx;
  const TermId c = ctx.var("c", {-3, 3}), b = ctx.var("b", {-1.5, 1.5});
  auto k = [&](double v) { return ctx.constant(v); };
  const TermId cc = ctx.cos(c), sc = ctx.sin(c), cb = ctx.cos(b), sb = ctx.sin(b);
  SymShape boom;
  boom.kind = ShapeKind::Cylinder;
  boom.frame.r = {ctx.mul(cc, cb), ctx.neg(sc), ctx.mul(cc, sb),  //
                  ctx.mul(sc, cb), cc,          ctx.mul(sc, sb),  //
                  ctx.neg(sb),     k(0),        cb};
  boom.frame.t = {k(0), k(0), k(0.3)};
  FrameFactor turn, lift, tilt;
  turn.axis = 2;
  turn.angle = c;
  lift.t = {k(0), k(0), k(0.3)};
  tilt.axis = 1;
  tilt.angle = b;
  boom.frame.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{turn, lift, tilt});
  boom.scalars = {k(0.05), k(0.4), k(0)};
  SymShape ring;
  ring.kind = ShapeKind::Ring;
  ring.frame = world_frame(ctx);
  ring.frame.t = {k(0.3), k(0.1), k(0)};
  FrameFactor shift;
  shift.t = ring.frame.t;
  ring.frame.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{shift});
  ring.scalars = {k(0.6), k(0.8), k(0.3)};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uc(-3, 3), ub(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    solver::Box box = ctx.domain();
    box[0] = Interval::point(uc(rng));
    box[1] = Interval::point(ub(rng));
    std::string error;
    const auto world = outer_enclosure(ctx, boom, box, {}, &error);
    const auto world_ring = outer_enclosure(ctx, ring, box, {}, &error);
    const auto about = pieces_about_ring_axis(ctx, boom, ring, box, {});
    ASSERT_TRUE(world && world_ring && about) << error;
    ASSERT_EQ(about->size(), 1u);
    const RingFramePieces& r = (*about)[0];
    ASSERT_EQ(r.part.size(), world->size());
    // The ring's centre there: its pieces are the world ones (the ring frame only translates) moved by
    // centre - (0.3, 0.1, 0); the middles of their bounding boxes tell by how much.
    auto middle = [](const std::vector<ConvexPiece>& pieces) {
      Point3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
      for (const ConvexPiece& piece : pieces) {
        for (const Point3& p : piece.points) {
          for (std::size_t i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
        }
      }
      return Point3{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    };
    const Point3 there_mid = middle(r.ring), here_mid = middle(*world_ring);
    const Point3 centre{0.3 + there_mid[0] - here_mid[0], 0.1 + there_mid[1] - here_mid[1], there_mid[2] - here_mid[2]};
    // P^-1 (0.3, 0.1, 0), P = rotz(c) * translate(0, 0, 0.3), worked out by hand.
    const double cc0 = std::cos(box[0].lo), sc0 = std::sin(box[0].lo);
    EXPECT_NEAR(centre[0], cc0 * 0.3 + sc0 * 0.1, 1e-9);
    EXPECT_NEAR(centre[1], -sc0 * 0.3 + cc0 * 0.1, 1e-9);
    EXPECT_NEAR(centre[2], -0.3, 1e-9);
    // The world enclosure sorts its points; compare the sets of (distance from the axis, height).
    auto measures = [](const std::vector<Point3>& points, const Point3& axis) {
      std::vector<std::pair<double, double>> m;
      for (const Point3& p : points) m.emplace_back(std::hypot(p[0] - axis[0], p[1] - axis[1]), p[2] - axis[2]);
      std::sort(m.begin(), m.end());
      return m;
    };
    const auto there = measures(r.part[0].points, centre);
    const auto here = measures((*world)[0].points, {0.3, 0.1, 0});
    ASSERT_FALSE(there.empty());
    // Same extreme distances and heights (the point sets differ by duplicates only).
    EXPECT_NEAR(there.front().first, here.front().first, 1e-9) << trial;
    EXPECT_NEAR(there.back().first, here.back().first, 1e-9) << trial;
    double there_lo = 1e9, there_hi = -1e9, here_lo = 1e9, here_hi = -1e9;
    for (const auto& [d, z] : there) there_lo = std::min(there_lo, z), there_hi = std::max(there_hi, z);
    for (const auto& [d, z] : here) here_lo = std::min(here_lo, z), here_hi = std::max(here_hi, z);
    EXPECT_NEAR(there_lo, here_lo, 1e-9) << trial;
    EXPECT_NEAR(there_hi, here_hi, 1e-9) << trial;
  }
}

// shape_bounds holds every point of a cylinder at every state of random boxes (the frame rotz(theta) *
// rotx(phi) of the fixture), and is no larger than outer_bounds, whose circumscribed polygon's corners
// stick out; on degenerate boxes it is the cylinder's own bounding box up to rounding.
// The circumscribed polygon of a cylinder has double vertices (enclosure.cpp): the circle still lies in
// it where it touches the edges (the angles pi (2k + 1) / n), for radii from tiny to large, checked by
// the exact separation test; and its vertices are no farther than 1e-11 beyond the exact ones.
TEST(Enclosure, TheRoundedPolygonHoldsTheCircleWhereItTouches) {
  for (const double radius : {1e-9, 0.04, 0.13, 0.3050000000000001, 1.0, 7.25, 1e6}) {
    solver::Context ctx;
    SymShape s;
    s.kind = ShapeKind::Cylinder;
    s.frame = world_frame(ctx);
    s.scalars = {ctx.constant(radius), ctx.constant(1.0), ctx.constant(0.0)};
    std::string error;
    const auto pieces = outer_enclosure(ctx, s, ctx.domain(), EnclosureOptions{}, &error);
    ASSERT_TRUE(pieces && pieces->size() == 1) << error;
    const int n = EnclosureOptions{}.circle_segments;
    for (int k = 0; k < 4 * n; ++k) {
      const double a = M_PI * k / (2.0 * n);  // every tangent point and vertex direction, and between
      const Point3 p{radius * std::cos(a), radius * std::sin(a), 0.5};
      EXPECT_NE(separate((*pieces)[0].points, {p}, 0).verdict, Separation::Disjoint) << radius << " at " << a;
    }
    for (const Point3& v : (*pieces)[0].points) {
      EXPECT_LE(std::hypot(v[0], v[1]), radius / std::cos(M_PI / n) * (1 + 1e-11));
    }
  }
}

TEST(ShapeBounds, HoldTheCylinderAndAreNoLargerThanItsEnclosure) {
  Fixture f;
  const SymShape s = f.shape(ShapeKind::Cylinder, {f.r, f.ctx.add(f.c(1), f.u), f.c(0.05)});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  int sampled = 0;
  for (int b = 0; b < 60; ++b) {
    const solver::Box box = random_box(f.ctx, rng, b % 4 == 0);
    std::string error;
    const auto tight = shape_bounds(f.ctx, s, box, EnclosureOptions{}, &error);
    const auto loose = outer_bounds(f.ctx, s, box, EnclosureOptions{}, &error);
    ASSERT_TRUE(tight && loose) << error;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_GE((*tight)[0][i], (*loose)[0][i] - 1e-12);
      EXPECT_LE((*tight)[1][i], (*loose)[1][i] + 1e-12);
    }
    for (int k = 0; k < 20; ++k) {
      const PlacedShape placed = place(f.ctx, s, random_state(box, rng));
      const double radius = placed.scalars[0] + placed.scalars[2], bottom = -placed.scalars[2];
      const double top = placed.scalars[1] + placed.scalars[2];
      for (int n = 0; n < 40; ++n) {
        // A point of the cylinder: on its rim or axis, at any height.
        const double a = 2 * M_PI * unit(rng), rr = n % 2 == 0 ? radius : radius * unit(rng);
        const Eigen::Vector3d w = placed.frame * Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), bottom + (top - bottom) * unit(rng));
        for (int i = 0; i < 3; ++i) {
          EXPECT_GE(w[i], (*tight)[0][static_cast<std::size_t>(i)] - 1e-9) << "box " << b;
          EXPECT_LE(w[i], (*tight)[1][static_cast<std::size_t>(i)] + 1e-9) << "box " << b;
        }
        ++sampled;
      }
    }
  }
  EXPECT_GT(sampled, 40000);
}

TEST(ShapeVariables, WalksTheDag) {
  Fixture f;
  SymShape s = f.shape(ShapeKind::Sphere, {f.c(1)});
  EXPECT_EQ(shape_variables(f.ctx, s), (std::vector<int>{0, 1, 2}));  // theta, phi, tx via the frame
  s = f.shape(ShapeKind::Cylinder, {f.ctx.add(f.r, f.ctx.sqrt(f.ctx.mul(f.u, f.u))), f.c(1)});
  EXPECT_EQ(shape_variables(f.ctx, s), (std::vector<int>{0, 1, 2, 3, 4}));
  SymShape h;
  h.kind = ShapeKind::Hull;
  h.points = {f.pt(f.u, f.c(0), f.c(1))};
  EXPECT_EQ(shape_variables(f.ctx, h), (std::vector<int>{4}));  // a hull's frame is unused
  SymShape fixed;
  fixed.kind = ShapeKind::Box;
  fixed.frame.r = {f.c(1), f.c(0), f.c(0), f.c(0), f.c(1), f.c(0), f.c(0), f.c(0), f.c(1)};
  fixed.frame.t = {f.c(0), f.c(0), f.c(0)};
  fixed.points = {f.ptc(0, 0, 0), f.pt(f.r, f.c(1), f.c(1))};
  EXPECT_EQ(shape_variables(f.ctx, fixed), (std::vector<int>{3}));
}

}  // namespace
}  // namespace pgcd::geometry

namespace pgcd::geometry {
namespace {

TEST(Enclosure, TimingOfTypicalPieces) {
  Fixture f;
  solver::Box box = f.ctx.domain();
  for (Interval& i : box) i = {i.mid(), i.mid() + 0.01 * (i.hi - i.lo)};
  const SymShape sph = f.shape(ShapeKind::Sphere, {f.r});
  const SymShape cyl = f.shape(ShapeKind::Cylinder, {f.ctx.mul(f.c(0.3), f.r), f.c(1)});
  const auto t0 = std::chrono::steady_clock::now();
  const auto a = outer_enclosure(f.ctx, sph, box, {}, nullptr);
  const auto b = outer_enclosure(f.ctx, cyl, box, {}, nullptr);
  const double enc = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 2;
  ASSERT_TRUE(a && b);
  // Overlapping (same frame origin) and, shifted, disjoint.
  const std::vector<Point3> near = (*b)[0].points;
  std::vector<Point3> far = near;
  for (Point3& p : far) p[0] += 5;
  const std::vector<Point3>* const sets[] = {&near, &far};
  for (const std::vector<Point3>* other : sets) {
    const int reps = 50;
    const auto t1 = std::chrono::steady_clock::now();
    Separation v{};
    for (int i = 0; i < reps; ++i) v = separate((*a)[0].points, *other, 0).verdict;
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t1).count() / reps;
    std::printf("sphere %zu points vs cylinder %zu points: verdict %d, %.1f us per separate (enclosure %.0f us)\n",
                (*a)[0].points.size(), other->size(), static_cast<int>(v), us, enc);
  }
}

}  // namespace
}  // namespace pgcd::geometry
