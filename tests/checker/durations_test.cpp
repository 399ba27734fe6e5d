// Motion durations (SEMANTICS §3 "Durations"): exact rational time, motions in
// progress across steps, waiting motions interrupted, start/end flags per combination entry, the time
// of every trace step. Each model is checked through the command line (`--deadlock MODEL --json`).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "pgcd/cli/run.h"

namespace {

using nlohmann::json;

struct Result {
  int status = -1;
  json j;
  std::string err;
};

// A type whose motions take 1 (Idle, Step), 3 (Wait3) and t (Wait) time units.
const char* const kType = R"(
type T {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Idle() { modifies; }
  motion Step() { modifies; }
  motion Wait3() { modifies; duration 3; }
  motion Wait(t: scalar) { modifies; duration t; }
}
)";

Result check(const std::string& name, const std::string& model, const std::string& command = "--deadlock") {
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("pgcd-durations-" + name + "-" + std::to_string(::getpid()) + ".pgcdm");
  std::ofstream(path) << kType << model;
  std::ostringstream out, err;
  Result r;
  r.status = pgcd::cli::run({command, path.string(), "--json", "--quiet"}, out, err, false);
  r.err = err.str();
  fs::remove(path);
  try {
    r.j = json::parse(out.str());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "no JSON: " << e.what() << "\n" << out.str() << r.err;
  }
  return r;
}

// "label:motion:flags" per entry, flags "s" (starts), "e" (ends), for each combination in discovery order.
std::vector<std::string> combinations(const json& j) {
  std::vector<std::string> out;
  for (const auto& k : j["discovery_order"]) {
    std::string c;
    for (const auto& e : j["combinations"][k.get<std::size_t>()]) {
      if (!c.empty()) c += " | ";
      c += (e["label"].is_null() ? std::string("-") : e["label"].get<std::string>()) + ":" +
           (e["motion"].is_null() ? std::string("parked") : e["motion"].get<std::string>()) + ":" +
           (e["starts"].get<bool>() ? "s" : "") + (e["ends"].get<bool>() ? "e" : "");
    }
    out.push_back(c);
  }
  return out;
}

// A sends after one 3-unit motion; B makes three 1-unit steps and then receives; C waits for B. In
// time, B reaches its receive when A's motion ends: no deadlock. With unit rounds, or a 2-unit motion,
// A sends while B is still stepping, and nobody can move.
std::string relay(const std::string& a_motion) {
  return R"(
process A : T on world program { A0: )" + a_motion + R"(; send(B, go, 1); }
process B : T on world program {
  B0: Step; B1: Step; B2: Step;
  B3: receive(Idle) { case go(v) => skip; }
  send(C, done, 1);
}
process C : T on world program { C0: receive(Idle) { case done(v) => skip; } }
)";
}

TEST(Durations, TheRightDurationRemovesADeadlock) {
  const Result r = check("relay3", relay("Wait3"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.j["verdict"], "ok");
  EXPECT_TRUE(r.j["timed"].get<bool>());
}

TEST(Durations, AWrongDurationBringsItBack) {
  for (const std::string motion : {"Wait(2)", "Step"}) {
    const Result r = check("relay2", relay(motion));
    EXPECT_EQ(r.status, 1) << motion << "\n" << r.err;
    ASSERT_EQ(r.j["verdict"], "deadlock") << motion;
    // A's send is the last step, at the time A's motion ended.
    const json& last = r.j["trace"].back();
    EXPECT_EQ(last["kind"], "round") << motion;
    EXPECT_EQ(r.j["trace"].front()["time"], "0");
    EXPECT_EQ(last["time"], motion == "Step" ? "0" : "1") << motion;
  }
}

// A 3-unit motion of C spans three 1-unit motions of A: it starts, continues and ends.
TEST(Durations, AMotionInProgressAcrossStepsOfAnother) {
  const Result r = check("across", R"(
process C : T on world program { C0: Wait3; send(A, ready, 1); C1: Idle; }
process A : T on world program {
  A0: Step; A1: Step; A2: Step;
  A3: receive(Idle) { case ready(v) => skip; }
  A4: Step;
}
)");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(combinations(r.j), (std::vector<std::string>{"C0:Wait3:s | A0:Step:se", "C0:Wait3: | A1:Step:se",
                                                         "C0:Wait3:e | A2:Step:se", "C1:Idle:se | A4:Step:se"}));
}

