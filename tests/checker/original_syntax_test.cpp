// How the communication check treats what the original PGCD parsers accept:
// `checkpoint(ids)` is a zero-time no-op (SEMANTICS §2), a receive without cases can never fire, and a
// receive that accepts only messages from its own process gets a warning of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cfa.h"
#include "pgcd/checker/promela.h"
#include "pgcd/cli/run.h"
#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

// Each (process, program text) parsed as the file "<process>.pgcd".
Loaded load_texts(const std::vector<std::pair<std::string, std::string>>& procs) {
  Loaded l;
  for (const auto& [name, text] : procs) {
    frontend::Diagnostics diags;
    auto p = frontend::parse_program_text(text, name + ".pgcd", diags);
    EXPECT_TRUE(p) << name << " does not parse:\n" << text;
    if (!p) continue;
    l.programs.push_back(std::move(*p));
    l.system.push_back({name, &l.programs.back()});
  }
  return l;
}

std::vector<Warning> warnings_of(const CheckResult& r, const std::string& kind) {
  std::vector<Warning> out;
  std::copy_if(r.warnings.begin(), r.warnings.end(), std::back_inserter(out),
               [&](const Warning& w) { return w.kind == kind; });
  return out;
}

bool any_motion_named(const CheckResult& r, const std::string& motion) {
  for (const Combination& c : r.combinations)
    for (const ComboEntry& e : c)
      if (e.motion == motion) return true;
  return false;
}

const ProcessStatus& status_of(const CheckResult& r, const std::string& process) {
  for (const auto& p : r.final_state)
    if (p.process == process) return p;
  ADD_FAILURE() << "no process " << process << " in the final state";
  static const ProcessStatus none;
  return none;
}

// ---------------------------------------------------------------- checkpoint

// Read as a motion, `checkpoint(1)` kept A away from its receive while B could only send: a deadlock
// the original does not have.
TEST(CheckpointCheck, IsNoMotionSoItCreatesNoDeadlock) {
  const auto l = load_texts({{"A", "checkpoint(1);\nreceive(B, Idle) { case m() => skip; }\n"},
                             {"B", "send(A, m);\n"}});
  for (const DataSemantics d : {DataSemantics::Tracked, DataSemantics::Abstract}) {
    const auto r = check(l, d);
    EXPECT_EQ(r.verdict, Verdict::Ok);
    EXPECT_TRUE(r.combinations.empty());  // the rendezvous happens before any round
    EXPECT_EQ(r.stats.rounds, 0u);
  }
}

