// Overlap and containment of placed shapes (runtime/src/concrete_shapes.h). The shapes are obstacles of a
// small model placed by the numeric evaluator, as the monitor places footprints. Each case sits close to
// the decision's boundary, where an approximate test (bounding boxes, circumscribed polytopes, pairs of
// pieces judged one by one) gives the other answer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "concrete_shapes.h"
#include "pgcd/cli/run_simulator.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_loader.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/hull_membership.h"

namespace pgcd::runtime {
namespace {

using geometry::PlacedShape;

constexpr double kSlack = 1e-9;

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const char* name(Overlap v) {
  switch (v) {
    case Overlap::Disjoint: return "Disjoint";
    case Overlap::Touching: return "Touching";
    case Overlap::Overlapping: return "Overlapping";
    case Overlap::Unknown: return "Unknown";
  }
  return "?";
}

const char* name(Containment v) {
  switch (v) {
    case Containment::Inside: return "Inside";
    case Containment::NotInside: return "NotInside";
    case Containment::Unknown: return "Unknown";
  }
  return "?";
}

// The obstacles of a model text (`obstacle NAME = SHAPE;` lines), placed at the world.
class Shapes {
 public:
  explicit Shapes(const std::string& text) {
    model_ = frontend::load_model_source(frontend::make_source_file("shapes.pgcdm", text), diags_);
    if (model_) info_ = frontend::check_model(*model_, diags_);
    if (!info_) {
      std::string all;
      for (const frontend::Diagnostic& d : diags_.all()) all += frontend::format_diagnostic(d);
      ADD_FAILURE() << "model does not check:\n" << text << "\n" << all;
    }
  }

  PlacedShape operator[](const std::string& obstacle) {
    if (!info_) return {};
    geometry::ModelEvaluator ev(*info_, {});
    for (const frontend::ObstacleDecl* o : info_->obstacles) {
      if (o->name.text != obstacle) continue;
      frontend::Diagnostic err;
      const auto v = ev.evaluate(*o->shape, "", &err);
      if (v && std::holds_alternative<PlacedShape>(*v)) return std::get<PlacedShape>(*v);
      ADD_FAILURE() << "obstacle " << obstacle << " does not evaluate: " << err.message;
      return {};
    }
    ADD_FAILURE() << "no obstacle " << obstacle;
    return {};
  }

 private:
  frontend::Diagnostics diags_;
  std::optional<frontend::Model> model_;
  std::optional<frontend::ModelInfo> info_;
};

// Overlap of the first two obstacles `a` and `b` of the text, both ways round (the verdict is symmetric).
Overlap overlap_of(const std::string& text, double slack = kSlack) {
  Shapes s(text);
  const PlacedShape a = s["a"], b = s["b"];
  const OverlapResult ab = overlap(a, b, slack), ba = overlap(b, a, slack);
  EXPECT_EQ(name(ab.verdict), std::string(name(ba.verdict))) << text << "\n" << ab.why << "\n" << ba.why;
  EXPECT_FALSE(ab.why.empty());
  ::testing::Test::RecordProperty("overlap", std::string(name(ab.verdict)) + ": " + ab.why);
  return ab.verdict;
}

Containment contained_of(const std::string& text, double slack = kSlack) {
  Shapes s(text);
  const ContainmentResult r = contained(s["in"], s["out"], slack);
  EXPECT_FALSE(r.why.empty()) << name(r.verdict);
  ::testing::Test::RecordProperty("containment", std::string(name(r.verdict)) + ": " + r.why);
  return r.verdict;
}

const std::string kUnitBox = "obstacle a = box(world, point(0, 0, 0), vector(1, 1, 1));\n";

std::string box_at(const std::string& obstacle, double x, double y, double z, const std::string& rot = "") {
  return "obstacle " + obstacle + " = box(world * translate(" + fmt(x) + ", " + fmt(y) + ", " + fmt(z) + ")" + rot +
         ", point(0, 0, 0), vector(1, 1, 1));\n";
}

TEST(ConcreteShapes, BoxesApartTouchingOverlapping) {
  EXPECT_EQ(Overlap::Disjoint, overlap_of(kUnitBox + box_at("b", 2.001, 0, 0)));
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + box_at("b", 2, 0.5, 0)));     // face on face
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + box_at("b", 2, 2, 2)));       // corner on corner
  EXPECT_EQ(Overlap::Overlapping, overlap_of(kUnitBox + box_at("b", 1.999, 0, 0)));
  // An overlap of 1e-3 is touching within a slack of 2e-3, not within 1e-9.
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + box_at("b", 1.999, 0, 0), 2e-3));
}

