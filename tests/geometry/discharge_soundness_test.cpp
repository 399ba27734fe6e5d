// Soundness of the footprint discharge at the edges the soundness audit found:
// unbounded domains (no invented bounds, a witness anywhere), touching as a property of the footprints
// (not of their convex pieces), containment in a ring of a shape centred on its axis, and floating-point
// filters at every magnitude. Each test fails on the code before the fix.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "collisions_support.h"
#include "pgcd/checker/check.h"
#include "pgcd/checker/system.h"
#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/separation.h"

namespace pgcd::geometry {
namespace {

using frontend::ShapeKind;
using solver::Interval;
using solver::TermId;

// ---------------------------------------------------------------- the separation filters (item 13)

std::vector<Point3> polygon_prism(double radius, double z0, double z1, int n = 24) {
  std::vector<Point3> r;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    for (const double z : {z0, z1}) r.push_back({radius * std::cos(a), radius * std::sin(a), z});
  }
  return r;
}

std::vector<Point3> cube(double x0, double y0, double z0, double side) {
  std::vector<Point3> r;
  for (int m = 0; m < 8; ++m) {
    r.push_back({x0 + ((m & 1) ? side : 0), y0 + ((m & 2) ? side : 0), z0 + ((m & 4) ? side : 0)});
  }
  return r;
}

std::vector<Point3> scaled(const std::vector<Point3>& s, double f) {
  std::vector<Point3> r;
  for (const Point3& p : s) r.push_back({p[0] * f, p[1] * f, p[2] * f});
  return r;
}

// A unit box at the origin inside a prism of huge radius: they overlap at every radius. Before the fix a
// radius of 1e80 gave "separated" (facet normals of ~1e160 whose squared norm overflowed allowed any
// overlap as slack) while 1e75 was overlapping.
TEST(SeparationMagnitude, HugePrismAroundABoxOverlaps) {
  const auto box = cube(-0.5, -0.5, -0.5, 1);
  for (const double r : {1e10, 1e75, 1e80, 1e100, 1e150, 1e155, 1e200, 1e300, 1.7e308}) {
    const auto prism = polygon_prism(r, -1, 1);
    EXPECT_EQ(separate(box, prism, 0).verdict, Separation::Overlapping) << r;
    EXPECT_EQ(separate(box, prism, 1e-9).verdict, Separation::Overlapping) << r;
    EXPECT_FALSE(separated(box, prism, 1e-9)) << r;
    EXPECT_FALSE(separated(prism, box, 1e-9)) << r;
  }
}

// The same configurations scaled by powers of two from 2^-1070 to 2^1020 (exact scalings): overlapping
// ones are never separated, and clearly disjoint ones are found disjoint where the scale leaves room.
TEST(SeparationMagnitude, ScaledConfigurationsKeepTheirVerdict) {
  const auto a = cube(0, 0, 0, 1);
  const auto overlapping = cube(0.5, 0.25, 0.125, 1);
  const auto far = cube(3, 0, 0, 1);
  for (int e = -1070; e <= 1020; e += 30) {
    const double f = std::ldexp(1.0, e);
    EXPECT_FALSE(separated(scaled(a, f), scaled(overlapping, f), 1e-9 * f)) << e;  // the slack is a length
    EXPECT_EQ(separate(scaled(a, f), scaled(overlapping, f), 0).verdict, Separation::Overlapping) << e;
    const auto prism = scaled(polygon_prism(1, -1, 1), f);
    EXPECT_FALSE(separated(scaled(cube(-0.5, -0.5, -0.5, 1), f), prism, 1e-9 * f)) << e;
    if (e > -1000 && e < 1000) {
      EXPECT_EQ(separate(scaled(a, f), scaled(far, f), 0).verdict, Separation::Disjoint) << e;
    }
  }
}

// Non-finite coordinates are never separated (nothing sound can be said about them).
TEST(SeparationMagnitude, NonFiniteIsNeverSeparated) {
  const double inf = std::numeric_limits<double>::infinity();
  auto a = cube(0, 0, 0, 1);
  a[3] = {inf, 0, 0};
  EXPECT_FALSE(separated(a, cube(5, 5, 5, 1), 1e-9));
  EXPECT_EQ(separate(a, cube(5, 5, 5, 1), 0).verdict, Separation::Overlapping);
}

// ---------------------------------------------------------------- ring containment (item 12)

struct Terms {
  solver::Context ctx;
  TermId s = ctx.var("s", {0, 1});
  TermId c(double v) { return ctx.constant(v); }
  SymFrame at(double x, double y, double z) {
    SymFrame f;
    f.r = {c(1), c(0), c(0), c(0), c(1), c(0), c(0), c(0), c(1)};
    f.t = {c(x), c(y), c(z)};
    return f;
  }
};

// A box centred on the ring's axis spans the hole: it is not inside the ring. The centroid of its
// vertices is (0, 0) in the ring's frame, a direction along which every dot product was 0 >= 0.
TEST(RingContainment, ABoxOnTheAxisSpanningTheHoleIsNotInside) {
  Terms t;
  SymShape ring;
  ring.kind = ShapeKind::Ring;
  ring.frame = t.at(0, 0, 0.75);
  ring.scalars = {t.c(0.2), t.c(1.0), t.c(0.5)};
  SymShape box;
  box.kind = ShapeKind::Box;
  box.frame = t.at(0, 0, 0.75);
  box.points = {SymPoint{{t.c(0), t.c(0), t.c(0.25)}}, SymPoint{{t.c(0.5), t.c(0.5), t.c(0.1)}}};
  const solver::Box states{Interval::point(0.5)};
  std::string error;
  const auto in = enclosure_inside(t.ctx, box, ring, states, EnclosureOptions{}, &error);
  ASSERT_TRUE(in) << error;
  EXPECT_FALSE(*in);
  // Its corners one by one are no better.
  std::vector<Point3> corners;
  for (int m = 0; m < 8; ++m) corners.push_back({(m & 1) ? 0.5 : -0.5, (m & 2) ? 0.5 : -0.5, 0.75 + ((m & 4) ? 0.35 : 0.15)});
  EXPECT_FALSE(certainly_inside(t.ctx, corners, ring, states, EnclosureOptions{}));
  // A box beside the hole is inside (the test is not merely refusing).
  SymShape beside = box;
  beside.points = {SymPoint{{t.c(0.6), t.c(0), t.c(0.25)}}, SymPoint{{t.c(0.1), t.c(0.1), t.c(0.1)}}};
  const auto ok = enclosure_inside(t.ctx, beside, ring, states, EnclosureOptions{}, &error);
  ASSERT_TRUE(ok) << error;
  EXPECT_TRUE(*ok);
}

// Points at infinity are inside nothing.
TEST(RingContainment, PointsAtInfinityAreNotInside) {
  Terms t;
  SymShape box;
  box.kind = ShapeKind::Box;
  box.frame = t.at(0, 0, 0);
  box.points = {SymPoint{{t.c(0), t.c(0), t.c(0)}}, SymPoint{{t.c(1e300), t.c(1e300), t.c(1e300)}}};
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(certainly_inside(t.ctx, {{inf, 0, 0}}, box, {Interval::point(0.5)}, EnclosureOptions{}));
}

// ---------------------------------------------------------------- models end to end (items 7, 9, 12)

std::filesystem::path write_model(const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-soundness-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << text;
  return dir;
}

std::shared_ptr<testing::CollisionRun> run_model(const std::string& name, const std::string& text) {
  const auto dir = write_model(name, text);
  auto run = testing::run_collisions((dir / "model.pgcdm").string());
  std::filesystem::remove_all(dir);
  return run;
}

// The verdicts of the VCs whose id contains `part`.
std::vector<VcVerdict> verdicts(const CollisionReport& r, const std::string& part) {
  std::vector<VcVerdict> v;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id.find(part) != std::string::npos) v.push_back(r.results[i].verdict);
  }
  return v;
}