// B waits in a receive while A's half-unit motion runs: the step lasts 0.5, B's waiting motion is
// interrupted, and the rendezvous happens at time 0.5.
TEST(Durations, AWaitingMotionIsInterruptedMidStep) {
  const Result r = check("interrupted", R"(
process A : T on world program { A0: Wait(0.5); send(B, go, 1); A1: Step; }
process B : T on world program { B0: receive(Idle) { case go(v) => skip; } B1: Step; }
)");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(combinations(r.j), (std::vector<std::string>{"A0:Wait:se | B0:Idle:se", "A1:Step:se | B1:Step:se"}));
}

// 0.1 then 0.2 ends exactly when 0.3 does (in doubles 0.1 + 0.2 > 0.3, and B's send would find A
// still moving: a deadlock).
TEST(Durations, RationalTimeIsExact) {
  const std::string model = R"(
process A : T on world program { A0: Wait(0.1); A1: Wait(0.2); A2: receive(Idle) { case go(v) => skip; } }
process B : T on world program { B0: Wait(0.3); send(A, go, 1); }
)";
  const Result r = check("exact", model);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.j["verdict"], "ok");
  EXPECT_EQ(combinations(r.j), (std::vector<std::string>{"A0:Wait:se | B0:Wait:s", "A1:Wait:se | B0:Wait:e"}));
}

// Three thirds end exactly when 1 does, and two half turns when a whole one does: a duration without
// a finite decimal is the simplest fraction near its double, or the double's exact value when it has
// none (the shortest decimal of 1/3 summed three times was 0.9999999999999999, and B's send found A
// still moving: a false deadlock).
TEST(Durations, ThirdsAndHalfTurnsAddUpExactly) {
  const Result thirds = check("three-thirds", R"(
process A : T on world program { A0: Wait(1/3); A1: Wait(1/3); A2: Wait(1/3); send(B, go, 1); }
process B : T on world program { B0: Wait(1); B1: receive(Idle) { case go(v) => skip; } }
)");
  EXPECT_EQ(thirds.status, 0) << thirds.err;
  EXPECT_EQ(thirds.j["verdict"], "ok");
  const Result sevenths = check("sevenths", R"(
process A : T on world program { A0: Wait(2/7); A1: Wait(2/7); A2: receive(Idle) { case go(v) => skip; } }
process B : T on world program { B0: Wait(4/7); send(A, go, 1); }
)");
  EXPECT_EQ(sevenths.status, 0) << sevenths.err;
  EXPECT_EQ(sevenths.j["verdict"], "ok");
  // Durations of pi, from the motions' own declarations (a program does not know pi).
  const Result turns = check("half-turns", R"(
type R {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Idle() { modifies; }
  motion HalfTurn() { modifies; duration pi / 2; }
  motion Turn() { modifies; duration pi; }
}
process A : R on world program { A0: HalfTurn; A1: HalfTurn; A2: receive(Idle) { case go(v) => skip; } }
process B : R on world program { B0: Turn; send(A, go, 1); }
)");
  EXPECT_EQ(turns.status, 0) << turns.err;
  EXPECT_EQ(turns.j["verdict"], "ok");
}

// Unit durations written out are today's rounds: no flags, no time, the same combinations.
TEST(Durations, DurationOneIsARound) {
  const Result r = check("unit", R"(
type U { state x between 0 and 1; footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25)); motion M() { modifies; duration 1; } motion Idle() { modifies; } }
process A : U on world program { A0: M; send(B, go, 1); A1: M; }
process B : U on world program { B0: receive(Idle) { case go(v) => skip; } B1: M; }
)");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(r.j["timed"].get<bool>());
  EXPECT_EQ(combinations(r.j), (std::vector<std::string>{"A0:M:se | B0:Idle:se", "A1:M:se | B1:M:se"}));
}

