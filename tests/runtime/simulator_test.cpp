// pgcd-run end to end: small models whose runs have one right outcome (a collision at a known time, a
// deadlock, a payload shifted between frames, exact durations), through the command line as a user runs it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pgcd/cli/run.h"
#include "pgcd/cli/run_simulator.h"

namespace pgcd::runtime {
namespace {

struct RunResult {
  int status = -1;
  std::string out, err;
  nlohmann::json json;
};

RunResult pgcd_run(const std::string& name, const std::string& model, std::vector<std::string> extra = {}) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-run-test-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << model;
  std::vector<std::string> args{(dir / "model.pgcdm").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::ostringstream out, err;
  RunResult r;
  r.status = cli::run_simulator(args, out, err);
  r.out = out.str();
  r.err = err.str();
  if (std::find(extra.begin(), extra.end(), "--json") != extra.end() && !r.out.empty()) r.json = nlohmann::json::parse(r.out);
  fs::remove_all(dir);
  return r;
}

// A block on the floor that moves along x: Go(t) ends at x == t, Hop(d) moves it by d.
const char* const kBlock = R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
  motion Go(t: scalar) { modifies x; post x == t; }
  motion Hop(d: scalar) { modifies x; post x == start(x) + d; }
  motion Wait(d: scalar) { modifies; duration d; }
}
)";

TEST(Simulator, ABlockDrivesIntoAWallAndTheRunStopsThere) {
  const RunResult r = pgcd_run("wall", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(5); }
initial A { x = 0; }
obstacle wall = box(world, point(3, 0, 0.25), vector(0.1, 1, 0.25));
)", {"--json"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  ASSERT_EQ(r.json["violations"].size(), 1u) << r.out;
  const auto& v = r.json["violations"][0];
  EXPECT_EQ(v["check"], "collision");
  EXPECT_EQ(v["components"], (std::vector<std::string>{"A", "wall"}));
  // The block (half-width 0.25) meets the wall (3 - 0.1) when x reaches 2.65: at t = 2.65 / 5 = 0.53.
  EXPECT_NEAR(v["t"].get<double>(), 0.53, 0.011) << v;
  EXPECT_NEAR(v["state"]["A.x"].get<double>(), 2.65, 0.06) << v;
}

TEST(Simulator, ABlockThatStopsShortOfTheWallEndsTheRunCleanly) {
  const RunResult r = pgcd_run("short", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(2); A1: Hop(0.5); }
initial A { x = 0; }
obstacle wall = box(world, point(3, 0, 0.25), vector(0.1, 1, 0.25));
)", {"--json"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.json["status"], "completed") << r.out;
  EXPECT_TRUE(r.json["violations"].empty()) << r.out;
  EXPECT_NEAR(r.json["final_state"]["A.x"].get<double>(), 2.5, 1e-6) << r.out;
  EXPECT_EQ(r.json["end_time"], "2");
}

TEST(Simulator, AViolatedPreconditionIsReportedAtTheMotionStart) {
  const RunResult r = pgcd_run("pre", R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; pre x <= 1; post x == t; }
}
process A : Block on world program { A0: Go(2); A1: Go(3); }
initial A { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  ASSERT_EQ(r.json["violations"].size(), 1u) << r.out;
  EXPECT_EQ(r.json["violations"][0]["check"], "pre");
  EXPECT_EQ(r.json["violations"][0]["time"], "1");
}

TEST(Simulator, AFalseAnnotationIsReported) {
  const RunResult r = pgcd_run("annotation", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(2); A1: Stay; }
initial A { x = 0; }
annotate A { A0: x == 0; A1: x == 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  ASSERT_FALSE(r.json["violations"].empty()) << r.out;
  EXPECT_EQ(r.json["violations"][0]["check"], "annotation");
  EXPECT_NE(r.json["violations"][0]["message"].get<std::string>().find("A1"), std::string::npos);
}

// --keep-going --until: violations found before the stop still make the run a violation (exit 1). It
// exited 0 as "until-reached" (found by the runtime oracle, tests/oracle/run_oracle.h).
TEST(Simulator, KeepGoingUntilAfterAViolationExitsOne) {
  const RunResult r = pgcd_run("keep-going-until", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(5); }
initial A { x = 0; }
obstacle wall = box(world, point(3, 0, 0.25), vector(0.1, 1, 0.25));
)", {"--json", "--keep-going", "--until", "4"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(r.json["status"], "violation") << r.out;
  EXPECT_FALSE(r.json["violations"].empty()) << r.out;
}