TEST(ConcreteShapes, RotatedBoxes) {
  // b turned by 45 degrees on the diagonal of a: its face towards a's corner (1, 1) is at distance 1 from
  // its centre (c, c), so they are apart iff c > 1 + 1/sqrt(2) = 1.7071; the axis-aligned boxes around b
  // overlap a in both cases.
  const std::string rot = " * rotz(pi / 4)";
  EXPECT_EQ(Overlap::Disjoint, overlap_of(kUnitBox + box_at("b", 1.71, 1.71, 0, rot)));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(kUnitBox + box_at("b", 1.70, 1.70, 0, rot)));
  // A cube on its corner: b turned so that a body diagonal is vertical, above a's top face. Its lowest
  // vertex is sqrt(3) below its centre.
  const std::string tilt = " * rotx(atan2(sqrt(2), 1)) * rotz(pi / 4)";
  const double s3 = std::sqrt(3.0);
  EXPECT_EQ(Overlap::Disjoint, overlap_of(kUnitBox + box_at("b", 0, 0, 1 + s3 + 1e-6, tilt)));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(kUnitBox + box_at("b", 0, 0, 1 + s3 - 1e-6, tilt)));
}

TEST(ConcreteShapes, SphereNearBoxCorner) {
  // The sphere's centre on the diagonal beyond a's corner (1, 1, 1), at distance t from it: apart iff t > r.
  // Every bounding box or circumscribed polytope of the sphere overlaps the box at t = r + 1e-6.
  auto sphere = [](double t) {
    const double k = 1 + t / std::sqrt(3.0);
    return "obstacle b = sphere(world * translate(" + fmt(k) + ", " + fmt(k) + ", " + fmt(k) + "), 0.5);\n";
  };
  EXPECT_EQ(Overlap::Disjoint, overlap_of(kUnitBox + sphere(0.5 + 1e-6)));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(kUnitBox + sphere(0.5 - 1e-6)));
  // On a face: distance exactly the radius.
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + "obstacle b = sphere(world * translate(1.5, 0.3, 0.2), 0.5);\n"));
  // Sphere and sphere, capsule and capsule.
  EXPECT_EQ(Overlap::Disjoint, overlap_of("obstacle a = sphere(world, 1);\n"
                                          "obstacle b = sphere(world * translate(1.2, 1.6, 0), 1 - 1e-6);\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of("obstacle a = sphere(world, 1);\n"
                                             "obstacle b = sphere(world * translate(1.2, 1.6, 0), 1 + 1e-6);\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of("obstacle a = capsule(world * translate(0, 0, -1), 0.1, 2);\n"
                                             "obstacle b = capsule(world * roty(pi / 2) * translate(0, 0.15, -1), 0.1, 2);\n"));
  EXPECT_EQ(Overlap::Disjoint, overlap_of("obstacle a = capsule(world * translate(0, 0, -1), 0.1, 2);\n"
                                          "obstacle b = capsule(world * roty(pi / 2) * translate(0, 0.2001, -1), 0.1, 2);\n"));
}