TEST(CheckpointCheck, AddsNoCombination) {
  // The failure-recovery dialect as the original writes it (experiments/recovery_*).
  const auto l = load_texts({{"Cart", "receive(Carrier, idle) { case Ok() => skip; }\ncheckpoint(1);\n"
                                      "moveCart(0, 0, 0, -150);\ncheckpoint(2, b);\nmoveCart(0, 0, 0, 150);\n"},
                             {"Carrier", "send(Cart, Ok);\ncheckpoint(1);\nwait(1);\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  EXPECT_FALSE(any_motion_named(r, "checkpoint"));
  ASSERT_EQ(r.combinations.size(), 2u);  // (moveCart -150, wait), (moveCart 150, parked)
  for (const Combination& c : r.combinations) {
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].motion, "moveCart");
  }
}

TEST(CheckpointCheck, IsALocalStepShownInTheTrace) {
  const auto l = load_texts({{"A", "Go;\ncheckpoint(3, x);\nsend(B, hello);\n"}, {"B", "Idle;\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  const auto step = std::find_if(r.trace.begin(), r.trace.end(),
                                 [](const TraceStep& s) { return s.text == "checkpoint(3, x)"; });
  ASSERT_NE(step, r.trace.end());
  EXPECT_EQ(step->kind, StepKind::Local);
  EXPECT_EQ(step->process, "A");
  EXPECT_EQ(step->loc.line, 2u);
  EXPECT_EQ(step->loc.col, 1u);
  EXPECT_EQ(status_of(r, "A").status, "send-blocked");
  EXPECT_EQ(status_of(r, "A").detail, "B has terminated");
}

TEST(CheckpointCheck, TakesNoTimeSoALoopOfThemIsZeno) {
  const auto l = load_texts({{"A", "while (true) { checkpoint(1); }\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Zeno);
  EXPECT_EQ(warnings_of(r, "cycle-without-motion").size(), 1u);
  EXPECT_TRUE(r.combinations.empty());
}

TEST(CheckpointCheck, CfaLocationIsALocalStepWithoutAssignment) {
  frontend::Diagnostics diags;
  const auto p = frontend::parse_program_text("L: checkpoint(1);\nIdle;\n", "a.pgcd", diags);
  ASSERT_TRUE(p);
  const Cfa cfa = build_cfa("A", *p);
  const CfaLoc& entry = cfa.locs[cfa.entry];
  EXPECT_EQ(entry.kind, LocKind::Local);
  EXPECT_FALSE(entry.assign_var);
  EXPECT_EQ(entry.text, "checkpoint(1)");
  EXPECT_EQ(entry.label, "L");
  ASSERT_NE(entry.next, kNoLoc);
  EXPECT_EQ(cfa.locs[entry.next].kind, LocKind::Motion);
  EXPECT_FALSE(Cfa::is_motion_point(entry.kind));
}

TEST(CheckpointCheck, PromelaEmitsANoOp) {
  const auto l = load_texts({{"A", "checkpoint(1, a);\nMove(1);\n"}});
  frontend::Diagnostics diags;
  const auto promela = emit_promela(l.system, DataSemantics::Tracked, diags);
  ASSERT_TRUE(promela) << "no Promela model";
  const auto at = promela->find("/* 1:1 checkpoint(1, a) */\n");
  ASSERT_NE(at, std::string::npos) << *promela;
  const auto next = promela->find('\n', at) + 1;
  EXPECT_EQ(promela->substr(next, promela->find('\n', next) - next).find("skip"), 2u) << *promela;
}

// ---------------------------------------------------------------- receives without cases

TEST(EmptyReceiveCheck, WaitsForeverWithAWarning) {
  const auto l = load_texts({{"A", "receive(B, Idle) { }\n"}, {"B", "Go;\n"}});
  for (const DataSemantics d : {DataSemantics::Tracked, DataSemantics::Abstract}) {
    const auto r = check(l, d);
    EXPECT_EQ(r.verdict, Verdict::Ok);
    const auto empty = warnings_of(r, "empty-receive");
    ASSERT_EQ(empty.size(), 1u);
    EXPECT_EQ(empty[0].message,
              "receive has no cases: it can never take a message, so it runs its waiting motion 'Idle' forever");
    EXPECT_EQ(empty[0].loc.file, "A.pgcd");
    EXPECT_EQ(empty[0].loc.line, 1u);
    EXPECT_EQ(empty[0].loc.col, 1u);
    EXPECT_EQ(warnings_of(r, "idle-forever").size(), 1u);  // once B is parked, only A's Idle runs
    EXPECT_TRUE(warnings_of(r, "receive-from-self").empty());
    // (Idle waiting, Go) and (Idle waiting, B parked).
    ASSERT_EQ(r.combinations.size(), 2u);
    for (const Combination& c : r.combinations) {
      EXPECT_EQ(c[0].motion, "Idle");
      EXPECT_TRUE(c[0].waiting);
    }
  }
}

TEST(EmptyReceiveCheck, ASenderToItDeadlocks) {
  const auto l = load_texts({{"A", "receive(Idle) {}\n"}, {"B", "send(A, m);\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  EXPECT_TRUE(r.trace.empty());  // the initial state is deadlocked
  EXPECT_EQ(status_of(r, "A").status, "receiving");
  EXPECT_EQ(status_of(r, "B").status, "send-blocked");
  EXPECT_EQ(status_of(r, "B").detail, "A's receive at A.pgcd:1:1 has no case 'm'");
  EXPECT_EQ(warnings_of(r, "unreceivable-label").size(), 1u);
  EXPECT_EQ(warnings_of(r, "empty-receive").size(), 1u);
}

TEST(EmptyReceiveCheck, InALoopAndInACase) {
  const auto l = load_texts(
      {{"A", "while (true) { receive(B, Idle) { case go() => receive(B, Wait(1)) { } } }\n"}, {"B", "send(A, go);\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  EXPECT_EQ(warnings_of(r, "empty-receive").size(), 1u);
  EXPECT_TRUE(any_motion_named(r, "Wait"));
}

TEST(EmptyReceiveCheck, PromelaWaitsForever) {
  const auto l = load_texts({{"A", "receive(B, Idle) {}\n"}, {"B", "Go;\n"}});
  frontend::Diagnostics diags;
  const auto promela = emit_promela(l.system, DataSemantics::Tracked, diags);
  ASSERT_TRUE(promela);
  const auto at = promela->find("receive(B, Idle) */\n");
  ASSERT_NE(at, std::string::npos) << *promela;
  // The motion point is marked, then the process blocks for ever: no case to take.
  const auto end = promela->find("/*", at + 2);
  EXPECT_NE(promela->substr(at, end - at).find("  false\n"), std::string::npos) << *promela;
}

// ---------------------------------------------------------------- receive from the process itself

TEST(ReceiveFromSelf, IsAWarningAtTheReceive) {
  const auto l = load_texts({{"A", "x = 1;\n  receive(A, Idle) { case m() => skip; }\n"}, {"B", "send(A, m);\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  const auto self = warnings_of(r, "receive-from-self");
  ASSERT_EQ(self.size(), 1u);
  EXPECT_EQ(self[0].message, "receive accepts only messages from 'A', the receiving process itself: it can never take one");
  EXPECT_EQ(self[0].loc.file, "A.pgcd");
  EXPECT_EQ(self[0].loc.line, 2u);
  EXPECT_EQ(self[0].loc.col, 3u);
  // It can never fire: B's send is blocked for ever.
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  EXPECT_EQ(status_of(r, "B").status, "send-blocked");
  EXPECT_NE(status_of(r, "B").detail.find("accepts only messages from A"), std::string::npos);
}

TEST(ReceiveFromSelf, NotForAnotherSenderOrNone) {
  const auto l = load_texts({{"A", "receive(B, Idle) { case m() => skip; }\nreceive(Idle) { case m() => skip; }\n"},
                             {"B", "send(A, m);\nsend(A, m);\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  EXPECT_TRUE(warnings_of(r, "receive-from-self").empty());
}

TEST(ReceiveFromSelf, OneWarningPerReceive) {
  const auto l = load_texts({{"A", "receive(A, Idle) { case m() => skip; }\nreceive(A, Wait) { }\n"}});
  const auto r = check(l, DataSemantics::Tracked);
  // Syntactic, like the other warnings of the model: the second receive is never reached, but it is
  // both from A itself and empty.
  EXPECT_EQ(warnings_of(r, "receive-from-self").size(), 2u);
  EXPECT_EQ(warnings_of(r, "empty-receive").size(), 1u);
}

// ---------------------------------------------------------------- trailing commas

TEST(TrailingCommasCheck, MeanWhatTheyMeanWithout) {
  const auto with = load_texts({{"A", "Move(1, 2,);\nsend(B, m, 3,);\n"},
                                {"B", "receive(A, Wait(1,)) { case m(x,) => Step(x,); }\n"}});
  const auto without = load_texts({{"A", "Move(1, 2);\nsend(B, m, 3);\n"},
                                   {"B", "receive(A, Wait(1)) { case m(x) => Step(x); }\n"}});
  const auto a = check(with, DataSemantics::Tracked);
  const auto b = check(without, DataSemantics::Tracked);
  EXPECT_EQ(a.verdict, Verdict::Ok);
  EXPECT_EQ(a.verdict, b.verdict);
  EXPECT_EQ(a.stats.states, b.stats.states);
  ASSERT_EQ(a.combinations.size(), 2u);  // (Move(1, 2), Wait(1) waiting), (parked, Step(3))
  ASSERT_EQ(a.combinations.size(), b.combinations.size());
  for (std::size_t i = 0; i < a.combinations.size(); ++i) {
    ASSERT_EQ(a.combinations[i].size(), b.combinations[i].size());
    for (std::size_t k = 0; k < a.combinations[i].size(); ++k) {
      const ComboEntry& x = a.combinations[i][k];
      const ComboEntry& y = b.combinations[i][k];
      EXPECT_EQ(x.motion, y.motion);
      EXPECT_EQ(x.waiting, y.waiting);
      EXPECT_EQ(x.args, y.args);
      EXPECT_EQ(x.arg_texts, y.arg_texts);
    }
  }
}

// ---------------------------------------------------------------- the command line

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

CliRun pgcd_mc(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.status = cli::run(args, out, err, false);
  r.out = out.str();
  r.err = err.str();
  return r;
}

TEST(OriginalSyntaxCli, ParsePrintsCheckpointsAsWritten) {
  const auto r = pgcd_mc({"--parse", program_path("recovery-cart.pgcd"), program_path("recovery-carrier.pgcd")});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\ncheckpoint(1);\nreceive(Carrier, idle) {\n  case Go(d) => {\n    moveCart(0, 0, 0, d);\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\nsend(Cart, Go, -150);\ncheckpoint(1);\nreceive(Cart, wait(1)) {\n"), std::string::npos) << r.out;
}

TEST(OriginalSyntaxCli, TheRecoveryDialectHasNoDeadlock) {
  const auto r = pgcd_mc({"--deadlock", "--json", "Cart=" + program_path("recovery-cart.pgcd"),
                          "Carrier=" + program_path("recovery-carrier.pgcd")});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("verdict"), "ok");
  // One round: the cart moves while the carrier waits for its Ok; no entry is a checkpoint.
  ASSERT_EQ(j.at("combinations").size(), 1u) << r.out;
  EXPECT_EQ(r.out.find("\"checkpoint\""), std::string::npos) << r.out;
  EXPECT_TRUE(j.at("warnings").empty()) << r.out;
}

TEST(OriginalSyntaxCli, ReceiveFromSelfAndEmptyReceiveAreWarnings) {
  const auto r = pgcd_mc({"--deadlock", "--json", "A=" + program_path("receive-from-self.pgcd")});
  EXPECT_EQ(r.status, 0) << r.out << r.err;  // idle forever is no deadlock
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> kinds;
  for (const auto& w : j.at("warnings")) kinds.push_back(w.at("kind"));
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "receive-from-self"), kinds.end()) << r.out;
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "empty-receive"), kinds.end()) << r.out;
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "idle-forever"), kinds.end()) << r.out;
  // The diagnostics on stderr point at the statements.
  EXPECT_NE(r.err.find("receive-from-self.pgcd:4:1: warning: receive accepts only messages from 'A', the "
                       "receiving process itself: it can never take one"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("receive-from-self.pgcd:5:1: warning: receive has no cases"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pgcd::checker::testing
