// Regression tests of the soundness audit of `--collisions` (SEMANTICS §5, "What makes a proved sound"):
// each model is small, and each was proved (or falsely refuted) before the rule it tests was honoured.
// The item numbers are those of the audit's list, quoted in each test's comment.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "collisions_support.h"
#include "pgcd/cli/run.h"
#include "pgcd/geometry/witness_recheck.h"

namespace pgcd::geometry {
namespace {

using Run = testing::CollisionRun;

std::shared_ptr<Run> run_model(const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-soundness-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << text;
  auto run = testing::run_collisions((dir / "model.pgcdm").string());
  fs::remove_all(dir);
  return run;
}

std::string listing(const CollisionReport& r) {
  std::ostringstream s;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    s << to_string(r.results[i].verdict) << (r.results[i].vacuous ? " (vacuous) " : " ") << r.set.vcs[i].id << ": "
      << r.results[i].how << "\n";
  }
  for (const frontend::Diagnostic& e : r.set.errors) s << e;
  for (const std::string& w : r.summary.warnings) s << "warning: " << w << "\n";
  return s.str();
}

// The verdict of the one VC whose id matches `pattern` (a test failure when there is not exactly one).
std::optional<VcVerdict> verdict_of(const CollisionReport& r, const std::string& pattern) {
  const std::regex re(pattern);
  std::optional<VcVerdict> found;
  int n = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (!std::regex_match(r.set.vcs[i].id, re)) continue;
    ++n;
    found = r.results[i].verdict;
  }
  EXPECT_EQ(n, 1) << pattern << "\n" << listing(r);
  return n == 1 ? found : std::nullopt;
}

// A block on the floor that moves along x; `Go(t)` ends at x == t.
const char* const kBlock = R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
  motion Go(t: scalar) { modifies x; post x == t; }
}
)";

// kBlock with a precondition on Go.
std::string block_with_pre(const std::string& pre) {
  return R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; pre )" + pre + R"(; post x == t; }
  motion Stay() { modifies; }
}
)";
}

// A block inside a wall, its frame written with `%` (no symbolic form).
const char* const kModulo = R"(
type Odd {
  state x between -10 and 10;
  footprint own = box(root * translate(x % 3, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
}
process A : Odd on world program { A0: m_Stay; }
obstacle wall = box(world, point(0, 0, 0.25), vector(0.1, 2, 0.25));
initial A { x = 0; }
)";

// 1. An expression without a symbolic form (`%`) in a footprint: its VCs were dropped and the model
// "proved" while the block sits inside the wall. They are unknown now, never skipped.
TEST(Soundness, AFootprintWithoutSymbolicFormMakesItsVcsUnknown) {
  const auto run = run_model("modulo", kModulo);
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdict_of(r, "c1/pre-collision/A/wall"), VcVerdict::Unknown);
  EXPECT_EQ(verdict_of(r, "c1/post-collision/A/wall"), VcVerdict::Unknown);
  EXPECT_GT(r.summary.unknown, 0u) << listing(r);
  // Why: one error at the `%` (line 4, column 40 of the model), however many VCs it leaves unknown.
  ASSERT_EQ(r.set.errors.size(), 1u) << listing(r);
  const frontend::Diagnostic& e = r.set.errors[0];
  ASSERT_NE(e.file, nullptr);
  EXPECT_EQ(std::filesystem::path(e.file->path).filename(), "model.pgcdm");
  EXPECT_EQ(e.pos, (frontend::SourcePos{4, 40}));
  EXPECT_EQ(e.message, "A: '%' has no symbolic form");
}

// 2. start(v) in an annotation is v itself: A1's `start(x) == 0` is false after Go(1) (x is 1 there);
// read as "x at the start of the previous motion" it was proved.
TEST(Soundness, StartInAnAnnotationIsTheCurrentValue) {
  const auto run = run_model("start-annotation", std::string(kBlock) + R"(
process A : Block on world program { A0: m_Go(1); A1: m_Stay; }
initial A { x = 0; }
annotate A { A0: x == 0; A1: start(x) == 0; }
)");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(verdict_of(*run->report, "c1/post-implies-next/A/A1"), VcVerdict::Refuted);
}

// 16. start(v) in a precondition is v itself too (it was a separate variable: a false alarm).
TEST(Soundness, StartInAPreconditionIsTheCurrentValue) {
  const auto run = run_model("start-pre", block_with_pre("start(x) == 0") + R"(
process A : Block on world program { A0: m_Go(1); A1: m_Stay; }
initial A { x = 0; }
annotate A { A0: x == 0; A1: x == 1; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdict_of(r, "c1/precondition/A"), VcVerdict::Proved);
  EXPECT_EQ(r.summary.proved, r.summary.vcs) << listing(r);
}

// 3. A parked process is its own footprint where its parents carry it: the arm parks (its last motion's
// footprint written in the world, at the origin) and the cart drives it into the beam at x = 5.
TEST(Soundness, AParkedChildMovesWithItsParent) {
  const auto run = run_model("parked", R"(
type Cart {
  state x between -10 and 10;
  mount top = root * translate(x, 0, 1);
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; post x == t; }
  motion Stay() { modifies; }
}
type Knob {
  state a between -1 and 1;
  footprint own = sphere(root, 0.1);
  motion Settle() { modifies; footprint = sphere(world * translate(0, 0, 1), 0.2); }
}
process C : Cart on world program { C0: m_Stay; C1: m_Go(5); C2: m_Stay; }
process K : Knob on C.top program { K0: m_Settle; }
obstacle beam = box(world, point(5, 0, 1), vector(0.3, 0.3, 0.05));
touching C, K;
initial C { x = 0; }
initial K { a = 0; }
annotate C { C0: x == 0; C1: x == 0; C2: x == 5; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_GT(r.summary.refuted, 0u) << listing(r);
  bool beam = false;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].first == "K" && r.set.vcs[i].second == "beam" && r.results[i].verdict == VcVerdict::Refuted) beam = true;
  }
  EXPECT_TRUE(beam) << listing(r);
}

