// The as-published models exhibit the fact sheet's violations (§6) at single states, and the repairs of
// the as-intended models remove them there. These are point checks, not proofs: the proofs are the VCs
// of `pgcd-mc --collisions`.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "model_test_support.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::frontend::testing {
namespace {

using geometry::ModelEvaluator;
using geometry::PlacedShape;

constexpr double kMaxAB = 13 * M_PI / 18;

PlacedShape shape(ModelEvaluator& evaluator, const Expr& expr, const std::string& process) {
  Diagnostic error;
  const auto value = evaluator.evaluate(expr, process, &error);
  EXPECT_TRUE(value) << error;
  const auto* s = value ? std::get_if<PlacedShape>(&*value) : nullptr;
  EXPECT_NE(s, nullptr);
  return s ? *s : PlacedShape{};
}

const Expr& idle_footprint(const ModelInfo& info, const std::string& process) {
  return *info.process(process)->type->motions.at("Idle")->footprints.at(0).shape;
}

TEST(Repairs, ArmAbstractionMissesTheBaseRimOnlyAsPublished) {
  for (const auto& [model, contained] : {std::pair{"fetch/as-published.pgcdm", false},
                                         std::pair{"fetch/as-intended.pgcdm", true}}) {
    const auto checked = load_and_check((source_root() / "models" / model).string());
    ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
    ModelEvaluator evaluator(*checked->info, {{"A.a", kMaxAB}, {"A.b", -kMaxAB}});
    const ResolvedProcess* arm = checked->info->process("A");
    const PlacedShape own = shape(evaluator, *arm->type->own->shape, "A");
    const PlacedShape abstract = shape(evaluator, *arm->type->abstract->shape, "A");
    // The fact sheet's witness, in the mount frame (the mount is 0.09 above the world origin).
    const Eigen::Vector3d rim(0.13, 0, 0.09 + 0.229);
    EXPECT_EQ(geometry::contains(own, rim), true) << model;
    EXPECT_EQ(geometry::contains(abstract, rim), contained) << model;
    if (!contained) {
      EXPECT_NEAR(abstract.scalars.at(0), 0.2276, 5e-5);  // r(a, b) at the folded pose
    }
  }
}

TEST(Repairs, CartsAtTheHandoverSpot) {
  // B2 / C1: Cart at x = 0.3, Carrier at x = 0.5 in their mount frames.
  const auto published = load_and_check((source_root() / "models/handover/as-published.pgcdm").string());
  ASSERT_TRUE(published->info) << all_diagnostics(published->diags);
  ModelEvaluator before(*published->info, {{"Cart.x", 0.3}, {"Carrier.x", 0.5}});
  const Eigen::Vector3d overlap(0.5, 0, 0.05);
  EXPECT_EQ(geometry::contains(shape(before, idle_footprint(*published->info, "Cart"), "Cart"), overlap), true);
  EXPECT_EQ(geometry::contains(shape(before, idle_footprint(*published->info, "Carrier"), "Carrier"), overlap), true);

  const auto intended = load_and_check((source_root() / "models/handover/as-intended.pgcdm").string());
  ASSERT_TRUE(intended->info) << all_diagnostics(intended->diags);
  ModelEvaluator after(*intended->info, {{"Cart.x", 0.3}, {"Carrier.x", 0.5}});
  const PlacedShape cart = shape(after, idle_footprint(*intended->info, "Cart"), "Cart");
  const PlacedShape carrier = shape(after, idle_footprint(*intended->info, "Carrier"), "Carrier");
  // The hexagon grown by 0.005 ends at 0.3 + 0.255; the Carrier's box, grown, starts at 0.7 - 0.09.
  EXPECT_EQ(geometry::contains(cart, {0.554, 0, 0.05}), true);
  EXPECT_EQ(geometry::contains(cart, {0.556, 0, 0.05}), false);
  EXPECT_EQ(geometry::contains(carrier, {0.611, 0, 0.05}), true);
  EXPECT_EQ(geometry::contains(carrier, {0.609, 0, 0.05}), false);
}

TEST(Repairs, RepairedArmFootprintStaysOnTheBed) {
  // The grown base stands on the mount plane (z = 0.09) and the cart's grown hexagon ends at 0.085.
  const auto checked = load_and_check((source_root() / "models/handover/as-intended.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  ModelEvaluator evaluator(*checked->info, {{"Arm.a", kMaxAB}, {"Arm.b", -kMaxAB}});
  const PlacedShape arm = shape(evaluator, idle_footprint(*checked->info, "Arm"), "Arm");
  const PlacedShape cart = shape(evaluator, idle_footprint(*checked->info, "Cart"), "Cart");
  EXPECT_EQ(geometry::contains(arm, {0, 0, 0.0901}), true);
  EXPECT_EQ(geometry::contains(arm, {0, 0, 0.0899}), false);
  EXPECT_EQ(geometry::contains(cart, {0, 0, 0.0849}), true);
  EXPECT_EQ(geometry::contains(cart, {0, 0, 0.0851}), false);
}

}  // namespace
}  // namespace pgcd::frontend::testing

namespace pgcd::frontend::testing {
namespace {

TEST(Repairs, FoldMovesEachJointFromItsStartToTheFoldedPose) {
  const auto checked = load_and_check((source_root() / "models/handover/as-intended.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const Expr& inv = *checked->info->process("Arm")->type->motions.at("RetractArm")->inv;
  auto holds = [&](double a, double b) {
    ModelEvaluator evaluator(*checked->info, {{"Arm.a", a}, {"Arm.b", b}});
    evaluator.set_start_state({{"Arm.a", -0.3490658503988659}, {"Arm.b", 2.0943951023931953}});
    Diagnostic error;
    const auto v = evaluator.evaluate(inv, "Arm", &error);
    EXPECT_TRUE(v) << error;
    return v && std::get<bool>(*v);
  };
  EXPECT_TRUE(holds(0.5, 0.5));
  EXPECT_TRUE(holds(kMaxAB, -kMaxAB));
  EXPECT_FALSE(holds(-0.5, 0.5));    // a below its start value
  EXPECT_FALSE(holds(0.5, 2.2));     // b beyond its start value
  // As published, the inv says nothing.
  const auto published = load_and_check((source_root() / "models/handover/as-published.pgcdm").string());
  ASSERT_TRUE(published->info);
  ModelEvaluator evaluator(*published->info, {{"Arm.a", -2}, {"Arm.b", 2}});
  Diagnostic error;
  const auto v = evaluator.evaluate(*published->info->process("Arm")->type->motions.at("RetractArm")->inv, "Arm", &error);
  ASSERT_TRUE(v) << error;
  EXPECT_TRUE(std::get<bool>(*v));
}

}  // namespace
}  // namespace pgcd::frontend::testing

namespace pgcd::frontend::testing {
namespace {

// Counts grid points (2.5 mm apart) in both the Arm's and the Carrier's Idle footprints at the
// handover pose A3/A4 (b = 2pi/3, a = -pi/9, Cart at 0.3, Carrier at 0.5), for a Carrier mount at
// `carrier_mount` on the world's x axis.
int overlap_at_handover(double carrier_mount) {
  std::ifstream in(source_root() / "models/handover/as-intended.pgcdm");
  std::stringstream text;
  text << in.rdbuf();
  std::string model = text.str();
  const std::string mount = "translate(1.2, 0, 0)";
  const auto at = model.find(mount);
  EXPECT_NE(at, std::string::npos);
  model.replace(at, mount.size(), "translate(" + std::to_string(carrier_mount) + ", 0, 0)");
  const auto checked = check_text(model, (source_root() / "models/handover/variant.pgcdm").string());
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
  if (!checked->info) return -1;
  ModelEvaluator evaluator(*checked->info, {{"Arm.a", -0.3490658503988659}, {"Arm.b", 2.0943951023931953},
                                            {"Cart.x", 0.3}, {"Carrier.x", 0.5}});
  const PlacedShape arm = shape(evaluator, idle_footprint(*checked->info, "Arm"), "Arm");
  const PlacedShape carrier = shape(evaluator, idle_footprint(*checked->info, "Carrier"), "Carrier");
  int both = 0;
  // Only where both can be: the Carrier's grown box (x >= 0.555, z <= 0.165) and the lower arm (|y| <= 0.05).
  for (double x = 0.54; x <= 0.70; x += 0.0025) {
    for (double y = -0.06; y <= 0.06; y += 0.0025) {
      for (double z = 0.08; z <= 0.17; z += 0.0025) {
        const Eigen::Vector3d p(x, y, z);
        if (geometry::contains(arm, p) == true && geometry::contains(carrier, p) == true) ++both;
      }
    }
  }
  return both;
}

TEST(Repairs, HandoverCarrierMountClearsTheReachingArm) {
  EXPECT_GT(overlap_at_handover(1.15), 0);  // HEAD's mount: the lower arm dips into the Carrier's box
  EXPECT_EQ(overlap_at_handover(1.2), 0);
}

}  // namespace
}  // namespace pgcd::frontend::testing

namespace pgcd::frontend::testing {
namespace {

// Twist and Turn C1: Swipe(0, 0, 0, 0.5, pi/2). Its post holds at (0.5, 0) with the cd75135 formula and at
// (0.5, -0.5) with HEAD's; C2's published annotation (0.5, 0.5) matches neither.
TEST(Repairs, SwipeDestination) {
  const std::map<std::string, geometry::Value> args = {
      {"x0", 0.0}, {"y0", 0.0}, {"t", 0.0}, {"r", 0.5}, {"alpha", 1.5707963267948966}};
  auto post_holds = [&](const char* model, double x, double y) {
    const auto checked = load_and_check((source_root() / "models/twist-and-turn" / model).string());
    EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
    if (!checked->info) return false;
    ModelEvaluator evaluator(*checked->info, {{"Carrier.x", x}, {"Carrier.y", y}, {"Carrier.theta", 1.5707963267948966}});
    evaluator.set_equality_tolerance(1e-9);  // cos(pi/2) is 6e-17, not 0
    Diagnostic error;
    const auto v = evaluator.evaluate(*checked->info->process("Carrier")->type->motions.at("Swipe")->post, "Carrier",
                                      &error, args);
    EXPECT_TRUE(v) << error;
    return v && std::get<bool>(*v);
  };
  EXPECT_TRUE(post_holds("as-published.pgcdm", 0.5, 0));
  EXPECT_FALSE(post_holds("as-published.pgcdm", 0.5, 0.5));
  EXPECT_TRUE(post_holds("as-intended.pgcdm", 0.5, -0.5));
  EXPECT_FALSE(post_holds("as-intended.pgcdm", 0.5, 0.5));
}

}  // namespace
}  // namespace pgcd::frontend::testing