TEST(Simulator, ADeadlockAtRunTimeListsEveryProcess) {
  // Crossed sends: each waits for the other to receive.
  const RunResult r = pgcd_run("deadlock", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(1); send(B, ping, 0); A1: receive(Stay) { case pong() => skip; } }
process B : Block on world.m program { send(A, pong, 0); B0: receive(Stay) { case ping() => skip; } }
world { mount m = translate(0, 5, 0); }
initial A { x = 0; }
initial B { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(r.json["status"], "deadlock") << r.out;
  // B is blocked at its send from the start, so no round can start (maximal progress): A never moves.
  EXPECT_EQ(r.json["end_time"], "0") << r.out;
  ASSERT_EQ(r.json["deadlocked"].size(), 2u) << r.out;
  EXPECT_EQ(r.json["deadlocked"][0]["status"], "in-motion") << r.out;
  EXPECT_EQ(r.json["deadlocked"][1]["status"], "send-blocked") << r.out;
}

// Receives that nothing can serve: time passes for ever and nothing changes. The run says so and stops.
TEST(Simulator, WaitingForeverIsReportedAndTheRunStops) {
  const RunResult r = pgcd_run("idle", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(1); A1: receive(Stay) { case go() => skip; } }
initial A { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(r.json["status"], "idle-forever") << r.out;
  EXPECT_NE(r.json["message"].get<std::string>().find("since t=1:"), std::string::npos) << r.out;
}

// A point sent from A (on the world) to B (mounted 5 m along x) arrives in B's frame: Pnt(6, 0, 0) in
// the world is Pnt(1, 0, 0) for B, and B drives to its x coordinate.
TEST(Simulator, APointPayloadIsShiftedIntoTheReceiversFrame) {
  const RunResult r = pgcd_run("payload", std::string(kBlock) + R"(
world { mount m = translate(5, 0, 0); }
process A : Block on world program { send(B, goal, Pnt(6, 0, 0)); }
process B : Block on world.m program { B0: receive(Stay) { case goal(p) => { B1: Go(p.x); } } }
initial A { x = -3; }
initial B { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NEAR(r.json["final_state"]["B.x"].get<double>(), 1.0, 1e-6) << r.out;
}

// Three thirds end at exactly 1, when B's send meets A's receive (SEMANTICS §3, durations).
TEST(Simulator, DurationsAddUpExactly) {
  const RunResult r = pgcd_run("durations", std::string(kBlock) + R"(
world { mount m = translate(0, 5, 0); }
process A : Block on world program { Wait(1/3); Wait(1/3); Wait(1/3); A0: receive(Stay) { case ping() => skip; } }
process B : Block on world.m program { Wait(1); send(A, ping, 0); }
initial A { x = 0; }
initial B { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  bool sent_at_one = false;
  for (const auto& e : r.json["events"]) {
    if (e["process"] == "B" && e["what"].get<std::string>().find("receives ping") != std::string::npos) sent_at_one = e["time"] == "1";
  }
  EXPECT_TRUE(sent_at_one) << r.out;
  EXPECT_EQ(r.json["end_time"], "1");
}

// A loop on the physical state runs as many rounds as the concrete values say.
TEST(Simulator, ABranchOnThePhysicalStateFollowsTheConcreteValues) {
  const RunResult r = pgcd_run("loop", std::string(kBlock) + R"(
process A : Block on world program { while (A_x < 3) { A0: Hop(1); } }
initial A { x = 0; }
)", {"--json"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NEAR(r.json["final_state"]["A.x"].get<double>(), 3.0, 1e-6) << r.out;
  EXPECT_EQ(r.json["end_time"], "3");
}

// --until inside a motion stops the run at that time, not at the end of the step.
TEST(Simulator, UntilStopsInsideAStep) {
  const RunResult r = pgcd_run("until", std::string(kBlock) + R"(
process A : Block on world program { A0: Go(2); A1: Go(4); }
initial A { x = 0; }
)", {"--json", "--until", "1.5"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(r.json["status"], "until-reached") << r.out;
  EXPECT_EQ(r.json["end_time"], "1.5") << r.out;
  EXPECT_NEAR(r.json["final_state"]["A.x"].get<double>(), 3.0, 1e-9) << r.out;
}

// A directory is no model (it used to read as an empty one, which ran and "completed").
TEST(Simulator, ADirectoryIsNoModel) {
  std::ostringstream out, err;
  EXPECT_EQ(cli::run_simulator({std::filesystem::temp_directory_path().string()}, out, err), 2);
  EXPECT_NE(err.str().find("Is a directory"), std::string::npos) << err.str();
}

TEST(Simulator, UsageErrorsExitTwo) {
  const RunResult dt = pgcd_run("dt", std::string(kBlock) + "process A : Block on world program { Stay; }\n", {"--dt", "0"});
  EXPECT_EQ(dt.status, 2);
  EXPECT_NE(dt.err.find("--dt must be a positive number"), std::string::npos) << dt.err;
  // In-process (as here) the ROS backend has no pgcd-run program to start as its nodes: it must refuse,
  // not start this test binary once per process (it did, and the test ran itself again).
  const RunResult ros = pgcd_run("ros", std::string(kBlock) + "process A : Block on world program { Stay; }\n", {"--backend", "ros"});
  EXPECT_EQ(ros.status, 2);
  EXPECT_NE(ros.err.find("run it as pgcd-run"), std::string::npos) << ros.err;
  const RunResult bad = pgcd_run("bad", "type T {\n", {});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("model.pgcdm:"), std::string::npos) << bad.err;
}

// A program that reads a variable it never assigned cannot run: an input error at its place.
TEST(Simulator, AnUnassignedVariableIsAnInputErrorAtItsPlace) {
  const RunResult r = pgcd_run("unassigned", std::string(kBlock) + R"(
process A : Block on world program { if (k > 1) { A0: Stay; } }
initial A { x = 0; }
)");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("'k' has no value here"), std::string::npos) << r.err;
}

// A trajectory is the motion's behaviour: this one overshoots to x = 4.5 and comes back to 2, so it meets
// the wall at 3.5 that the straight way to 2 never reaches.
TEST(Simulator, ATrajectoryIsFollowedAndJudgedAtEverySample) {
  const std::string model = R"(
type Swinger {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; post x == t; }
  motion Swing(t: scalar) { modifies x; post x == t; trajectory x(s) = start(x) + (t - start(x)) * s + 5 * sin(pi * s); }
}
obstacle wall = box(world, point(3.5, 0, 0.25), vector(0.1, 1, 0.25));
initial A { x = 0; }
)";
  const RunResult straight = pgcd_run("straight", model + "process A : Swinger on world program { A0: Go(2); }\n", {"--json"});
  EXPECT_EQ(straight.status, 0) << straight.out << straight.err;
  const RunResult swing = pgcd_run("swing", model + "process A : Swinger on world program { A0: Swing(2); }\n", {"--json"});
  EXPECT_EQ(swing.status, 1) << swing.out << swing.err;
  ASSERT_EQ(swing.json["violations"].size(), 1u) << swing.out;
  EXPECT_EQ(swing.json["violations"][0]["check"], "collision");
  // x(s) = 2s + 5 sin(pi s) reaches 3.15 (the block's edge at the wall's face 3.4) near s = 0.17.
  EXPECT_GT(swing.json["violations"][0]["t"].get<double>(), 0.1) << swing.out;
  EXPECT_LT(swing.json["violations"][0]["t"].get<double>(), 0.3) << swing.out;
}

// --replay follows pgcd-mc's deadlock trace. With Go(1) the branch the trace takes is the one the data
// take, and the run ends in the same deadlock; with Go(0.2) the data take the other branch, and the run
// says which step of the trace cannot be followed.
TEST(Simulator, ReplayFollowsTheVerifiersTraceOrSaysWhereItCannot) {
  namespace fs = std::filesystem;
  for (const char* go : {"1", "0.2"}) {
    SCOPED_TRACE(go);
    const std::string model = std::string(kBlock) + R"(
world { mount m = translate(0, 5, 0); }
process A : Block on world program { A0: Go()" + go + R"(); if (A_x > 0.5) { send(B, ping, 0); } A1: receive(Stay) { case pong() => skip; } }
process B : Block on world.m program { B0: Go(2); send(A, pong, 0); B1: receive(Stay) { case ping() => skip; } }
initial A { x = 0; }
initial B { x = 0; }
)";
    const fs::path dir = fs::temp_directory_path() / ("pgcd-run-replay-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "model.pgcdm") << model;
    std::ostringstream trace, ignored;
    ASSERT_EQ(cli::run({"--deadlock", (dir / "model.pgcdm").string(), "--json"}, trace, ignored, false), 1) << trace.str();
    std::ofstream(dir / "trace.json") << trace.str();
    std::ostringstream out, err;
    const int status = cli::run_simulator({(dir / "model.pgcdm").string(), "--replay", (dir / "trace.json").string(), "--json"}, out, err);
    const nlohmann::json r = nlohmann::json::parse(out.str());
    fs::remove_all(dir);
    if (std::string(go) == "1") {
      EXPECT_EQ(status, 1) << out.str() << err.str();
      EXPECT_EQ(r["status"], "deadlock") << out.str();
      EXPECT_NE(r["message"].get<std::string>().find("end in the deadlock"), std::string::npos) << out.str();
    } else {
      EXPECT_EQ(status, 3) << out.str() << err.str();
      EXPECT_EQ(r["status"], "replay-diverged") << out.str();
      EXPECT_NE(r["message"].get<std::string>().find("if (A_x > 0.5) -> true) cannot be taken"), std::string::npos) << out.str();
    }
  }
  const RunResult bad = pgcd_run("replay-bad", std::string(kBlock) + "process A : Block on world program { Stay; }\n",
                                 {"--replay", "/nonexistent/trace.json"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--replay /nonexistent/trace.json: cannot read the file"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace pgcd::runtime