// 14. A false precondition hides nothing: the round's post collision is refuted too (it was "proved"
// under the precondition x == 3, which the annotation x == 0 contradicts).
TEST(Soundness, AFalsePreconditionDoesNotHideItsRound) {
  const auto run = run_model("false-pre", block_with_pre("x == 3") + R"(
process A : Block on world program { A0: m_Go(5); A1: m_Stay; }
obstacle wall = box(world, point(5, 0, 0.25), vector(0.1, 2, 0.25));
initial A { x = 0; }
annotate A { A0: x == 0; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdict_of(r, "c1/precondition/A"), VcVerdict::Refuted);
  EXPECT_EQ(verdict_of(r, "c1/post-collision/A/wall"), VcVerdict::Refuted);
}

// 10. An annotation's equality means |a - b| <= eps where it is assumed too: a creep of eps/2 per round
// was proved to keep x == 0 forever.
TEST(Soundness, AnEpsDriftPerRoundIsCaught) {
  const auto run = run_model("creep", R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Creep() { modifies x; post x == start(x) + 0.0000000005; }
}
process A : Block on world program { while (true) { A0: m_Creep; } }
initial A { x = 0; }
annotate A { A0: x == 0; }
)");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(verdict_of(*run->report, "c1/post-implies-next/A/A0"), VcVerdict::Refuted);
}

// A connected input follows its source state during the round (11 and 17); an unconnected one may
// change (11).
const char* const kFollower = R"(
type Cart {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; post x == t; }
  motion Stay() { modifies; }
}
type Watcher {
  state s between -1 and 1;
  input w;
  footprint own = sphere(root * translate(0, 5, 0), 0.1);
  motion Look() { modifies; }
}
process C : Cart on world program { C0: m_Go(5); C1: m_Stay; }
process W : Watcher on world program { W0: m_Look; W1: m_Look; }
initial C { x = 0; }
initial W { s = 0; }
annotate C { C0: x == 0; }
)";

TEST(Soundness, AConnectedInputFollowsItsStateDuringARound) {
  const auto stale = run_model("connect-stale", std::string(kFollower) + "connect C.x to W.w;\nannotate W { W0: w == 0; W1: w == 0; }\n");
  ASSERT_TRUE(stale->report);
  EXPECT_EQ(verdict_of(*stale->report, "c1/post-implies-next/W/W1"), VcVerdict::Refuted);
  const auto moved = run_model("connect-moved", std::string(kFollower) + "connect C.x to W.w;\nannotate W { W0: w == 0; W1: w == 5; }\n");
  ASSERT_TRUE(moved->report);
  EXPECT_EQ(verdict_of(*moved->report, "c1/post-implies-next/W/W1"), VcVerdict::Proved);
}

TEST(Soundness, AnUnconnectedInputMayChangeDuringARound) {
  const auto run = run_model("input-free", std::string(kFollower) + "annotate W { W0: w == 0; W1: w == 0; }\n");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(verdict_of(*run->report, "c1/post-implies-next/W/W1"), VcVerdict::Refuted);
}

// 5. An atom over an undefined term is not true as a goal, nor does it exclude states as a hypothesis.
TEST(Soundness, UndefinedTermsAreNeverProved) {
  const auto goal = run_model("sqrt-goal", block_with_pre("sqrt(x) <= 1") + R"(
process A : Block on world program { A0: m_Go(1); A1: m_Stay; }
initial A { x = -5; }
annotate A { A0: x == -5; }
)");
  ASSERT_TRUE(goal->report);
  EXPECT_NE(verdict_of(*goal->report, "c1/precondition/A"), VcVerdict::Proved);

  const auto hyp = run_model("sqrt-hypothesis", block_with_pre("x >= 0") + R"(
process A : Block on world program { A0: m_Go(1); A1: m_Stay; }
initial A { x = 0; }
annotate A { A0: sqrt(x) <= 1; }
)");
  ASSERT_TRUE(hyp->report);
  EXPECT_NE(verdict_of(*hyp->report, "c1/precondition/A"), VcVerdict::Proved);
}

// Definedness is shown per fact under the hypothesis conjuncts linked to it (verdict_audit.cpp): A's
// annotation x >= 1 makes sqrt(x - 1) defined, whatever B does. Where only an unlinked conjunct (B's
// contradictory annotation) excludes the undefined states, the VC is vacuous, and the whole query still
// shows it defined: proved (vacuously) as before the parts, not unknown.
TEST(Soundness, DefinednessFollowsTheLinkedHypothesesAndFallsBackToTheWhole) {
  const std::string two = block_with_pre("sqrt(x - 1) <= 10") + R"(
process A : Block on world program { A0: m_Go(2); A1: m_Stay; }
process B : Block on world program { B0: m_Stay; }
initial B { x = 5; }
)";
  const auto linked = run_model("defined-linked", two + "initial A { x = 1; }\nannotate A { A0: x >= 1; }\n");
  ASSERT_TRUE(linked->report);
  EXPECT_EQ(verdict_of(*linked->report, "c1/precondition/A"), VcVerdict::Proved) << listing(*linked->report);

  const auto unlinked = run_model("defined-vacuous", two + "initial A { x = 1; }\nannotate A { A0: x >= 0; }\n"
                                                            "annotate B { B0: x == 5 && x == 6; }\n");
  ASSERT_TRUE(unlinked->report);
  const CollisionReport& r = *unlinked->report;
  EXPECT_EQ(verdict_of(r, "c1/precondition/A"), VcVerdict::Proved) << listing(r);
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id == "c1/precondition/A") {
      EXPECT_TRUE(r.results[i].vacuous) << listing(r);
    }
  }

  const auto undefined = run_model("defined-not", two + "initial A { x = 1; }\nannotate A { A0: x >= 0; }\n");
  ASSERT_TRUE(undefined->report);
  EXPECT_EQ(verdict_of(*undefined->report, "c1/precondition/A"), VcVerdict::Unknown) << listing(*undefined->report);
}