std::string listing(const CollisionReport& r) {
  std::string s;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    s += std::string(to_string(r.results[i].verdict)) + "  " + r.set.vcs[i].id + "  " + r.results[i].how + "\n";
  }
  return s;
}

// Item 7: a state without a range is unbounded. The slider may end its motion anywhere; the wall at
// x = 2e6 was out of the old cap of 1e6, and the collision there was "proved" impossible.
TEST(NoInventedBounds, ACollisionBeyondTheOldStateCapIsRefuted) {
  const auto run = run_model("far-state", R"(
type Slider {
  state x;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0), vector(0.5, 0.5, 0.5));
  motion Go() { modifies x; }
  motion Stay() { modifies; }
}
process P : Slider on world program {
  P0: m_Go;
  P1: m_Stay;
}
obstacle wall on world = box(world * translate(2000000, 0, 0), point(0, 0, 0), vector(1, 1, 1));
initial P { x = 0; }
annotate P { P0: x == 0; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  const auto post = verdicts(r, "c1/post-collision/P/wall");
  ASSERT_EQ(post.size(), 1u) << listing(r);
  EXPECT_EQ(post[0], VcVerdict::Refuted) << listing(r);
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id == "c1/post-collision/P/wall") {
      ASSERT_TRUE(r.results[i].witness && r.results[i].witness->point) << listing(r);
      EXPECT_GT((*r.results[i].witness->point)[0], 1.9e6);
    }
  }
  // The pre of Go is at x = 0: no collision there (the broad phase proves it: no VC).
  EXPECT_TRUE(verdicts(r, "c1/pre-collision/P/wall").empty()) << listing(r);
  EXPECT_TRUE(testing::apart_by_broad_phase(r, "c1/pre-collision/P/wall")) << listing(r);
}