TEST(Durations, ADurationOfUntrackedDataIsAnInputError) {
  const Result r = check("untracked", R"(
process A : T on world program { A0: Wait(A_x); }
)");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("duration of motion 'Wait'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'A_x'"), std::string::npos) << r.err;
}

TEST(Durations, IntervalsAndNonPositiveDurationsAreInputErrors) {
  const Result interval = check("interval", R"(
type V { state x between 0 and 1; footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25)); motion M() { modifies; duration between 1 and 2; } }
process A : V on world program { A0: M; }
)");
  EXPECT_EQ(interval.status, 2);
  EXPECT_NE(interval.err.find("duration between"), std::string::npos) << interval.err;
  const Result zero = check("zero", R"(
type V { state x between 0 and 1; footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25)); motion M() { modifies; duration 0; } }
process A : V on world program { A0: M; }
)");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.err.find("positive"), std::string::npos) << zero.err;
  const Result state = check("state", R"(
type V { state x between 0 and 1; footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25)); motion M() { modifies; duration x + 1; } }
process A : V on world program { A0: M; }
)");
  EXPECT_EQ(state.status, 2);
  EXPECT_NE(state.err.find("duration of motion 'M' reads"), std::string::npos) << state.err;
}

// A negative argument makes no duration: the search stops, unknown, saying which motion.
TEST(Durations, ANonPositiveDurationAtRunTimeIsUnknown) {
  const Result r = check("negative", R"(
process A : T on world program { t = -1; A0: Wait(t); }
)");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.j["verdict"], "unknown");
  EXPECT_NE(r.j["reason"].get<std::string>().find("duration of motion 'Wait'"), std::string::npos) << r.j.dump();
}