// A collision VC searches the parts of a union footprint that are not yet separated (vc_discharge.cpp,
// Reduced): the first part of A's footprint stays 2.5 from the post, so the search drops it on its first
// box and goes on with the second, which drives along the line (y, y - 2). Posts placed 0.35 off that
// line (clear by 0.14) and on it must be proved and refuted: a search that dropped the wrong part (a
// piece taken for another) would prove both.
TEST(Soundness, TheSearchDropsOnlyThePartsThatAreSeparated) {
  const auto model = [](const std::string& post) {
    return R"(
type Pair {
  state x between -3 and 3;
  state y between -3 and 3;
  footprint own = union(box(root * translate(x, 2, 0), point(0, 0, 0.25), vector(0.1, 0.1, 0.25)),
                        box(root * translate(y, y - 2, 0), point(0, 0, 0.25), vector(0.1, 0.1, 0.25)));
  motion Roam() { modifies x, y; }
}
process A : Pair on world program { A0: m_Roam; }
obstacle post = box(world, point()" + post + R"(, 0.25), vector(0.05, 0.05, 0.25));
initial A { x = 0; y = 0; }
)";
  };
  const auto clear = run_model("parts-clear", model("1, -0.5"));
  ASSERT_TRUE(clear->report);
  EXPECT_EQ(verdict_of(*clear->report, "c1/inv-collision/A/post"), VcVerdict::Proved) << listing(*clear->report);
  for (std::size_t i = 0; i < clear->report->set.vcs.size(); ++i) {
    if (clear->report->set.vcs[i].id == "c1/inv-collision/A/post") {
      EXPECT_GT(clear->report->results[i].boxes, 1u);
    }
  }
  const auto hit = run_model("parts-hit", model("1, -1"));
  ASSERT_TRUE(hit->report);
  EXPECT_EQ(verdict_of(*hit->report, "c1/inv-collision/A/post"), VcVerdict::Refuted) << listing(*hit->report);
}

// Containment in a ring is compared through the distance of the two vertical axes (enclosure.h,
// inside_ring_in_own_frame): a block of half-diagonal 0.1118 that keeps its centre 0.49 to 0.51 from the
// ring's axis, at any heading, lies between 0.3782 and 0.6218 from it, and its top is at 0.1. The ring
// (0.37, 0.63, 0.1) holds it; rings short by 2 mm outside (0.62), inside (0.38) or at the top (0.099)
// do not, and must be refuted. (Before this test the world enclosures left the first unknown.)
TEST(Soundness, ABlockCirclingInARingIsComparedAtEveryHeading) {
  const auto model = [](const std::string& ring) {
    return R"(
type Puck {
  state x between -2 and 2;
  state y between -2 and 2;
  state theta between -pi and pi;
  frame pose = root * translate(x, y, 0) * rotz(theta);
  footprint own = box(pose, point(0, 0, 0.05), vector(0.1, 0.05, 0.05));
  motion Circle() {
    modifies x, y, theta;
    inv 0.49 <= dist(origin(pose), point(root, 0, 0, 0)) && dist(origin(pose), point(root, 0, 0, 0)) <= 0.51;
    footprint inv = ring(root, )" + ring + R"();
  }
}
process A : Puck on world program { A0: m_Circle; }
initial A { x = 0.5; y = 0; theta = 0; }
)";
  };
  const auto holds = run_model("ring-holds", model("0.37, 0.63, 0.1"));
  ASSERT_TRUE(holds->report);
  EXPECT_EQ(verdict_of(*holds->report, "c1/inv-containment/A"), VcVerdict::Proved) << listing(*holds->report);
  for (const char* ring : {"0.37, 0.62, 0.1", "0.38, 0.63, 0.1", "0.37, 0.63, 0.099"}) {
    const auto short_of = run_model(std::string("ring-short-") + ring, model(ring));
    ASSERT_TRUE(short_of->report);
    EXPECT_EQ(verdict_of(*short_of->report, "c1/inv-containment/A"), VcVerdict::Refuted) << ring << "\n" << listing(*short_of->report);
  }
}