// Item 7: the footprint point has no fixed domain either. A round wall at (2000, 2000), outside the old
// point cap of 1e3 (where the point's empty domain was pinned to a corner outside the circle).
TEST(NoInventedBounds, ACollisionBeyondTheOldPointCapIsRefuted) {
  const auto run = run_model("far-point", R"(
type Slider {
  state x between -10000 and 10000;
  state y between -10000 and 10000;
  footprint own = box(root * translate(x, y, 0), point(0, 0, 0), vector(0.5, 0.5, 0.5));
  motion Go() { modifies x, y; }
  motion Stay() { modifies; }
}
process P : Slider on world program {
  P0: m_Go;
  P1: m_Stay;
}
obstacle wall on world = cylinder(world * translate(2000, 2000, 0), 1, 1);
initial P { x = 0; y = 0; }
annotate P { P0: x == 0 && y == 0; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdicts(r, "c1/post-collision/P/wall"), std::vector<VcVerdict>{VcVerdict::Refuted}) << listing(r);
  EXPECT_TRUE(verdicts(r, "c1/pre-collision/P/wall").empty()) << listing(r);
  EXPECT_TRUE(testing::apart_by_broad_phase(r, "c1/pre-collision/P/wall")) << listing(r);
}

// ---------------------------------------------------------------- touching (item 9)

// As testing::run_collisions, with eps = 0.01.
std::shared_ptr<testing::CollisionRun> run_model_eps(const std::string& name, const std::string& text, double eps) {
  const auto dir = write_model(name, text);
  auto run = std::make_shared<testing::CollisionRun>();
  run->checked = frontend::testing::load_and_check((dir / "model.pgcdm").string());
  std::filesystem::remove_all(dir);
  if (!run->checked->info) {
    ADD_FAILURE() << frontend::testing::all_diagnostics(run->checked->diags);
    return run;
  }
  const checker::SystemSpec system = checker::system_of_model(*run->checked->model, *run->checked->info);
  frontend::Diagnostics diags;
  run->communication = checker::check_communication(system, checker::CheckOptions{}, diags);
  EXPECT_EQ(run->communication.verdict, checker::Verdict::Ok);
  if (run->communication.verdict != checker::Verdict::Ok) return run;
  DischargeOptions options;
  options.eps = eps;
  run->report = check_collisions(*run->checked->info, run->communication, options);
  return run;
}

// Two fixed bodies B and Q that may touch, with the footprints given.
std::string touching_model(const std::string& block, const std::string& plate) {
  return R"(
type Block {
  state s between 0 and 1;
  footprint own = )" + block + R"(;
  motion Stay() { modifies; }
}
type Plate {
  state s between 0 and 1;
  footprint own = )" + plate + R"(;
  motion Stay() { modifies; }
}
process B : Block on world program { B0: m_Stay; }
process Q : Plate on world program { Q0: m_Stay; }
touching B, Q;
initial B { s = 0; }
initial Q { s = 0; }
)";
}

