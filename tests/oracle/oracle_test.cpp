// Tests of the semantic oracle itself: it must find the violations that a model really has (collisions,
// obstacles, parked children carried into a wall, connected inputs, wrong annotations, pres) and none on
// models that are safe, and every random model must load. The comparison with pgcd-mc is the ctest
// oracle_short (CMakeLists.txt) and bench/oracle/run.sh.
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "model_generator.h"
#include "oracle.h"

namespace pgcd::oracle {
namespace {

namespace fs = std::filesystem;

std::string write_model(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "pgcd-oracle-tests";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".pgcdm");
  std::ofstream(p) << text;
  return p.string();
}

// Runs n executions; returns the robust violations' kinds, in order.
std::vector<std::string> robust_kinds(const std::string& name, const std::string& text, int n = 6) {
  std::string error;
  auto o = Oracle::load(write_model(name, text), &error);
  EXPECT_TRUE(o) << error;
  if (!o) return {};
  std::mt19937_64 rng(7);
  OracleOptions opt;
  std::vector<std::string> kinds;
  for (int i = 0; i < n; ++i) {
    const ExecutionResult r = o->execute(rng, opt);
    EXPECT_NE(r.end, ExecutionResult::End::Unsupported) << r.end_reason;
    EXPECT_NE(r.end, ExecutionResult::End::Stuck) << r.end_reason;
    for (const auto& v : r.violations)
      if (v.robust) kinds.push_back(v.kind);
  }
  return kinds;
}

const char* kMover = R"(
type Mover {
  state x between -5 and 5;
  state y between -5 and 5;
  frame pose = root * translate(x, y, 0);
  mount top = root * translate(x, y, 0.2);
  footprint own = box(pose, point(0, 0, 0.1), vector(0.2, 0.2, 0.1));
  motion Stay() { modifies; }
  motion Go(tx: scalar, ty: scalar) {
    modifies x, y;
    inv min(start(x), tx) <= x && x <= max(start(x), tx) && min(start(y), ty) <= y && y <= max(start(y), ty);
    post x == tx && y == ty;
  }
}
)";

TEST(Oracle, SafeLanesShowNothing) {
  const std::string m = std::string(kMover) + R"(
process A : Mover on world program { A0: Go(2, 0); A1: Go(-2, 0); }
process B : Mover on world program { B0: Go(-2, 3); }
initial A { x = 0; y = 0; }
initial B { x = 0; y = 3; }
annotate A { A0: x == 0 && y == 0; A1: x == 2 && y == 0; }
annotate B { B0: x == 0 && y == 3; }
)";
  EXPECT_TRUE(robust_kinds("safe", m).empty());
}

TEST(Oracle, CrossingPathsCollide) {
  const std::string m = std::string(kMover) + R"(
process A : Mover on world program { A0: Go(0, 2); }
process B : Mover on world program { B0: Go(0, -2); }
initial A { x = 0; y = -2; }
initial B { x = 0; y = 2; }
)";
  const auto k = robust_kinds("crossing", m, 12);
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k[0], "collision");
}

TEST(Oracle, WrongAnnotationAndPre) {
  const std::string m = std::string(kMover) + R"(
type Picky extends Mover { motion Near(tx: scalar) { modifies x; pre x >= tx; post x == tx; } }
process A : Picky on world program { A0: Go(1, 0); A1: Near(2); }
process B : Mover on world program { B0: Go(0, 3); }
initial A { x = 0; y = 0; }
initial B { x = 0; y = 3; }
annotate A { A1: x == 1.5; }
)";
  const auto k = robust_kinds("annotation", m, 2);
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k[0], "annotation");
}

// A parked child keeps its own state while its parent carries it (SEMANTICS §3): into a wall here.
TEST(Oracle, ParkedChildIsCarried) {
  const std::string m = std::string(kMover) + R"(
type Arm {
  state a between -2 and 2;
  frame link = root * rotz(a);
  footprint own = box(link, point(0.4, 0, 0.05), vector(0.4, 0.02, 0.05));
  motion Idle() { modifies; }
  motion Swing(phi: scalar) { modifies a; post a == phi; }
}
process A : Mover on world program { send(R, go, 0); A0: receive(Stay) { case done() => skip; } A1: Go(3, 0); }
process R : Arm on A.top program { R0: receive(Idle) { case go(v) => skip; } R1: Swing(v); send(A, done, 0); }
touching A, R;
initial A { x = 0; y = 0; }
initial R { a = 1.5; }
obstacle Wall = box(world, point(3.6, 0, 0.25), vector(0.1, 0.5, 0.2));
)";
  const auto k = robust_kinds("parked", m, 3);
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k[0], "obstacle");
}