// A collision with a ring is compared about the ring's axis (enclosure.h, pieces_about_ring_axis): the
// turntable c of a crane drops out where the ring is centred on it, and stays in where it is not. The
// boom (radius 0.03) leaves the shoulder at height 0.3 and may dip 1.7 degrees below the horizontal.
// A boom of 0.5 stays inside the ring's hole (0.6); one of 0.7 reaches into the ring at every heading;
// and a ring centred 0.3 off the axis meets the boom of 0.5 only where it points away from the centre
// (c near pi), which a wrong turn of the centre into the boom's frame would miss.
TEST(Soundness, ACraneTurningInARingIsComparedAboutTheRingsAxis) {
  const auto model = [](const std::string& length, const std::string& centre) {
    return R"(
type Crane {
  state c between -pi and pi;
  state b between 0 and 1.6;
  frame base = root * rotz(c);
  frame boom = base * translate(0, 0, 0.3) * roty(b);
  footprint own = union(cylinder(base, 0.05, 0.3), cylinder(boom, 0.03, )" + length + R"());
  motion Swing() { modifies c, b; }
}
process A : Crane on world program { A0: m_Swing; }
obstacle halo = ring(world * translate()" + centre + R"(, 0, 0) * rotz(0.4), 0.6, 0.8, 0.3);
initial A { c = 0; b = 0; }
)";
  };
  const auto clear = run_model("crane-clear", model("0.5", "0"));
  ASSERT_TRUE(clear->report);
  EXPECT_EQ(verdict_of(*clear->report, "c1/inv-collision/A/halo"), VcVerdict::Proved) << listing(*clear->report);
  const auto long_boom = run_model("crane-long", model("0.7", "0"));
  ASSERT_TRUE(long_boom->report);
  EXPECT_EQ(verdict_of(*long_boom->report, "c1/inv-collision/A/halo"), VcVerdict::Refuted) << listing(*long_boom->report);
  const auto off_axis = run_model("crane-off-axis", model("0.5", "0.3"));
  ASSERT_TRUE(off_axis->report);
  EXPECT_EQ(verdict_of(*off_axis->report, "c1/inv-collision/A/halo"), VcVerdict::Refuted) << listing(*off_axis->report);
}

// Containment in a ball is compared in the inner part's own frame (enclosure.h, inside_ball_in_own_frame):
// a turntable and a shoulder joint move an arm whose farthest rim point lies sqrt(0.7^2 + 0.05^2) =
// 0.70178 from the ball's centre (the arm straight up). A ball of 0.75 holds it at every pose; balls of
// 0.7015 (just short of the rim) and 0.65 do not, and must never be proved.
TEST(Soundness, AnArmInABallIsComparedInItsOwnFrame) {
  const auto model = [](const std::string& radius) {
    return R"(
type Swing {
  state c between -pi and pi;
  state b between -2 and 2;
  frame base = root * rotz(c);
  frame upper = base * translate(0, 0, 0.3) * roty(b);
  footprint own = union(cylinder(base, 0.1, 0.3), cylinder(upper, 0.05, 0.4));
  footprint abstract = sphere(root, )" + radius + R"();
  motion Stay() { modifies; }
}
process A : Swing on world program { A0: m_Stay; }
initial A { c = 0; b = 0; }
)";
  };
  const auto holds = run_model("ball-holds", model("0.75"));
  ASSERT_TRUE(holds->report);
  EXPECT_EQ(verdict_of(*holds->report, "abstraction/A"), VcVerdict::Proved) << listing(*holds->report);
  for (const char* radius : {"0.7015", "0.65"}) {
    const auto short_of = run_model(std::string("ball-short-") + radius, model(radius));
    ASSERT_TRUE(short_of->report);
    EXPECT_NE(verdict_of(*short_of->report, "abstraction/A"), VcVerdict::Proved) << radius << "\n" << listing(*short_of->report);
  }
  const auto refuted = run_model("ball-refuted", model("0.65"));
  ASSERT_TRUE(refuted->report);
  EXPECT_EQ(verdict_of(*refuted->report, "abstraction/A"), VcVerdict::Refuted) << listing(*refuted->report);
}

// The own-frame ball test reads the frames' factors (SymFrame::chain), here a ball's frame that reads the
// motion's start (start(c)) against the block's, which reads c: a ball placed where the orbiting block was
// at the start must hold the block over its 0.2 rad of turn (chord 0.0998, block radius 0.1): 0.25 does,
// 0.15 does not.
TEST(Soundness, ABallAtTheMotionsStartHoldsTheBlockOnlyWhenItIsLargeEnough) {
  const auto model = [](const std::string& radius) {
    return R"(
type Orbit {
  state c between -1 and 1;
  frame base = root * rotz(c) * translate(0.5, 0, 0);
  footprint own = sphere(base, 0.1);
  motion Turn() {
    modifies c;
    inv start(c) <= c && c <= start(c) + 0.2;
    post c == start(c) + 0.2;
    footprint inv = sphere(root * rotz(start(c)) * translate(0.5, 0, 0), )" + radius + R"();
    footprint = sphere(root, 0.7);
  }
}
process A : Orbit on world program { A0: m_Turn; }
initial A { c = 0.3; }
annotate A { A0: c >= 0.2 && c <= 0.4; }
)";
  };
  const auto holds = run_model("start-ball-holds", model("0.25"));
  ASSERT_TRUE(holds->report);
  EXPECT_EQ(verdict_of(*holds->report, "c1/inv-containment/A"), VcVerdict::Proved) << listing(*holds->report);
  const auto short_of = run_model("start-ball-short", model("0.15"));
  ASSERT_TRUE(short_of->report);
  EXPECT_NE(verdict_of(*short_of->report, "c1/inv-containment/A"), VcVerdict::Proved) << listing(*short_of->report);
}

