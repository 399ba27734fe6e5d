// The --show report: the component tree with every frame and footprint in world coordinates.
#include <gtest/gtest.h>

#include <cmath>

#include "model_test_support.h"
#include "pgcd/geometry/model_state.h"
#include "pgcd/geometry/show.h"

namespace pgcd::frontend::testing {
namespace {

TEST(Show, HandoverAtItsInitialState) {
  const auto checked = load_and_check((source_root() / "models/handover/as-published.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  std::string error;
  const auto state = geometry::initial_state(*checked->info, &error);
  ASSERT_TRUE(state) << error;
  EXPECT_DOUBLE_EQ(state->at("Arm.a"), 2.2689280275926285);
  const std::string report = geometry::show_model(*checked->info, *state);
  // The tree: the Arm is shown inside the Cart, after the Cart's frames.
  const auto cart = report.find("  process Cart : Cart on world.m0\n");
  const auto arm = report.find("    process Arm : Arm on Cart.bed\n");
  const auto carrier = report.find("  process Carrier : Carrier on world.m1\n");
  ASSERT_NE(cart, std::string::npos) << report;
  ASSERT_NE(arm, std::string::npos) << report;
  ASSERT_NE(carrier, std::string::npos) << report;
  EXPECT_LT(cart, arm);
  EXPECT_NE(report.find("  mount m1: origin (1, 0, 0)  x (-1, 0, 0)  y (0, -1, 0)  z (0, 0, 1)\n"), std::string::npos) << report;
  EXPECT_NE(report.find("    mount bed: origin (0, 0, 0.09)"), std::string::npos) << report;
  // The folded arm's elbow, in the world: the mount is at the world origin lifted by 0.09.
  EXPECT_NE(report.find("      frame lower: origin (-0.16853, 0, 0.178587)"), std::string::npos) << report;
  EXPECT_NE(report.find("    footprint own:\n      hexprism d1=0.15 d2=0.25 h=0.08\n"), std::string::npos) << report;
  EXPECT_NE(report.find("box centre=(0, 0, 0.08) half=(0.085, 0.09, 0.08)\n"), std::string::npos) << report;
}

TEST(Show, StateAssignments) {
  const auto checked = load_and_check((source_root() / "models/fetch/as-published.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  geometry::StateValues state;
  std::string error;
  EXPECT_TRUE(geometry::apply_assignment(*checked->info, "C.x=2", state, &error)) << error;
  EXPECT_DOUBLE_EQ(state.at("C.x"), 2);
  EXPECT_FALSE(geometry::apply_assignment(*checked->info, "C.z=2", state, &error));
  EXPECT_EQ(error, "'z' is not a state variable or input of 'C'");
  EXPECT_FALSE(geometry::apply_assignment(*checked->info, "Q.x=2", state, &error));
  EXPECT_EQ(error, "unknown process 'Q'");
  EXPECT_FALSE(geometry::apply_assignment(*checked->info, "C.x=two", state, &error));
  EXPECT_EQ(error, "'two' is not a number");
  EXPECT_FALSE(geometry::apply_assignment(*checked->info, "x", state, &error));
  const std::string report = geometry::show_model(*checked->info, state);
  EXPECT_NE(report.find("    frame pose: origin (2, 0, 0)"), std::string::npos) << report;
}

TEST(Show, UnderpassObstaclesInTheWorld) {
  const auto checked = load_and_check((source_root() / "models/underpass/as-intended.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const std::string report = geometry::show_model(*checked->info, {});
  EXPECT_NE(report.find("  obstacle pillar\n    box_corners a=(0, 0, 0) b=(0.1, 0.3, 0.2)\n"
                        "      in origin (-0.5, 0.5, 0)  x (0.707107, 0.707107, 0)"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("  obstacle bridge\n"), std::string::npos) << report;
}

}  // namespace
}  // namespace pgcd::frontend::testing