// Three slices of width 0.009 (< eps = 0.01) on each side, aligned: every pair of pieces overlaps by at
// most 0.009 across a plane, yet the two footprints share a slab 0.027 thick, whose middle lies 0.0135
// (> eps) deep in both. Per-piece slack called that touching (proved); it is not.
TEST(TouchingFootprints, SlicedFootprintsSharingAThickSlabAreNotProved) {
  const std::string slices_a =
      "union(box_corners(root, point(0.4865, 0, 0), point(0.4955, 1, 1)), box_corners(root, point(0.4955, 0, 0), "
      "point(0.5045, 1, 1)), box_corners(root, point(0.5045, 0, 0), point(0.5135, 1, 1)))";
  const std::string slices_b =
      "union(box_corners(root, point(0.4865, 0.2, 0.2), point(0.4955, 0.8, 0.8)), box_corners(root, point(0.4955, 0.2, "
      "0.2), point(0.5045, 0.8, 0.8)), box_corners(root, point(0.5045, 0.2, 0.2), point(0.5135, 0.8, 0.8)))";
  const auto run = run_model_eps("sliced", touching_model(slices_a, slices_b), 0.01);
  ASSERT_TRUE(run->report);
  const auto v = verdicts(*run->report, "inv-collision/B/Q");
  ASSERT_EQ(v.size(), 1u) << listing(*run->report);
  EXPECT_NE(v[0], VcVerdict::Proved) << listing(*run->report);
}

// A block written as two halves or as one box: a plate 0.03 thick inside it collides (its middle lies
// 0.015 > eps deep in both): refuted for the single box; for the halves, where the plate's middle is on
// the halves' common face, no cube around a point lies in one piece of each, so it is at least not
// proved. A plate standing on it, or sunk into it by less than 2 eps, touches: proved for both.
TEST(TouchingFootprints, AUnionOfHalvesAgreesWithTheSingleBox) {
  const std::string halves =
      "union(box_corners(root, point(0, 0, 0), point(1, 1, 0.5)), box_corners(root, point(0, 0, 0.5), point(1, 1, 1)))";
  const std::string single = "box_corners(root, point(0, 0, 0), point(1, 1, 1))";
  const std::string inside = "box_corners(root, point(0.2, 0.2, 0.485), point(0.8, 0.8, 0.515))";
  const std::string on_top = "box_corners(root, point(0.2, 0.2, 1), point(0.8, 0.8, 1.2))";
  // Sunk into the top by 0.015 (< 2 eps): the overlap is a slab 0.015 thick, no point deeper than 0.0075.
  const std::string sunk = "box_corners(root, point(0.2, 0.2, 0.985), point(0.8, 0.8, 1.2))";
  for (const std::string* b : {&halves, &single}) {
    const std::string& block = *b;
    const auto in = run_model_eps("inside", touching_model(block, inside), 0.01);
    ASSERT_TRUE(in->report);
    const auto v = verdicts(*in->report, "inv-collision/B/Q");
    ASSERT_EQ(v.size(), 1u);
    if (b == &single) {
      EXPECT_EQ(v[0], VcVerdict::Refuted) << listing(*in->report);
    } else {
      EXPECT_NE(v[0], VcVerdict::Proved) << listing(*in->report);
    }
    const auto top = run_model_eps("on-top", touching_model(block, on_top), 0.01);
    ASSERT_TRUE(top->report);
    EXPECT_EQ(verdicts(*top->report, "inv-collision/B/Q"), std::vector<VcVerdict>{VcVerdict::Proved}) << listing(*top->report);
    const auto s = run_model_eps("sunk", touching_model(block, sunk), 0.01);
    ASSERT_TRUE(s->report);
    EXPECT_EQ(verdicts(*s->report, "inv-collision/B/Q"), std::vector<VcVerdict>{VcVerdict::Proved}) << listing(*s->report);
  }
}

// The witness of a touching pair is a point deeper than eps in both: a plate exactly 2 eps thick (its
// middle exactly eps deep) is not refuted, although the six axis neighbours at eps of its middle lie in
// both footprints.
TEST(TouchingFootprints, APlateExactlyTwoEpsThickIsNotRefuted) {
  const double eps = 0x1p-7;  // 0.0078125, exact
  const std::string block = "box_corners(root, point(0, 0, 0), point(1, 1, 1))";
  const std::string plate = "box_corners(root, point(0.25, 0.25, 0.4921875), point(0.75, 0.75, 0.5078125))";
  const auto run = run_model_eps("exact-plate", touching_model(block, plate), eps);
  ASSERT_TRUE(run->report);
  const auto v = verdicts(*run->report, "inv-collision/B/Q");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0], VcVerdict::Refuted) << listing(*run->report);
}

}  // namespace
}  // namespace pgcd::geometry
