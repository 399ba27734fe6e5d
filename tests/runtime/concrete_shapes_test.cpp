// Overlap and containment of placed shapes (runtime/src/concrete_shapes.h). The shapes are obstacles of a
// small model placed by the numeric evaluator, as the monitor places footprints. Each case sits close to
// the decision's boundary, where an approximate test (bounding boxes, circumscribed polytopes, pairs of
// pieces judged one by one) gives the other answer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "concrete_shapes.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_loader.h"
#include "pgcd/geometry/evaluator.h"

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