// A motion that modifies nothing: the frame rule re-expresses the block's frame at the round's start
// (c -> c@start, by substitution), and the frame's factors must be substituted with its terms. Without that
// the own-frame ball test read the old variable c, which no formula of the VC reads any more, so its box
// fixed it at 0, where the block sits inside the ball: the inv and post containments were proved although
// the block at c = 0.5 lies 0.247 away from the ball's centre.
TEST(Soundness, AHeldBlockIsComparedWithTheBallWhereItReallyIs) {
  const auto run = run_model("held-orbit", R"(
type Orbit {
  state c between -1 and 1;
  frame base = root * rotz(c) * translate(0.5, 0, 0);
  footprint own = sphere(base, 0.1);
  motion Hold() { modifies; footprint = sphere(root * translate(0.5, 0, 0), 0.15); }
}
process A : Orbit on world program { A0: m_Hold; }
initial A { c = 0.5; }
annotate A { A0: c == 0.5; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  for (const char* id : {"c1/pre-containment/A", "c1/inv-containment/A", "c1/post-containment/A"})
    EXPECT_EQ(verdict_of(r, id), VcVerdict::Refuted) << id << "\n" << listing(r);
}

// The broad phase (broad_phase.h) proves a pair whose bounding boxes over all states are apart, and only
// such a pair: blocks held at x = -5 and x = 5 are proved without a box search; when B may be anywhere
// (its annotation says nothing) the boxes meet and the collision is found.
TEST(Soundness, TheBroadPhaseProvesOnlyPairsThatAreApart) {
  const std::string blocks = std::string(kBlock) + R"(
process A : Block on world program { A0: m_Stay; }
process B : Block on world program { B0: m_Stay; }
initial A { x = -5; }
initial B { x = 5; }
annotate A { A0: x == -5; }
)";
  const auto far = run_model("broad-apart", blocks + "annotate B { B0: x == 5; }\n");
  ASSERT_TRUE(far->report);
  const CollisionReport& r = *far->report;
  // Proved apart by the bounds, so not a VC at all.
  EXPECT_TRUE(testing::apart_by_broad_phase(r, "c1/pre-collision/A/B")) << listing(r);
  for (const Vc& vc : r.set.vcs) EXPECT_NE(vc.id, "c1/pre-collision/A/B");
  EXPECT_GE(r.summary.pairs_apart, 1u);
  const auto free = run_model("broad-meet", blocks + "annotate B { B0: x >= -10; }\n");
  ASSERT_TRUE(free->report);
  EXPECT_EQ(verdict_of(*free->report, "c1/pre-collision/A/B"), VcVerdict::Refuted) << listing(*free->report);
  EXPECT_FALSE(testing::apart_by_broad_phase(*free->report, "c1/pre-collision/A/B"));
}

// A pair the broad phase proves apart rests on its footprints' terms being defined, as a VC does: A's
// footprint sits at sqrt(x) - 5, apart from B at 5 for every x, but where x may be negative the term is
// undefined, and the pair is a VC again, unknown; with x >= 1 assumed it is proved apart.
TEST(Soundness, APairApartWithAnUndefinedFootprintTermIsUnknown) {
  const std::string blocks = R"(
type Rooted {
  state x between -10 and 10;
  footprint own = box(root * translate(sqrt(x) - 5, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
}
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
}
process A : Rooted on world program { A0: m_Stay; }
process B : Block on world program { B0: m_Stay; }
initial A { x = 4; }
initial B { x = 5; }
annotate B { B0: x == 5; }
)";
  const auto maybe = run_model("broad-undefined", blocks + "annotate A { A0: x >= -1; }\n");
  ASSERT_TRUE(maybe->report);
  const CollisionReport& r = *maybe->report;
  EXPECT_EQ(verdict_of(r, "c1/pre-collision/A/B"), VcVerdict::Unknown) << listing(r);
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id == "c1/pre-collision/A/B") {
      EXPECT_EQ(r.results[i].how.rfind("the footprints' bounding boxes are apart, but a state the hypotheses admit makes a "
                                       "term of A's footprint undefined", 0), 0u) << r.results[i].how;
    }
  }
  EXPECT_GE(r.summary.unknown, 1u);
  const auto defined = run_model("broad-defined", blocks + "annotate A { A0: x >= 1; }\n");
  ASSERT_TRUE(defined->report);
  EXPECT_TRUE(testing::apart_by_broad_phase(*defined->report, "c1/pre-collision/A/B")) << listing(*defined->report);
  for (const Vc& vc : defined->report->set.vcs) EXPECT_NE(vc.id, "c1/pre-collision/A/B");
}