TEST(ConcreteShapes, CurvedShapesThroughPolytopes) {
  // A cylinder standing on a box touches it; lifted by 1e-6 it is apart; sunk by 1e-3 it overlaps.
  auto cyl = [](double z) { return "obstacle b = cylinder(world * translate(0.2, 0.1, " + fmt(z) + "), 0.5, 1);\n"; };
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + cyl(1)));
  EXPECT_EQ(Overlap::Disjoint, overlap_of(kUnitBox + cyl(1 + 1e-6)));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(kUnitBox + cyl(1 - 1e-3)));
  // Two cylinders side by side, 1e-7 apart at their round sides at 10 degrees: no exact test, and the
  // polytopes cannot tell; never guessed Disjoint.
  const double d = 1 + 1e-7, a = 10 * std::acos(-1.0) / 180;
  const Overlap side = overlap_of("obstacle a = cylinder(world, 0.5, 1);\n"
                                  "obstacle b = cylinder(world * translate(" + fmt(d * std::cos(a)) + ", " +
                                  fmt(d * std::sin(a)) + ", 0), 0.5, 1);\n");
  EXPECT_EQ(Overlap::Unknown, side);
  // Far apart and deep inside are decided.
  EXPECT_EQ(Overlap::Disjoint, overlap_of("obstacle a = cylinder(world, 0.5, 1);\n"
                                          "obstacle b = cylinder(world * translate(0.8, 0.8, 0), 0.5, 1);\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of("obstacle a = cylinder(world, 0.5, 1);\n"
                                             "obstacle b = cylinder(world * translate(0.5, 0.5, 0.5), 0.5, 1);\n"));
  // A box in the hole of a ring is apart from it (the ring's hull is not), one across its wall overlaps.
  const std::string ring = "obstacle a = ring(world, 1, 1.5, 0.2);\n";
  EXPECT_EQ(Overlap::Disjoint, overlap_of(ring + "obstacle b = box(world, point(0, 0, 0.1), vector(0.6, 0.6, 0.5));\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(ring + "obstacle b = box(world, point(1.25, 0, 0.1), vector(0.1, 0.1, 0.05));\n"));
}

TEST(ConcreteShapes, OtherPolytopesAndHulls) {
  // hexprism: distance d2 = 0.25 at normal angle 0, d1 = 0.15 at 60 degrees; a box against each face.
  const std::string hex = "obstacle a = hexprism(world, 0.15, 0.25, 0.1);\n";
  EXPECT_EQ(Overlap::Touching, overlap_of(hex + "obstacle b = box(world, point(0.35, 0, 0.05), vector(0.1, 0.01, 0.01));\n"));
  EXPECT_EQ(Overlap::Disjoint, overlap_of(hex + "obstacle b = box(world, point(0.35 + 1e-6, 0, 0.05), vector(0.1, 0.01, 0.01));\n"));
  EXPECT_EQ(Overlap::Overlapping,
            overlap_of(hex + "obstacle b = box(world * rotz(pi / 3), point(0.25 - 1e-3, 0, 0.05), vector(0.1, 0.01, 0.01));\n"));
  EXPECT_EQ(Overlap::Disjoint,
            overlap_of(hex + "obstacle b = box(world * rotz(pi / 3), point(0.25 + 1e-6, 0, 0.05), vector(0.1, 0.01, 0.01));\n"));
  // prism: a triangle; the box beyond its hypotenuse x + y = 1 is apart although its bounding box is not.
  const std::string tri = "obstacle a = prism(world, 1, point(0, 0, 0), point(1, 0, 0), point(0, 1, 0));\n";
  EXPECT_EQ(Overlap::Disjoint, overlap_of(tri + "obstacle b = box(world, point(0.6, 0.6, 0.5), vector(0.09, 0.09, 0.1));\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(tri + "obstacle b = box(world, point(0.6, 0.6, 0.5), vector(0.11, 0.11, 0.1));\n"));
  // A swept box (hull of two poses) against a box between the poses, and a swept sphere.
  const std::string swept =
      "obstacle a = hull(box(world, point(0, 0, 0), vector(0.1, 0.1, 0.1)), box(world * translate(2, 2, 0), point(0, 0, 0), vector(0.1, 0.1, 0.1)));\n";
  EXPECT_EQ(Overlap::Overlapping, overlap_of(swept + "obstacle b = box(world, point(1, 1, 0), vector(0.05, 0.05, 0.05));\n"));
  EXPECT_EQ(Overlap::Disjoint, overlap_of(swept + "obstacle b = box(world, point(1.2, 0.8, 0), vector(0.05, 0.05, 0.05));\n"));
  const std::string pill = "obstacle a = hull(sphere(world, 0.5), sphere(world * translate(2, 0, 0), 0.5));\n";
  EXPECT_EQ(Overlap::Overlapping, overlap_of(pill + "obstacle b = box(world, point(1, 0.5, 0), vector(0.1, 0.1, 0.1));\n"));
  EXPECT_EQ(Overlap::Disjoint, overlap_of(pill + "obstacle b = box(world, point(1, 0.7, 0), vector(0.1, 0.1, 0.1));\n"));
  // A halfsphere resting on a box with its flat side; a sector's gap.
  EXPECT_EQ(Overlap::Touching, overlap_of(kUnitBox + "obstacle b = halfsphere(world * translate(0, 0, 1), 0.5);\n"));
  const std::string sector = "obstacle a = sector(world, 0.5, 1, 0.2, 0, pi / 2);\n";
  EXPECT_EQ(Overlap::Disjoint, overlap_of(sector + "obstacle b = box(world, point(-0.75, 0, 0.1), vector(0.1, 0.1, 0.1));\n"));
  EXPECT_EQ(Overlap::Overlapping, overlap_of(sector + "obstacle b = box(world, point(0.5, 0.5, 0.1), vector(0.1, 0.1, 0.05));\n"));
}

TEST(ConcreteShapes, PlateInsideBlockOfTwoHalves) {
  // The block z in [-1, 1] written as two halves meeting at z = 0; a plate 0.015 thick lies across the
  // seam. Each half overlaps the plate by 0.0075, within the slack 0.01: touching pair by pair. The
  // footprints themselves share the whole plate, 0.015 thick: overlapping.
  const double slack = 0.01;
  Shapes s("obstacle a = box(world, point(0, 0, 0), vector(0.5, 0.5, 0.0075));\n"
           "obstacle b = union(box(world, point(0, 0, -0.5), vector(1, 1, 0.5)), box(world, point(0, 0, 0.5), vector(1, 1, 0.5)));\n"
           "obstacle lower = box(world, point(0, 0, -0.5), vector(1, 1, 0.5));\n"
           "obstacle upper = box(world, point(0, 0, 0.5), vector(1, 1, 0.5));\n"
           "obstacle table = union(box(world, point(-1, 0, -0.5), vector(1, 1, 0.5)), box(world, point(1, 0, -0.5), vector(1, 1, 0.5)));\n"
           "obstacle cup = box(world, point(0, 0, 0.2), vector(0.3, 0.3, 0.2));\n");
  const PlacedShape plate = s["a"], block = s["b"];
  EXPECT_EQ(Overlap::Touching, overlap(plate, s["lower"], slack).verdict);
  EXPECT_EQ(Overlap::Touching, overlap(plate, s["upper"], slack).verdict);
  const OverlapResult r = overlap(plate, block, slack);
  EXPECT_EQ(Overlap::Overlapping, r.verdict) << r.why;
  EXPECT_EQ(Overlap::Overlapping, overlap(block, plate, slack).verdict);
  // A cup standing on a table of two halves across their seam: one plane (the table top) holds for both.
  const OverlapResult cup = overlap(s["cup"], s["table"], kSlack);
  EXPECT_EQ(Overlap::Touching, cup.verdict) << cup.why;
}

TEST(ConcreteShapes, Containment) {
  const std::string out = "obstacle out = box(world * rotz(0.3), point(0, 0, 0), vector(1, 1, 1));\n";
  EXPECT_EQ(Containment::Inside,
            contained_of(out + "obstacle in = box(world * rotz(0.3), point(0.5, 0, 0), vector(0.5, 1, 1));\n"));
  EXPECT_EQ(Containment::NotInside,
            contained_of(out + "obstacle in = box(world * rotz(0.3), point(0.5, 0, 0), vector(0.501, 1, 1));\n"));
  // Not turned with it: the corners of the inner box leave the turned one.
  EXPECT_EQ(Containment::NotInside, contained_of(out + "obstacle in = box(world, point(0, 0, 0), vector(0.9, 0.9, 0.9));\n"));
  // A sphere in a box: inside up to radius 1, out beyond (the box's circumscribed polytopes would not do).
  const std::string box = "obstacle out = box(world, point(0, 0, 0), vector(1, 1, 1));\n";
  EXPECT_EQ(Containment::Inside, contained_of(box + "obstacle in = sphere(world * translate(0.2, 0, 0), 0.8);\n"));
  EXPECT_EQ(Containment::NotInside, contained_of(box + "obstacle in = sphere(world * translate(0.2, 0, 0), 0.8 + 1e-6);\n"));
  // A box inside a cylinder; its corners leave a thinner one.
  EXPECT_EQ(Containment::Inside, contained_of("obstacle out = cylinder(world, 1, 2);\n"
                                              "obstacle in = box(world, point(0, 0, 1), vector(0.7, 0.7, 1));\n"));
  EXPECT_EQ(Containment::NotInside, contained_of("obstacle out = cylinder(world, 0.98, 2);\n"
                                                 "obstacle in = box(world, point(0, 0, 1), vector(0.7, 0.7, 1));\n"));
  // A union as the outer shape: inside one part is enough; across the seam of two parts there is no
  // sufficient condition (and no point outside): Unknown, not Inside, not NotInside.
  const std::string halves =
      "obstacle out = union(box(world, point(-1, 0, 0), vector(1, 1, 1)), box(world, point(1, 0, 0), vector(1, 1, 1)));\n";
  EXPECT_EQ(Containment::Inside, contained_of(halves + "obstacle in = box(world, point(1, 0, 0), vector(0.5, 0.5, 0.5));\n"));
  EXPECT_EQ(Containment::Unknown, contained_of(halves + "obstacle in = box(world, point(0, 0, 0), vector(0.5, 0.5, 0.5));\n"));
  EXPECT_EQ(Containment::NotInside,
            contained_of(halves + "obstacle in = box(world, point(0, 0, 0.5), vector(0.5, 0.5, 0.5001));\n"));
  // Within the slack: sticking out by 1e-10 is inside with slack 1e-9, not with slack 0 (then it is out).
  const std::string tight = box + "obstacle in = box(world, point(0, 0, 0), vector(1 + 1e-10, 1, 1));\n";
  EXPECT_EQ(Containment::Inside, contained_of(tight, 1e-9));
  EXPECT_EQ(Containment::NotInside, contained_of(tight, 0));
}

// Containment in a hull with curved parts, the swept form of a motion footprint (hull(S at the start,
// S at the end), docs/model-language.md §4): the monitor's point queries on such a hull go through its
// parts' support functions (hull_membership.h). Through the hull's inscribed polytopes alone, as before,
// every Inside case but the one in the middle of the cylinders' hull was Unknown: a cylinder's
// circumscribed 32-gon lies 0.48% of its radius outside it, the hull's inscribed 32-gons 0.48% inside,
// and a ball's 26 inscribed points far inside.
TEST(ConcreteShapes, ContainmentInAHullWithCurvedParts) {
  const std::string cylinders =
      "obstacle out = hull(cylinder(world, 0.1, 0.2, 0.0007), cylinder(world * translate(2, 0, 0), 0.1, 0.2, 0.0007));\n";
  EXPECT_EQ(Containment::Inside, contained_of(cylinders + "obstacle in = cylinder(world, 0.1, 0.2);\n"));
  EXPECT_EQ(Containment::Inside, contained_of(cylinders + "obstacle in = cylinder(world * translate(2, 0, 0), 0.1, 0.2);\n"));
  EXPECT_EQ(Containment::Inside, contained_of(cylinders + "obstacle in = cylinder(world * translate(1.3, 0, 0) * rotz(1), 0.1, 0.2);\n"));
  // Lifted by 1e-3, its top leaves the hull's (0.2007).
  EXPECT_EQ(Containment::NotInside, contained_of(cylinders + "obstacle in = cylinder(world * translate(0.5, 0, 0.001), 0.1, 0.2);\n"));

  const std::string balls = "obstacle out = hull(sphere(world, 0.501), sphere(world * translate(2, 0, 0), 0.501));\n";
  EXPECT_EQ(Containment::Inside, contained_of(balls + "obstacle in = sphere(world, 0.5);\n"));
  EXPECT_EQ(Containment::Inside, contained_of(balls + "obstacle in = sphere(world * translate(0.7, 0, 0), 0.5);\n"));
  EXPECT_EQ(Containment::Inside, contained_of(balls + "obstacle in = capsule(world * translate(0.3, 0, 0) * roty(pi / 2), 0.5, 1.2);\n"));
  EXPECT_EQ(Containment::NotInside, contained_of(balls + "obstacle in = sphere(world * translate(0.7, 0, 0), 0.502);\n"));
  // With no margin at all, the ball swept by its own hull: inside within the slack, out by 1e-6 beyond it.
  const std::string own = "obstacle out = hull(sphere(world, 0.5), sphere(world * translate(2, 0, 0), 0.5));\n";
  EXPECT_EQ(Containment::Inside, contained_of(own + "obstacle in = sphere(world * translate(0.7, 0, 0), 0.5);\n"));
  EXPECT_EQ(Containment::NotInside, contained_of(own + "obstacle in = sphere(world * translate(0.7, 0, 0), 0.5 + 1e-6);\n"));
  // A box swept between two poses by a turning arm: inside the hull of a halfsphere and a cylinder.
  EXPECT_EQ(Containment::Inside,
            contained_of("obstacle out = hull(halfsphere(world, 1), cylinder(world * translate(1, 0, 0), 0.5, 1));\n"
                         "obstacle in = box(world, point(0.7, 0, 0.4), vector(0.6, 0.4, 0.35));\n"));
}

// The monitor on a run: a ball rolls past a wall, its inv footprint the hull of the ball at the start and
// at the target. At every sample its own footprint lies in that hull with no margin; the monitor said
// "undecided" there (exit 3) before it judged hulls through hull_membership.h.
TEST(ConcreteShapes, TheMonitorJudgesASweptHullFootprint) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-hull-monitor-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << R"(
type Ball {
  state x between -10 and 10;
  footprint own = sphere(root * translate(x, 0, 0.25), 0.25);
  motion Stay() { modifies; }
  motion Go(t: scalar) {
    modifies x;
    inv start(x) <= x && x <= t;
    post x == t;
    footprint inv = hull(sphere(root * translate(start(x), 0, 0.25), 0.25), sphere(root * translate(t, 0, 0.25), 0.25));
  }
}
process A : Ball on world program { A0: Go(4); A1: Stay; }
obstacle wall = box(world, point(2, 2, 0.25), vector(0.1, 1, 0.5));
initial A { x = 0; }
)";
  std::ostringstream out, err;
  const int status = cli::run_simulator({(dir / "model.pgcdm").string(), "--json", "--keep-going"}, out, err);
  fs::remove_all(dir);
  const nlohmann::json r = nlohmann::json::parse(out.str(), nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << out.str() << err.str();
  EXPECT_EQ(status, 0) << r.dump(1);
  EXPECT_EQ(r["status"], "completed") << r["message"];
  EXPECT_TRUE(r["violations"].empty()) << r["violations"].dump(1);
  EXPECT_TRUE(r["undecided"].empty()) << r["undecided"].dump(1);
  EXPECT_GT(r["samples"].get<int>(), 100);
}

// The one implementation of hull membership (hull_membership.h), which the monitor above and the witness
// re-check call: inside, outside, or undecided within rounding of the boundary, never a guess.
TEST(HullMembership, InsideOutsideUndecided) {
  Shapes s("obstacle pill = hull(sphere(world, 0.5), sphere(world * translate(2, 0, 0), 0.5));\n"
           "obstacle cone = hull(halfsphere(world, 1), point(0, 0, -1));\n"
           "obstacle arc = hull(sector(world, 0.5, 1, 0.2, 0, pi / 2));\n"
           "obstacle mixed = hull(point(3, 0, 0), box(world * rotz(0.4), point(0, 0, 0), vector(0.1, 0.1, 0.1)), "
           "union(capsule(world * translate(0, 2, 0) * rotx(pi / 2), 0.1, 1), hexprism(world * translate(0, -1, 0), 0.15, 0.25, 0.1)));\n"
           "obstacle bent = hull(prism(world, 1, point(0, 0, 0), point(2, 0, 0), point(1, 0.2, 0), point(2, 1, 0), point(0, 1, 0)));\n"
           "obstacle u = union(box(world, point(5, 0, 0), vector(0.1, 0.1, 0.1)), hull(sphere(world, 0.5), sphere(world * translate(2, 0, 0), 0.5)));\n");
  const geometry::HullMembership pill(s["pill"]);
  ASSERT_TRUE(pill.error().empty()) << pill.error();
  using V = Eigen::Vector3d;
  // Between the balls, in neither of them.
  EXPECT_EQ(pill.contains(V(1, 0.499, 0)), std::optional<bool>(true));
  EXPECT_EQ(pill.contains(V(1, 0.501, 0)), std::optional<bool>(false));
  EXPECT_EQ(pill.contains(V(1, 0.3, 0.3999)), std::optional<bool>(true));
  EXPECT_EQ(pill.contains(V(-0.5 + 1e-7, 0, 0)), std::optional<bool>(true));
  EXPECT_EQ(pill.contains(V(-0.5 - 1e-7, 0, 0)), std::optional<bool>(false));
  EXPECT_EQ(pill.contains(V(1, 0.5, 0)), std::nullopt);  // on the boundary
  EXPECT_TRUE(pill.contains_ball(V(1, 0, 0), 0.499));
  EXPECT_FALSE(pill.contains_ball(V(1, 0, 0), 0.501));
  EXPECT_TRUE(pill.within(V(1, 0.6, 0), 0.1 + 1e-7));
  EXPECT_FALSE(pill.within(V(1, 0.6, 0), 0.1 - 1e-7));
  EXPECT_TRUE(pill.farther_than(V(1, 0.6, 0), 0.1 - 1e-7));
  EXPECT_FALSE(pill.farther_than(V(1, 0.6, 0), 0.1 + 1e-7));
  // A halfsphere's rim and a point below: a cone (radius 0.5 at z = -0.5) under a dome.
  const geometry::HullMembership cone(s["cone"]);
  EXPECT_EQ(cone.contains(V(0.49, 0, -0.5)), std::optional<bool>(true));
  EXPECT_EQ(cone.contains(V(0.51, 0, -0.5)), std::optional<bool>(false));
  EXPECT_EQ(cone.contains(V(0, 0.7, 0.7)), std::optional<bool>(true));
  EXPECT_EQ(cone.contains(V(0, 0.71, 0.71)), std::optional<bool>(false));
  // A quarter annulus: its hull is cut by the chord x + y = 0.5 of the inner arc.
  const geometry::HullMembership arc(s["arc"]);
  EXPECT_EQ(arc.contains(V(0.26, 0.26, 0.1)), std::optional<bool>(true));   // in the hull, not in the sector
  EXPECT_EQ(arc.contains(V(0.24, 0.24, 0.1)), std::optional<bool>(false));
  EXPECT_EQ(arc.contains(V(0.7, 0.7, 0.1)), std::optional<bool>(true));
  EXPECT_EQ(arc.contains(V(0.71, 0.71, 0.1)), std::optional<bool>(false));  // beyond the outer arc
  EXPECT_EQ(arc.contains(V(-0.01, 0.7, 0.1)), std::optional<bool>(false));
  // Points, polytopes and a union inside a hull.
  const geometry::HullMembership mixed(s["mixed"]);
  EXPECT_EQ(mixed.contains(V(1.5, 0, 0)), std::optional<bool>(true));        // on the way to the point
  EXPECT_EQ(mixed.contains(V(0, 1.5, 0)), std::optional<bool>(true));        // between the box and the capsule
  EXPECT_EQ(mixed.contains(V(0, 2.11, 0)), std::optional<bool>(false));      // beyond the capsule's end cap
  EXPECT_EQ(mixed.contains(V(0, -1, 0.05)), std::optional<bool>(true));      // in the hexprism
  EXPECT_EQ(mixed.contains(V(0, -1, 0.11)), std::optional<bool>(false));
  // A prism whose polygon is not convex: its hull is not what the prism's membership test means.
  const geometry::HullMembership bent(s["bent"]);
  EXPECT_FALSE(bent.error().empty());
  EXPECT_EQ(bent.contains(V(1, 0.5, 0.5)), std::nullopt);
  // membership(): the kinematics' exact membership with hulls decided, also inside a union.
  EXPECT_EQ(geometry::membership(s["u"], V(1, 0.499, 0)), std::optional<bool>(true));
  EXPECT_EQ(geometry::membership(s["u"], V(5, 0.05, 0)), std::optional<bool>(true));
  EXPECT_EQ(geometry::membership(s["u"], V(3.5, 0, 0)), std::optional<bool>(false));
  EXPECT_EQ(geometry::membership(s["u"], V(1, 0.5, 0)), std::nullopt);
  // A non-finite number decides nothing.
  geometry::PlacedShape broken = s["pill"];
  broken.parts.at(0).scalars.at(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(geometry::HullMembership(broken).contains(V(1, 0, 0)), std::nullopt);
}

TEST(ConcreteShapes, NonFiniteIsUnknown) {
  Shapes s(kUnitBox + "obstacle b = sphere(world, 0.5);\n");
  const PlacedShape box = s["a"];
  PlacedShape sphere = s["b"];
  sphere.scalars.at(0) = std::numeric_limits<double>::quiet_NaN();
  const OverlapResult r = overlap(box, sphere, kSlack);
  EXPECT_EQ(Overlap::Unknown, r.verdict);
  EXPECT_NE(r.why.find("non-finite"), std::string::npos) << r.why;
  EXPECT_EQ(Containment::Unknown, contained(sphere, box, kSlack).verdict);
  EXPECT_EQ(Containment::Unknown, contained(box, sphere, kSlack).verdict);

  PlacedShape moved = box;
  moved.frame.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Overlap::Unknown, overlap(moved, box, kSlack).verdict);
  PlacedShape in_union;
  in_union.kind = frontend::ShapeKind::Union;
  in_union.parts = {box, moved};
  EXPECT_EQ(Overlap::Unknown, overlap(in_union, s["b"], kSlack).verdict);
  EXPECT_EQ(Overlap::Unknown, overlap(box, box, std::numeric_limits<double>::quiet_NaN()).verdict);
  // Malformed shapes (too few arguments) are Unknown too, never an exception.
  PlacedShape bare;
  bare.kind = frontend::ShapeKind::Box;
  EXPECT_EQ(Overlap::Unknown, overlap(bare, box, kSlack).verdict);
  EXPECT_EQ(Containment::Unknown, contained(bare, box, kSlack).verdict);
}

}  // namespace
}  // namespace pgcd::runtime