// With durations a step may cut a waiting motion short (here at 0.5) or stretch it: its post need not
// hold at the step's end. A waiting motion that moves makes those steps' VCs unknown; Idle (it moves
// nothing) is fine.
TEST(Durations, AWaitingMotionThatMovesIsNotReadAsWhole) {
  const Result r = check("waiting-moves", R"(
type M {
  state y between -10 and 10;
  footprint own = box(root * translate(0, y, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Hover() { modifies y; inv y >= 4 && y <= 6; post y == 5; }
  motion Step() { modifies; }
}
process A : T on world program { A0: Wait(0.5); send(B, go, 1); A1: Step; }
process B : M on world program { B0: receive(Hover) { case go(v) => skip; } B1: Step; }
initial A { x = 0; }
initial B { y = 5; }
annotate B { B0: y == 5; B1: y == 5; }
)", "--collisions");
  EXPECT_EQ(r.status, 3) << r.err << r.j.dump();
  // Said once, at B's receive statement (line 18 of the file after kType, column 38).
  const std::string file =
      (std::filesystem::temp_directory_path() / ("pgcd-durations-waiting-moves-" + std::to_string(::getpid()) + ".pgcdm"))
          .string();
  int said = 0;
  for (const auto& e : r.j["errors"]) {
    if (e["message"].get<std::string>().find("B: the waiting motion Hover modifies the state") != 0) continue;
    ++said;
    EXPECT_EQ(e["file"], file) << e.dump();
    EXPECT_EQ(e["line"], 18) << e.dump();
    EXPECT_EQ(e["col"], 38) << e.dump();
  }
  EXPECT_EQ(said, 1) << r.j.dump();
}

// With every duration written as 1 the paper's four experiments give today's results: the same
// verdict, states, transitions, rounds, combinations (every entry starts and ends) and trace.
TEST(Durations, UnitDurationsLeaveThePaperModelsUnchanged) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(PGCD_SOURCE_ROOT) / "models";
  const fs::path tmp = fs::temp_directory_path() / ("pgcd-durations-unit-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  fs::copy(root / "robots", tmp / "robots");
  std::size_t written = 0;
  for (const auto& f : fs::directory_iterator(tmp / "robots")) {
    if (f.path().extension() != ".pgcdm") continue;
    std::ifstream in(f.path());
    std::ostringstream text;
    text << in.rdbuf();
    in.close();
    // "modifies ...;" starts every motion's items: put `duration 1;` after it.
    const std::string timed = std::regex_replace(text.str(), std::regex("(modifies[^;#\\n]*;)"), "$1 duration 1;");
    written += timed != text.str();
    std::ofstream(f.path()) << timed;
  }
  ASSERT_GT(written, 0u);
  auto strip = [](json j) {
    for (auto& c : j["combinations"])
      for (auto& e : c) e.erase("file");
    for (auto& t : j["trace"]) t.erase("file");
    return j;
  };
  for (const std::string experiment : {"fetch", "handover", "twist-and-turn", "underpass"}) {
    fs::copy(root / experiment, tmp / experiment);
    std::ostringstream a, b, err;
    ASSERT_EQ(pgcd::cli::run({"--deadlock", (root / experiment / "as-intended.pgcdm").string(), "--json"}, a, err, false), 0);
    ASSERT_EQ(pgcd::cli::run({"--deadlock", (tmp / experiment / "as-intended.pgcdm").string(), "--json"}, b, err, false), 0)
        << err.str();
    const json before = strip(json::parse(a.str())), after = strip(json::parse(b.str()));
    for (const char* key : {"verdict", "states", "transitions", "rounds", "combinations", "trace", "timed"})
      EXPECT_EQ(before[key], after[key]) << experiment << ": " << key;
  }
  fs::remove_all(tmp);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --collisions with durations: models/durations (a cart drives for 3 units while the arm on it makes
// three 1-unit turns) is proved.
TEST(Durations, TheBundledModelIsProved) {
  std::ostringstream out, err;
  const int status = pgcd::cli::run({"--collisions", std::string(PGCD_SOURCE_ROOT) + "/models/durations/model.pgcdm", "--json", "--quiet"},
                                    out, err, false);
  EXPECT_EQ(status, 0) << out.str() << err.str();
  const json j = json::parse(out.str());
  EXPECT_EQ(j["verdict"], "proved") << j.dump();
}

// A wall that only the arm can reach while the cart is half-way: the steps in which the drive
// continues must not assume the cart still where it started (its annotation) nor already where it
// ends (its post). Read as whole rounds, this model was proved.
TEST(Durations, AMotionInProgressIsOnlyUnderItsInv) {
  std::string model = slurp(std::string(PGCD_SOURCE_ROOT) + "/models/durations/model.pgcdm");
  const std::string wall = "obstacle wall = box(world, point(2, 1.2, 0.5), vector(3, 0.1, 0.5));";
  ASSERT_NE(model.find(wall), std::string::npos);
  model.replace(model.find(wall), wall.size(), "obstacle wall = box(world, point(2, 0.42, 0.36), vector(0.5, 0.02, 0.05));");
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("pgcd-durations-midway-" + std::to_string(::getpid()) + ".pgcdm");
  std::ofstream(path) << model;
  std::ostringstream out, err;
  const int status = pgcd::cli::run({"--collisions", path.string(), "--json", "--quiet"}, out, err, false);
  fs::remove(path);
  EXPECT_EQ(status, 1) << out.str() << err.str();
  const json j = json::parse(out.str());
  bool refuted = false;
  for (const auto& vc : j["vcs"]) {
    if (vc["id"] != "c2/inv-collision/A/wall") continue;
    refuted = vc["verdict"] == "refuted";
    // The production re-check judged the cart's drive in progress too (it used to skip it).
    const std::string how = vc["how"];
    EXPECT_NE(how.find("re-checked by the numeric evaluator"), std::string::npos) << how;
    EXPECT_EQ(how.find("not re-checked there"), std::string::npos) << how;
  }
  EXPECT_TRUE(refuted) << j.dump();
}

}  // namespace