// Vacuity is reported for the pairs the broad phase proves apart as for VCs: C's annotation contradicts
// itself, so the pre phase's hypothesis is unsatisfiable; A and B are still bounded (their conjuncts are
// satisfiable) and apart, and that pair is counted as proved vacuously.
TEST(Soundness, PairsApartInAVacuousCombinationAreCountedVacuous) {
  const auto run = run_model("broad-vacuous", std::string(kBlock) + R"(
process A : Block on world program { A0: m_Stay; }
process B : Block on world program { B0: m_Stay; }
process C : Block on world program { C0: m_Stay; }
initial A { x = -5; }
initial B { x = 5; }
initial C { x = 1; }
annotate A { A0: x == -5; }
annotate B { B0: x == 5; }
annotate C { C0: x == 1 && x == 2; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_TRUE(testing::apart_by_broad_phase(r, "c1/pre-collision/A/B")) << listing(r);
  EXPECT_GE(r.summary.pairs_apart_vacuous, 1u) << listing(r);
  EXPECT_LE(r.summary.pairs_apart_vacuous, r.summary.pairs_apart);
  bool vacuous_group = false;
  for (std::size_t g = 0; g < r.set.groups.size(); ++g)
    if (r.set.groups[g].kind == VcKind::PreCollision && r.groups[g].vacuous) vacuous_group = true;
  EXPECT_TRUE(vacuous_group);
}

// 15. "Post implies next annotation" follows the paths the communication check found: the branch that
// the tracked `mode` rules out gives no VC (it was a false refutation of A2's annotation).
TEST(Soundness, PathsThatTrackedDataRulesOutGiveNoVc) {
  const auto run = run_model("tracked-branch", std::string(kBlock) + R"(
process A : Block on world program {
  mode = 1;
  A0: m_Go(1);
  if (mode == 1) { A1: m_Stay; } else { A2: m_Stay; }
}
initial A { x = 0; }
annotate A { A0: x == 0; A1: x == 1; A2: x == 5; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdict_of(r, "c1/post-implies-next/A/A1"), VcVerdict::Proved);
  for (const Vc& vc : r.set.vcs) EXPECT_EQ(vc.id.find("A2"), std::string::npos) << vc.id;
  EXPECT_EQ(r.summary.proved, r.summary.vcs) << listing(r);
}

// Found by the oracle: a receive that takes its message in the zero-time phase in which its process
// arrived (before any round of its waiting motion) leads to the next motion point without a round, so
// the annotation there must follow from what held before the receive. Here B receives go(1) at once
// and starts Go in the initial state, where B1's annotation is false; no VC checked it.
TEST(Soundness, AReceiveBeforeAnyRoundLeadsOnInZeroTime) {
  const auto run = run_model("receive-at-once", std::string(kBlock) + R"(
process A : Block on world program { send(B, go, 1); A0: m_Stay; }
process B : Block on world program { B0: receive(m_Stay) { case go(v) => skip; } B1: m_Go(v); }
initial A { x = -5; }
initial B { x = 0; }
annotate A { A0: x == -5; }
annotate B { B0: x == 0; B1: x == 5; }
)");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(verdict_of(*run->report, "initial/B/B1"), VcVerdict::Refuted);
}

// The same after a motion: B arrives at the receive when Stay ends, and A's send is already there.
TEST(Soundness, AReceiveBeforeAnyRoundAfterAMotionLeadsOn) {
  const auto run = run_model("receive-after-motion", std::string(kBlock) + R"(
process A : Block on world program { A0: m_Stay; send(B, go, 1); A1: m_Stay; }
process B : Block on world program {
  B0: m_Stay;
  B1: receive(m_Stay) { case go(v) => skip; }
  B2: m_Go(v);
}
initial A { x = -5; }
initial B { x = 0; }
annotate A { A0: x == -5; A1: x == -5; }
annotate B { B0: x == 0; B1: x == 0; B2: x == 5; }
)");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(verdict_of(*run->report, "c1/post-implies-next/B/B2"), VcVerdict::Refuted);
}

// And only where the communication check found it: a message that always comes after a round of the
// waiting motion gives no zero-time path through the receive (it would be a false alarm on Fetch).
TEST(Soundness, AReceiveAfterARoundGivesNoZeroTimePath) {
  const auto run = run_model("receive-after-round", std::string(kBlock) + R"(
process A : Block on world program { A0: m_Stay; send(B, go, 1); A1: m_Stay; }
process B : Block on world program { B1: receive(m_Stay) { case go(v) => skip; } B2: m_Stay; }
initial A { x = -5; }
initial B { x = 0; }
annotate A { A0: x == -5; A1: x == -5; }
annotate B { B1: x == 0; B2: x == 0; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(verdict_of(r, "c1/post-implies-next/B/B2"), VcVerdict::Proved);
  for (const Vc& vc : r.set.vcs) EXPECT_NE(vc.id, "initial/B/B2") << listing(r);
  EXPECT_EQ(r.summary.proved, r.summary.vcs) << listing(r);
}

// Vacuity is reported: a combination whose annotations contradict each other proves its VCs only
// vacuously, and the report says so.
TEST(Soundness, VacuousVcsAreCountedAndWarnedAbout) {
  const auto run = run_model("vacuous", std::string(kBlock) + R"(
process A : Block on world program { A0: m_Stay; }
initial A { x = 0; }
annotate A { A0: x == 0 && x == 1; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_GT(r.summary.vacuous, 0u) << listing(r);
  bool warned = false;
  for (const std::string& w : r.summary.warnings) warned = warned || w.find("c1") != std::string::npos;
  EXPECT_TRUE(warned) << listing(r);
}

// Refutations are re-checked by the numeric evaluator in production: a real witness passes, and the
// same witness with the state moved to where the goal holds is no refutation any more.
TEST(Soundness, WitnessesAreRecheckedIndependently) {
  auto run = run_model("recheck", block_with_pre("x == 3") + R"(
process A : Block on world program { A0: m_Go(5); A1: m_Stay; }
initial A { x = 0; }
annotate A { A0: x <= 1; }
)");
  ASSERT_TRUE(run->report);
  CollisionReport& r = *run->report;
  std::size_t pre = r.set.vcs.size();
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id == "c1/precondition/A") pre = i;
  }
  ASSERT_LT(pre, r.set.vcs.size());
  ASSERT_EQ(r.results[pre].verdict, VcVerdict::Refuted) << listing(r);
  EXPECT_NE(r.results[pre].how.find("re-checked by the numeric evaluator"), std::string::npos) << r.results[pre].how;
  // Move x to 3 (the precondition holds there, the annotation x <= 1 does not): not a witness.
  std::vector<VcResult> tampered = r.results;
  ASSERT_TRUE(tampered[pre].witness);
  const auto& vars = r.set.ctx->variables();
  for (std::size_t v = 0; v < vars.size(); ++v) {
    if (vars[v].name == "A.x") tampered[pre].witness->values[v] = 3;
  }
  tampered[pre].verdict = VcVerdict::Refuted;
  recheck_witnesses(*run->checked->info, r.set, tampered, 1e-9);
  EXPECT_EQ(tampered[pre].verdict, VcVerdict::Unknown) << tampered[pre].how;
}

// The command line: a VC without a symbolic form makes the run inconclusive (exit 3), and a model with
// no VC says so instead of "every VC proved".
struct Cli {
  int status = -1;
  std::string out;
};
Cli collisions_cli(const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-soundness-cli-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << text;
  std::ostringstream out, err;
  Cli r;
  r.status = ::pgcd::cli::run({"--collisions", (dir / "model.pgcdm").string(), "--quiet"}, out, err, false);
  r.out = out.str() + err.str();
  fs::remove_all(dir);
  return r;
}

TEST(Soundness, TheCommandLineSaysUnknownAndNoVc) {
  const Cli unknown = collisions_cli("modulo", kModulo);
  EXPECT_EQ(unknown.status, 3) << unknown.out;
  EXPECT_NE(unknown.out.find("/model.pgcdm:4:40: error: A: '%' has no symbolic form\n"), std::string::npos) << unknown.out;

  const Cli none = collisions_cli("no-vc", std::string(kBlock) + R"(
process A : Block on world program { skip; }
initial A { x = 0; }
)");
  EXPECT_EQ(none.status, 0) << none.out;
  EXPECT_NE(none.out.find("the model has no VC"), std::string::npos) << none.out;
  EXPECT_EQ(none.out.find("every VC proved"), std::string::npos) << none.out;
}

}  // namespace
}  // namespace pgcd::geometry

namespace pgcd::geometry {
namespace {

// The production re-check judges a parked process too: where its last motion left it (its post, with
// start(v) at that motion's start) and what that motion did not modify. It used to skip them, so a
// witness with a parked process somewhere its program could not have left it would have passed.
TEST(WitnessRecheck, AParkedProcessIsJudgedWhereItsLastMotionLeftIt) {
  const auto run = run_model("parked-recheck", std::string(kBlock) + R"(
world { mount m = translate(0, 5, 0); }
obstacle wall = box(world, point(4, 5, 0.25), vector(0.1, 0.1, 0.5));
process A : Block on world program { A0: Go(-3); }
process B : Block on world.m program { B0: Stay; B1: Go(4); B2: Stay; }
initial A { x = 0; }
initial B { x = 0; }
annotate A { A0: x == 0; }
annotate B { B0: x == 0; B1: x == 0; B2: x == 4; }
)");
  ASSERT_TRUE(run && run->report);
  const CollisionReport& r = *run->report;
  std::size_t parked_refutations = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict != VcVerdict::Refuted) continue;
    if (r.set.vcs[i].title.find("A: parked after A0") == std::string::npos) continue;
    ++parked_refutations;
    EXPECT_NE(r.results[i].how.find("re-checked by the numeric evaluator"), std::string::npos) << r.results[i].how;
    EXPECT_EQ(r.results[i].how.find("not re-checked there"), std::string::npos) << r.results[i].how;
  }
  EXPECT_GE(parked_refutations, 3u) << listing(r);
}

}  // namespace
}  // namespace pgcd::geometry

namespace pgcd::geometry {
namespace {

// A block that wanders anywhere along x (no post).
const char* const kWanderer = R"(
type Wanderer {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
  motion Wander() { modifies x; }
}
)";

// The re-check judges the branches on the way to the annotation a post-implies-next VC speaks of: the
// refutation passes with nothing skipped, and the same witness moved to where the branch goes the
// other way is no refutation. The branches used to be named as skipped, so that witness passed.
TEST(WitnessRecheck, BranchesOnTheWayAreJudged) {
  const auto run = run_model("branch-recheck", std::string(kWanderer) + R"(
process A : Wanderer on world program { A0: Wander; if (A_x > 4) { A1: Stay; } else { A2: Stay; } }
initial A { x = 0; }
annotate A { A0: x == 0; A1: x >= 5; A2: x <= 4; }
)");
  ASSERT_TRUE(run && run->report);
  const CollisionReport& r = *run->report;
  std::size_t next = r.set.vcs.size();
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id == "c1/post-implies-next/A/A1") next = i;
  }
  ASSERT_LT(next, r.set.vcs.size()) << listing(r);
  ASSERT_EQ(r.results[next].verdict, VcVerdict::Refuted) << listing(r);
  EXPECT_NE(r.results[next].how.find("re-checked by the numeric evaluator"), std::string::npos) << r.results[next].how;
  EXPECT_EQ(r.results[next].how.find("not re-checked there"), std::string::npos) << r.results[next].how;
  EXPECT_EQ(verdict_of(r, "c1/post-implies-next/A/A2"), VcVerdict::Proved);
  // x = 3 still falsifies A1's annotation, but the program goes to A2 there: not an execution.
  std::vector<VcResult> tampered = r.results;
  ASSERT_TRUE(tampered[next].witness);
  const auto& vars = r.set.ctx->variables();
  for (std::size_t v = 0; v < vars.size(); ++v) {
    if (vars[v].name == "A.x") tampered[next].witness->values[v] = 3;
  }
  recheck_witnesses(*run->checked->info, r.set, tampered, 1e-9);
  EXPECT_EQ(tampered[next].verdict, VcVerdict::Unknown) << tampered[next].how;
  EXPECT_NE(tampered[next].how.find("the branch at line"), std::string::npos) << tampered[next].how;
}