// A connected input equals its source at every moment: the footprint that reads it grows with it.
TEST(Oracle, ConnectedInputFollowsItsSource) {
  const std::string m = std::string(kMover) + R"(
type Wide extends Mover {
  input w;
  footprint own = box(pose, point(0, 0, 0.1), vector(0.2 + w, 0.2, 0.1));
}
type Dial { state d between 0 and 3; footprint own = sphere(root * translate(0, 10, 0), 0.1); motion Set(v: scalar) { modifies d; post d == v; } }
process A : Wide on world program { A0: Go(0, 0); }
process B : Mover on world program { B0: Go(2, 0); }
process D : Dial on world program { D0: Set(2); }
connect D.d to A.w;
initial A { x = 0; y = 0; }
initial B { x = 2; y = 0; }
initial D { d = 0; }
)";
  const auto k = robust_kinds("connect", m, 3);
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k[0], "collision");
}

// A point sent between processes at different places is shifted to the receiver's frame.
TEST(Oracle, PayloadPointsAreShifted) {
  const std::string m = std::string(kMover) + R"(
type PointMover extends Mover {
  motion GoP(p: point) { modifies x, y; post x == xcoord(p, root) && y == ycoord(p, root); }
}
world { mount m0 = translate(0, 3, 0) * rotz(pi / 2); }
process A : PointMover on world program { send(B, go, Pnt(1, 3, 0)); A0: receive(Stay) { case done() => skip; } }
process B : PointMover on world.m0 program { B0: receive(Stay) { case go(p) => skip; } B1: GoP(p); send(A, done, 0); B2: Stay; }
initial A { x = 0; y = 0; }
initial B { x = 0; y = 0; }
annotate B { B2: abs(x - 0) <= 1e-9 && abs(y + 1) <= 1e-9; }
)";
  EXPECT_TRUE(robust_kinds("shift", m, 2).empty());
}

// Durations (SEMANTICS §3): B's 3-unit drive spans three 1-unit moves of A; only while B is half-way
// does it stand where A's lane crosses it. An oracle that saw B at its start or at its end in every
// step would find nothing.
TEST(Oracle, AMotionInProgressIsSeenMidWay) {
  const std::string m = std::string(kMover) + R"(
type Slow extends Mover { motion Drive(tx: scalar) { modifies x; duration 3; inv min(start(x), tx) <= x && x <= max(start(x), tx); post x == tx; } }
process A : Mover on world program { A0: Go(0, 0); A1: Go(0, 2); A2: Go(0, 0); }
process B : Slow on world program { B0: Drive(4); }
initial A { x = 0; y = 0.3; }
initial B { x = -4; y = 1; }
)";
  const auto k = robust_kinds("durations", m, 12);
  ASSERT_FALSE(k.empty());
  EXPECT_EQ(k[0], "collision");
}

// And the timeline itself: with a 3-unit drive and three 1-unit moves the execution has three steps.
TEST(Oracle, DurationsMakeTheSteps) {
  std::string error;
  const std::string m = std::string(kMover) + R"(
type Slow extends Mover { motion Drive(tx: scalar) { modifies x; duration 3; inv min(start(x), tx) <= x && x <= max(start(x), tx); post x == tx; } }
process A : Mover on world program { A0: Go(0, 4); A1: Go(0, 5); A2: Go(0, 4); }
process B : Slow on world program { B0: Drive(4); }
initial A { x = 0; y = 3; }
initial B { x = -4; y = -3; }
)";
  auto o = Oracle::load(write_model("durations-steps", m), &error);
  ASSERT_TRUE(o) << error;
  std::mt19937_64 rng(3);
  const ExecutionResult r = o->execute(rng, OracleOptions{});
  EXPECT_EQ(r.end, ExecutionResult::End::Terminated) << r.end_reason;
  EXPECT_EQ(r.rounds, 3);
  EXPECT_TRUE(r.violations.empty());
}

TEST(Oracle, RandomModelsLoad) {
  int rejected = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    std::string features;
    const std::string text = generate_model(seed, &features);
    std::string error;
    auto o = Oracle::load(write_model("random-" + std::to_string(seed), text), &error);
    if (!o) {
      ++rejected;
      ADD_FAILURE() << "seed " << seed << " (" << features << "):\n" << error << "\n" << text;
    }
  }
  EXPECT_EQ(rejected, 0);
}

}  // namespace
}  // namespace pgcd::oracle
