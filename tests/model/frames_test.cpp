// Frames evaluate to the fact sheet's numbers (§1.3, §1.4, §3).
#include <gtest/gtest.h>

#include <cmath>

#include "model_test_support.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::frontend::testing {
namespace {

using geometry::ModelEvaluator;
using geometry::StateValues;

constexpr double kMaxAB = 13 * M_PI / 18;

std::string model_path(const std::string& relative) { return (source_root() / "models" / relative).string(); }

Eigen::Isometry3d frame_of(ModelEvaluator& evaluator, const std::string& process, const std::string& frame) {
  Diagnostic error;
  const auto pose = evaluator.frame(process, frame, &error);
  EXPECT_TRUE(pose.has_value()) << error;
  return pose.value_or(Eigen::Isometry3d::Identity());
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_NEAR(actual.x(), expected.x(), tolerance) << actual.transpose();
  EXPECT_NEAR(actual.y(), expected.y(), tolerance) << actual.transpose();
  EXPECT_NEAR(actual.z(), expected.z(), tolerance) << actual.transpose();
}

TEST(Frames, FoldedArmElbowAndTipInTheMountFrame) {
  for (const char* model : {"fetch/as-published.pgcdm", "fetch/as-intended.pgcdm"}) {
    const auto checked = load_and_check(model_path(model));
    ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
    // The cart somewhere else, to show that the mount frame moves with it.
    ModelEvaluator evaluator(*checked->info, {{"A.a", kMaxAB}, {"A.b", -kMaxAB}, {"A.c", 0},
                                              {"C.x", 1.5}, {"C.y", -0.5}, {"C.theta", 0.7}});
    const Eigen::Isometry3d mount = frame_of(evaluator, "A", "root");
    const Eigen::Vector3d elbow = mount.inverse() * frame_of(evaluator, "A", "lower").translation();
    const Eigen::Vector3d tip = mount.inverse() * frame_of(evaluator, "A", "effector").translation();
    const Eigen::Vector3d shoulder = mount.inverse() * frame_of(evaluator, "A", "upper").translation();
    // The fact sheet rounds to 0.1 mm.
    expect_near(elbow, {-0.1685, 0, 0.0886}, 5e-5);
    expect_near(tip, {-0.1685, 0, 0.1886}, 5e-5);
    expect_near(shoulder, {0, 0, 0.23}, 1e-12);
    // The closed form: Rz(c) (0.22 sin b + 0.10 sin(a+b), 0, 0.23 + 0.22 cos b + 0.10 cos(a+b)).
    expect_near(tip, {0.22 * std::sin(-kMaxAB), 0, 0.23 + 0.22 * std::cos(-kMaxAB) + 0.10}, 1e-12);
  }
}

TEST(Frames, ArmTipMatchesTheClosedFormAtAnyPose) {
  const auto checked = load_and_check(model_path("handover/as-published.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const double a = -0.3490658503988659, b = 2.0943951023931953, c = 0.4;
  ModelEvaluator evaluator(*checked->info, {{"Arm.a", a}, {"Arm.b", b}, {"Arm.c", c}, {"Cart.x", 0.3}});
  const Eigen::Isometry3d mount = frame_of(evaluator, "Arm", "root");
  const Eigen::Vector3d tip = mount.inverse() * frame_of(evaluator, "Arm", "effector").translation();
  const double u = 0.22 * std::sin(b) + 0.10 * std::sin(a + b);
  expect_near(tip, {std::cos(c) * u, std::sin(c) * u, 0.23 + 0.22 * std::cos(b) + 0.10 * std::cos(a + b)}, 1e-12);
  // At a = b = c = 0 the arm points straight up: the tip is 0.55 above the mount.
  ModelEvaluator straight(*checked->info, {});
  const Eigen::Isometry3d mount0 = frame_of(straight, "Arm", "root");
  expect_near(mount0.inverse() * frame_of(straight, "Arm", "effector").translation(), {0, 0, 0.55}, 1e-12);
}

TEST(Frames, CartMountIsNineCentimetresAboveThePose) {
  const auto checked = load_and_check(model_path("fetch/as-published.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  ModelEvaluator evaluator(*checked->info, {{"C.x", 2}, {"C.y", 0.5}, {"C.theta", M_PI / 2}});
  const Eigen::Isometry3d pose = frame_of(evaluator, "C", "pose");
  const Eigen::Isometry3d bed = frame_of(evaluator, "C", "bed");
  expect_near(pose.translation(), {2, 0.5, 0}, 1e-12);
  expect_near(bed.translation(), {2, 0.5, 0.09}, 1e-12);
  expect_near(bed.linear().col(0), {0, 1, 0}, 1e-12);  // rotated by theta about z
  EXPECT_TRUE(bed.linear().isApprox(pose.linear(), 1e-12));
  // The arm's root frame is the cart's bed.
  EXPECT_TRUE(frame_of(evaluator, "A", "root").isApprox(bed, 1e-12));
}

TEST(Frames, CartsStandOnTheirWorldMounts) {
  // Handover: #0 (0, 0, 0, 0) and #1 (1, 0, 0, pi); as intended at 1.2.
  for (const auto& [model, carrier_x] : {std::pair{"handover/as-published.pgcdm", 1.0},
                                         std::pair{"handover/as-intended.pgcdm", 1.2}}) {
    const auto checked = load_and_check(model_path(model));
    ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
    // The annotated handover spot: Cart at x = 0.3, Carrier at x = 0.5 in its own mount frame.
    ModelEvaluator evaluator(*checked->info, {{"Cart.x", 0.3}, {"Carrier.x", 0.5}});
    expect_near(frame_of(evaluator, "Cart", "root").translation(), {0, 0, 0}, 1e-12);
    const Eigen::Isometry3d carrier_root = frame_of(evaluator, "Carrier", "root");
    expect_near(carrier_root.translation(), {carrier_x, 0, 0}, 1e-12);
    expect_near(carrier_root.linear().col(0), {-1, 0, 0}, 1e-12);
    expect_near(frame_of(evaluator, "Carrier", "pose").translation(), {carrier_x - 0.5, 0, 0}, 1e-12);
    expect_near(frame_of(evaluator, "Cart", "bed").translation(), {0.3, 0, 0.09}, 1e-12);
  }
  // Underpass: #0 (0, 0, 0, pi/4) and #1 (-1.1, 0, 0, 0); the Carrier's first move is 0.67 along x.
  const auto checked = load_and_check(model_path("underpass/as-published.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  ModelEvaluator evaluator(*checked->info, {{"Cart.x", 1}, {"Carrier.x", 0.67}});
  expect_near(frame_of(evaluator, "Cart", "pose").translation(), {std::sqrt(0.5), std::sqrt(0.5), 0}, 1e-12);
  expect_near(frame_of(evaluator, "Carrier", "pose").translation(), {-1.1 + 0.67, 0, 0}, 1e-12);
}

TEST(Frames, FootprintsArePlacedInTheWorld) {
  const auto checked = load_and_check(model_path("handover/as-published.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const ResolvedProcess* carrier = checked->info->process("Carrier");
  ASSERT_NE(carrier, nullptr);
  ModelEvaluator evaluator(*checked->info, {{"Carrier.x", 0.5}});
  Diagnostic error;
  const auto value = evaluator.evaluate(*carrier->type->own->shape, "Carrier", &error);
  ASSERT_TRUE(value) << error;
  const auto* box = std::get_if<geometry::PlacedShape>(&*value);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->kind, ShapeKind::Box);
  expect_near(box->frame.translation(), {0.5, 0, 0}, 1e-12);
  expect_near(box->points.at(0), {0, 0, 0.08}, 1e-12);          // centre, in the pose frame
  expect_near(box->points.at(1), {0.085, 0.09, 0.08}, 1e-12);   // half-extents
  // The cart's hexagon reaches x = 0.25 ahead of its pose, so at the handover spot (Cart at 0.3) it
  // overlaps the Carrier's box, which starts at 0.5 - 0.085 = 0.415 (fact sheet §6 item 3).
  const ResolvedProcess* cart = checked->info->process("Cart");
  ModelEvaluator at_spot(*checked->info, {{"Cart.x", 0.3}, {"Carrier.x", 0.5}});
  const auto hex = at_spot.evaluate(*cart->type->own->shape, "Cart", &error);
  const auto carrier_box = at_spot.evaluate(*carrier->type->own->shape, "Carrier", &error);
  ASSERT_TRUE(hex && carrier_box) << error;
  EXPECT_EQ(std::get<geometry::PlacedShape>(*hex).kind, ShapeKind::HexPrism);
  const Eigen::Vector3d witness(0.5, 0, 0.05);
  EXPECT_EQ(geometry::contains(std::get<geometry::PlacedShape>(*hex), witness), true);
  EXPECT_EQ(geometry::contains(std::get<geometry::PlacedShape>(*carrier_box), witness), true);
  EXPECT_EQ(geometry::contains(std::get<geometry::PlacedShape>(*hex), Eigen::Vector3d(0.56, 0, 0.05)), false);
}

}  // namespace
}  // namespace pgcd::frontend::testing