// A branch on program data is not in the witness: named as skipped, never passed silently.
TEST(WitnessRecheck, ABranchOnProgramDataIsNamedAsSkipped) {
  const auto run = run_model("branch-data-recheck", std::string(kWanderer) + R"(
process A : Wanderer on world program { A0: Wander; receive(Stay) { case go(k) => if (k > 1) { A1: Stay; } } }
process B : Wanderer on world program { B0: Stay; send(A, go, 2); }
initial A { x = 0; }
initial B { x = 5; }
annotate A { A0: x == 0; A1: x >= 20; }
)");
  ASSERT_TRUE(run && run->report);
  const CollisionReport& r = *run->report;
  bool named = false;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict != VcVerdict::Refuted || r.set.vcs[i].kind != VcKind::PostImpliesNext) continue;
    named = named || r.results[i].how.find("a branch condition on program data (line 9)") != std::string::npos;
  }
  EXPECT_TRUE(named) << listing(r);
}

// What a parked process's annotation said about another process held when its last motion started: the
// re-check reads the witness's copies of that moment. It used to read the other process's values at the
// step (B has moved on to x = 4 by then) and named the annotation as skipped.
TEST(WitnessRecheck, AParkedAnnotationReadsTheOtherProcessThen) {
  const auto run = run_model("parked-copies-recheck", R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
  motion Go(t: scalar) { modifies x; post x == t; }
}
world { mount m = translate(0, 5, 0); }
obstacle wall = box(world, point(4, 5, 0.25), vector(0.1, 0.1, 0.5));
process A : Block on world program { A0: Go(-3); }
process B : Block on world.m program { B0: Stay; B1: Go(4); B2: Stay; }
initial A { x = 0; }
initial B { x = 0; }
annotate A { A0: x == 0 && B.x == 0; }
annotate B { B0: x == 0; B1: x == 0; B2: x == 4; }
)");
  ASSERT_TRUE(run && run->report);
  const CollisionReport& r = *run->report;
  std::size_t judged = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict != VcVerdict::Refuted) continue;
    if (r.set.vcs[i].title.find("A: parked after A0") == std::string::npos) continue;
    if (r.set.vcs[i].title.find("B2") == std::string::npos) continue;
    ++judged;
    EXPECT_EQ(r.results[i].how.find("not re-checked there"), std::string::npos) << r.results[i].how;
  }
  EXPECT_GE(judged, 1u) << listing(r);
}

}  // namespace
}  // namespace pgcd::geometry

