// The four programs of ICCPS 2019 Table 2 (fact sheet §4): no deadlock, and exactly the combinations
// SPIN lists there, under both data semantics. And the Underpass Cart with 12 / 14 Idles, which the
// original deadlocked on and which our semantics (terminated processes are parked) accepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

using Combos = std::vector<std::vector<std::string>>;

class PaperModels : public ::testing::TestWithParam<DataSemantics> {};

void expect_combinations(const CheckResult& r, const Combos& expected) {
  EXPECT_EQ(r.verdict, Verdict::Ok) << r.reason;
  EXPECT_TRUE(r.complete);
  EXPECT_TRUE(r.trace.empty());
  std::set<std::vector<std::string>> got;
  for (const auto& c : r.combinations) got.insert(label_motion(c));
  // Distinct label:motion tuples and distinct combinations must coincide: no hidden argument split.
  EXPECT_EQ(got.size(), r.combinations.size());
  EXPECT_EQ(got, std::set<std::vector<std::string>>(expected.begin(), expected.end()));
  EXPECT_EQ(r.discovery_order.size(), r.combinations.size());
}

std::vector<std::pair<std::string, std::string>> three(const std::string& dir, const std::string& cart = "") {
  return {{"Arm", source_path("models/" + dir + "/arm.pgcd")},
          {"Cart", cart.empty() ? source_path("models/" + dir + "/cart.pgcd") : cart},
          {"Carrier", source_path("models/" + dir + "/carrier.pgcd")}};
}

TEST_P(PaperModels, FetchHasTheFiveCombinationsOfSpin) {
  const auto l = load({{"A", source_path("models/fetch/arm.pgcd")}, {"C", source_path("models/fetch/cart.pgcd")}});
  const auto r = check(l, GetParam());
  expect_combinations(r, {{"A1:Fold", "C0:Idle"},
                          {"A0:Idle", "C1:MoveFromTo"},
                          {"A2:Grab", "C2:Idle"},
                          {"A1:Fold", "C3:Idle"},
                          {"A0:Idle", "C4:MoveFromTo"}});
  // The discovery order is the order of the fact sheet's list (one run of the choreography).
  std::vector<std::vector<std::string>> in_order;
  for (auto i : r.discovery_order) in_order.push_back(label_motion(r.combinations[i]));
  ASSERT_EQ(in_order.size(), 5u);
  EXPECT_EQ(in_order[0], (std::vector<std::string>{"A1:Fold", "C0:Idle"}));
  EXPECT_EQ(in_order[4], (std::vector<std::string>{"A0:Idle", "C4:MoveFromTo"}));
  // Constant arguments are known (points flattened); receives run their waiting motion.
  for (const auto& c : r.combinations) {
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].process, "A");
    EXPECT_EQ(c[1].process, "C");
    if (c[0].label == "A2") {
      EXPECT_EQ(c[0].args, (std::vector<std::optional<double>>{2.2, 0.0, 0.0}));
      EXPECT_EQ(c[0].arg_texts, (std::vector<std::string>{"Pnt(2.2, 0, 0)"}));
    }
    if (c[1].label == "C1") {
      EXPECT_EQ(c[1].args, (std::vector<std::optional<double>>{0.0, 0.0, 0.0, 2.0, 0.0, 0.0}));
      EXPECT_FALSE(c[1].waiting);
      EXPECT_TRUE(c[0].waiting);
    }
    EXPECT_EQ(c[1].loc.line, labelled_position(source_path("models/fetch/cart.pgcd"), *c[1].label).first);
  }
}

TEST_P(PaperModels, HandoverHasTheSixCombinationsOfSpin) {
  const auto r = check(load(three("handover")), GetParam());
  expect_combinations(r, {{"A0:Idle", "B0:MoveCart", "C0:MoveCart"},
                          {"A1:SetAngleCantilever", "B2:Idle", "C1:Idle"},
                          {"A2:SetAngleAnchorPoint", "B2:Idle", "C1:Idle"},
                          {"A3:Grip", "B2:Idle", "C1:Idle"},
                          {"A4:RetractArm", "B2:Idle", "C1:Idle"},
                          {"A5:Idle", "B3:MoveCart", "C2:MoveCart"}});
}

TEST_P(PaperModels, TwistAndTurnHasTheThreeCombinationsOfSpin) {
  const auto r = check(load(three("twist-and-turn")), GetParam());
  expect_combinations(r, {{"A1:RotateAndGrab", "B0:Idle", "C0:Idle"},
                          {"A3:Rotate", "B1:SetAngleCart", "C1:Swipe"},
                          {"A5:RotateAndPut", "B3:Idle", "C2:Idle"}});
}