namespace pgcd::geometry {
namespace {

// A ball that rolls along x, its inv footprint the hull of the ball at the start and at the target (the
// swept form of docs/model-language.md §4), past a wall at x = 2.
const char* const kRoller = R"(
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
obstacle wall = box(world, point(2, 0, 0.25), vector(0.1, 1, 0.5));
initial A { x = 0; }
annotate A { A0: x == 0; A1: x == 4; }
)";

// The re-check of `vc` with a witness at A.x = 2 (started at 0) and `point`: how it judged it.
VcResult recheck_at(const Run& run, const std::string& vc, const Point3& point) {
  const CollisionReport& r = *run.report;
  std::vector<VcResult> results = r.results;
  std::size_t at = r.set.vcs.size();
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i)
    if (r.set.vcs[i].id == vc) at = i;
  EXPECT_LT(at, r.set.vcs.size()) << vc << "\n" << listing(r);
  if (at == r.set.vcs.size()) return {};
  VcWitness w;
  const auto& vars = r.set.ctx->variables();
  w.values.assign(vars.size(), 0.0);
  for (std::size_t v = 0; v < vars.size(); ++v) {
    if (vars[v].name == "A.x") w.values[v] = 2;
    if (vars[v].name == "A.x@start") w.values[v] = 0;
  }
  w.state = {{"A.x", 2}, {"A.x@start", 0}};
  w.point = point;
  results[at].verdict = VcVerdict::Refuted;
  results[at].how = "a witness given by the test";
  results[at].witness = w;
  recheck_witnesses(*run.checked->info, r.set, results, 1e-9);
  return results[at];
}

// A witness point in a hull footprint is judged (hull_membership.h): the witness re-check used to name
// it as skipped ("a hull has no numeric membership") and let any such refutation stand. The discharge
// leaves these VCs unknown (a hull has no membership formula), so the witnesses are given here.
TEST(WitnessRecheck, AWitnessPointInAHullIsJudged) {
  const auto run = run_model("hull-recheck", kRoller);
  ASSERT_TRUE(run && run->report);
  EXPECT_EQ(verdict_of(*run->report, "c1/inv-collision/A/wall"), VcVerdict::Unknown);
  // Between the two balls, in neither of them but in their hull, and in the wall: a real collision.
  const VcResult real = recheck_at(*run, "c1/inv-collision/A/wall", {2, 0.2, 0.3});
  EXPECT_EQ(real.verdict, VcVerdict::Refuted) << real.how;
  EXPECT_NE(real.how.find("re-checked by the numeric evaluator"), std::string::npos) << real.how;
  EXPECT_EQ(real.how.find("not re-checked there"), std::string::npos) << real.how;
  // In the wall, but beside the hull: no collision, no refutation.
  const VcResult beside = recheck_at(*run, "c1/inv-collision/A/wall", {2, 0.5, 0.25});
  EXPECT_EQ(beside.verdict, VcVerdict::Unknown) << beside.how;
  EXPECT_NE(beside.how.find("the witness point is not in A's footprint"), std::string::npos) << beside.how;
  // Containment: a point of the ball at x = 2 claimed outside the hull, which holds it.
  const VcResult inside = recheck_at(*run, "c1/inv-containment/A", {2, 0.1, 0.25});
  EXPECT_EQ(inside.verdict, VcVerdict::Unknown) << inside.how;
  EXPECT_NE(inside.how.find("inside the outer footprint"), std::string::npos) << inside.how;
}

}  // namespace
}  // namespace pgcd::geometry