const Combos kUnderpass = {
    {"A0:SetAngleTurntable", "B0:Idle", "C0:MoveCart"},
    {"A1:SetAngleCantilever", "B1:Idle", "C1:Idle"},
    {"A2:SetAngleAnchorPoint", "B2:Idle", "C2:Idle"},
    {"A4:SetAngleCantilever", "B3:Idle", "C3:Idle"},
    {"A5:Grip", "B4:Idle", "C3:Idle"},
    {"A6:SetAngleCantilever", "B5:Idle", "C3:Idle"},
    {"A7:SetAngleTurntable", "B6:Idle", "C4:SetAngleCart"},
    {"A8:Idle", "B7:Idle", "C5:MoveCart"},
    {"A8:Idle", "B8:Idle", "C6:SetAngleCart"},
    {"A8:Idle", "B9:Idle", "C7:StrafeCart"},
    {"A9:SetAngleCantilever", "B10:Idle", "C8:Idle"},
    {"A10:Grip", "B11:Idle", "C8:Idle"},
    {"A11:RetractArm", "B12:Idle", "C9:MoveCart"},
};

TEST_P(PaperModels, UnderpassHasTheThirteenCombinationsOfSpin) {
  const auto r = check(load(three("underpass")), GetParam());
  expect_combinations(r, kUnderpass);
  // The arguments of the Carrier's StrafeCart are the literal values of the program.
  for (const auto& c : r.combinations)
    if (c[2].label == "C7") {
      EXPECT_EQ(c[2].args, (std::vector<std::optional<double>>{1.023553390594, 0.353553390594,
                                                               1.5707963267948966, -0.085}));
    }
}

TEST_P(PaperModels, UnderpassWithTwelveIdlesParksTheCart) {
  const std::string cart = source_path("tests/corpus/programs/underpass-cart-12-idles.pgcd");
  const auto r = check(load(three("underpass", cart)), GetParam());
  Combos expected(kUnderpass.begin(), kUnderpass.end() - 1);
  expected.push_back({"A11:RetractArm", "B11:parked", "C9:MoveCart"});
  expect_combinations(r, expected);
  const auto [line, col] = labelled_position(cart, "B11");
  int parked = 0;
  for (const auto& c : r.combinations) {
    if (c[1].motion) continue;
    ++parked;
    EXPECT_EQ(c[1].process, "Cart");
    EXPECT_EQ(c[1].loc.file, cart);
    EXPECT_EQ(c[1].loc.line, line);
    EXPECT_EQ(c[1].loc.col, col);
    EXPECT_FALSE(c[1].waiting);
    EXPECT_TRUE(c[1].args.empty());
    EXPECT_EQ(c[0].motion, "RetractArm");
  }
  EXPECT_EQ(parked, 1);
}

TEST_P(PaperModels, UnderpassWithFourteenIdlesParksArmAndCarrier) {
  const std::string cart = source_path("tests/corpus/programs/underpass-cart-14-idles.pgcd");
  const auto r = check(load(three("underpass", cart)), GetParam());
  Combos expected = kUnderpass;
  expected.push_back({"A11:parked", "B13:Idle", "C9:parked"});
  expect_combinations(r, expected);
  const auto arm = labelled_position(source_path("models/underpass/arm.pgcd"), "A11");
  const auto carrier = labelled_position(source_path("models/underpass/carrier.pgcd"), "C9");
  int parked = 0;
  for (const auto& c : r.combinations) {
    if (c[0].motion) continue;
    ++parked;
    EXPECT_EQ(std::make_pair(c[0].loc.line, c[0].loc.col), arm);
    EXPECT_FALSE(c[2].motion);
    EXPECT_EQ(std::make_pair(c[2].loc.line, c[2].loc.col), carrier);
    EXPECT_EQ(c[1].label, "B13");
  }
  EXPECT_EQ(parked, 1);
}

INSTANTIATE_TEST_SUITE_P(BothDataSemantics, PaperModels,
                         ::testing::Values(DataSemantics::Tracked, DataSemantics::Abstract),
                         [](const auto& info) {
                           return info.param == DataSemantics::Tracked ? std::string("Tracked")
                                                                       : std::string("Abstract");
                         });

}  // namespace
}  // namespace pgcd::checker::testing
