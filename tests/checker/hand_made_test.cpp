// Small programs, each showing one behaviour of SEMANTICS.md §3-4, with the end of the expected trace
// (its last step and the deadlocked state).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

Loaded pair(const std::string& stem) {
  return load({{"A", program_path(stem + "-a.pgcd")}, {"B", program_path(stem + "-b.pgcd")}});
}

const ProcessStatus& status_of(const CheckResult& r, const std::string& process) {
  for (const auto& p : r.final_state)
    if (p.process == process) return p;
  ADD_FAILURE() << "no process " << process << " in the final state";
  static const ProcessStatus none;
  return none;
}

bool has_warning(const CheckResult& r, const std::string& kind) {
  return std::any_of(r.warnings.begin(), r.warnings.end(), [&](const Warning& w) { return w.kind == kind; });
}

TEST(HandMade, SendToATerminatedProcessDeadlocks) {
  const auto r = check(pair("send-to-terminated"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  // Round (A moves, B idles), then B falls off its end; A's send has nobody to go to.
  ASSERT_EQ(r.trace.size(), 2u);
  EXPECT_EQ(r.trace[0].kind, StepKind::Round);
  ASSERT_EQ(r.trace[0].motions.size(), 2u);
  EXPECT_EQ(r.trace[0].motions[0].motion, "Move");
  EXPECT_EQ(r.trace.back().kind, StepKind::End);
  EXPECT_EQ(r.trace.back().process, "B");
  EXPECT_EQ(status_of(r, "A").status, "send-blocked");
  EXPECT_EQ(status_of(r, "A").text, "send(B, hello, 1)");
  EXPECT_EQ(status_of(r, "A").loc.line, 3u);
  EXPECT_EQ(status_of(r, "A").detail, "B has terminated");
  EXPECT_EQ(status_of(r, "B").status, "terminated");
  EXPECT_EQ(status_of(r, "B").loc.line, 2u);  // parked after its Idle
}

TEST(HandMade, CrossedSendsDeadlock) {
  const auto r = check(pair("crossed-sends"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_EQ(r.trace.back().kind, StepKind::Round);
  EXPECT_EQ(status_of(r, "A").status, "send-blocked");
  EXPECT_EQ(status_of(r, "B").status, "send-blocked");
  EXPECT_NE(status_of(r, "A").detail.find("B is not waiting in a receive"), std::string::npos);
  EXPECT_NE(status_of(r, "B").detail.find("A is not waiting in a receive"), std::string::npos);
}

TEST(HandMade, WrongLabelDeadlocksAndWarns) {
  const auto r = check(pair("wrong-label"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.trace.back().kind, StepKind::Local);
  EXPECT_EQ(r.trace.back().text, "x = 1");
  EXPECT_EQ(status_of(r, "A").status, "send-blocked");
  EXPECT_NE(status_of(r, "A").detail.find("has no case 'hello'"), std::string::npos);
  EXPECT_EQ(status_of(r, "B").status, "receiving");
  ASSERT_TRUE(has_warning(r, "unreceivable-label"));
  const auto w = std::find_if(r.warnings.begin(), r.warnings.end(),
                              [](const Warning& w) { return w.kind == "unreceivable-label"; });
  EXPECT_EQ(w->loc.line, 3u);
  EXPECT_EQ(w->loc.col, 1u);
}

TEST(HandMade, WrongSenderDeadlocks) {
  const auto l = load({{"A", program_path("wrong-sender-a.pgcd")},
                       {"B", program_path("wrong-sender-b.pgcd")},
                       {"C", program_path("wrong-sender-c.pgcd")}});
  const auto r = check(l, DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_EQ(r.trace.back().text, "skip");
  EXPECT_EQ(status_of(r, "A").status, "send-blocked");
  EXPECT_NE(status_of(r, "A").detail.find("accepts only messages from B"), std::string::npos);
  EXPECT_EQ(status_of(r, "B").status, "in-motion");
  EXPECT_EQ(status_of(r, "C").status, "receiving");
  EXPECT_TRUE(has_warning(r, "unreceivable-label"));
}

TEST(HandMade, WrongSenderIsFineFromTheRightSender) {
  // The same receiver, served by the sender it names: the filter is what made the deadlock.
  const auto l = load({{"B", program_path("wrong-sender-a.pgcd")},
                       {"A", program_path("wrong-sender-b.pgcd")},
                       {"C", program_path("wrong-sender-c.pgcd")}});
  // wrong-sender-a sends to C as "B" now, which C accepts.
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
}

TEST(HandMade, SenderBlockedWhileReceiverIsInAPlainMotion) {
  const auto r = check(pair("blocked-in-motion"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_EQ(r.trace.back().kind, StepKind::Send);
  EXPECT_EQ(r.trace.back().process, "A");
  EXPECT_EQ(r.trace.back().partner, "B");
  EXPECT_EQ(r.trace.back().message, "go");
  EXPECT_EQ(status_of(r, "A").text, "send(B, ok)");
  EXPECT_NE(status_of(r, "A").detail.find("B is in a motion (Move(1)"), std::string::npos);
  EXPECT_EQ(status_of(r, "B").status, "in-motion");
}

TEST(HandMade, ZenoPingPongHasALasso) {
  const auto r = check(pair("zeno-ping-pong"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Zeno);
  ASSERT_LT(r.lasso_start, r.trace.size());
  // The cycle holds both rendezvous and no round.
  int sends = 0;
  for (std::size_t i = r.lasso_start; i < r.trace.size(); ++i) {
    EXPECT_NE(r.trace[i].kind, StepKind::Round);
    if (r.trace[i].kind == StepKind::Send) ++sends;
  }
  EXPECT_EQ(sends, 2);
  EXPECT_TRUE(r.combinations.empty());
  EXPECT_TRUE(has_warning(r, "cycle-without-motion"));
}

TEST(HandMade, IdleForeverIsAWarningNotADeadlock) {
  const auto r = check(pair("idle-forever"), DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  ASSERT_TRUE(has_warning(r, "idle-forever"));
  const auto w = std::find_if(r.warnings.begin(), r.warnings.end(),
                              [](const Warning& w) { return w.kind == "idle-forever"; });
  EXPECT_EQ(w->loc.line, 1u);
  EXPECT_NE(w->message.find("B in receive(Idle)"), std::string::npos);
  // The rounds: both moving; then A parked while B waits (forever).
  ASSERT_EQ(r.combinations.size(), 2u);
  bool parked = false;
  for (const auto& c : r.combinations)
    if (!c[0].motion) {
      parked = true;
      EXPECT_EQ(c[0].label, "A0");
      EXPECT_TRUE(c[1].waiting);
    }
  EXPECT_TRUE(parked);
}

TEST(HandMade, DeadlockOnlyInTheThirdIterationOfATrackedCounter) {
  const auto r = check(pair("third-iteration"), DataSemantics::Tracked);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  // Two ticks and two rounds before the deadlock: the counter decided every branch.
  int ticks = 0, rounds = 0;
  for (const auto& t : r.trace) {
    if (t.kind == StepKind::Send) {
      EXPECT_EQ(t.message, "tick");
      ++ticks;
    }
    if (t.kind == StepKind::Round) ++rounds;
  }
  EXPECT_EQ(ticks, 2);
  EXPECT_EQ(rounds, 2);
  EXPECT_EQ(status_of(r, "A").text, "send(B, bad, i)");
  EXPECT_EQ(status_of(r, "B").status, "receiving");
  // The counter's values reach the motion arguments through the payload.
  std::set<std::vector<std::optional<double>>> b_args;
  for (const auto& c : r.combinations) b_args.insert(c[1].args);
  EXPECT_EQ(b_args, (std::set<std::vector<std::optional<double>>>{{0.0}, {1.0}}));

  // Under --abstract-data the condition is a free choice: the bad send is reachable at once.
  const auto a = check(pair("third-iteration"), DataSemantics::Abstract);
  ASSERT_EQ(a.verdict, Verdict::Deadlock);
  EXPECT_LT(a.trace.size(), r.trace.size());
  for (const auto& t : a.trace) EXPECT_NE(t.kind, StepKind::Round);
}

TEST(HandMade, SpuriousUnderTrackingReportedUnderAbstractData) {
  const auto tracked = check(pair("spurious-abstract"), DataSemantics::Tracked);
  EXPECT_EQ(tracked.verdict, Verdict::Ok);
  const auto abstract = check(pair("spurious-abstract"), DataSemantics::Abstract);
  ASSERT_EQ(abstract.verdict, Verdict::Deadlock);
  ASSERT_FALSE(abstract.trace.empty());
  EXPECT_EQ(abstract.trace.back().kind, StepKind::Branch);
  EXPECT_EQ(abstract.trace.back().text, "if (x > 0) -> false");
  EXPECT_EQ(status_of(abstract, "A").text, "send(B, bad)");
}

TEST(HandMade, UnboundedCounterEndsUnknownWithAHint) {
  const auto l = load({{"A", program_path("unbounded-counter.pgcd")}});
  const auto r = check(l, DataSemantics::Tracked, 2000);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.stats.states, 2000u);
  EXPECT_NE(r.reason.find("state limit reached (2000 states)"), std::string::npos) << r.reason;
  EXPECT_EQ(r.stopped_by, pgcd::checker::Limit::States);
  EXPECT_NE(r.reason.find("'A.i'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("abstract data semantics"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.abstract_data_may_help);
  // The library's words name no command-line flag; the CLI adds them.
  EXPECT_EQ(r.reason.find("--"), std::string::npos) << r.reason;
  // The suggested abstraction has a finite state space.
  EXPECT_EQ(check(l, DataSemantics::Abstract, 2000).verdict, Verdict::Ok);
}

// `b == 1` with b true was a free choice, and its else branch a deadlock the program
// does not have. A boolean that meets a number is 1 or 0.
TEST(HandMade, ABooleanMeetsANumberAsOne) {
  const auto r = check(pair("bool-meets-number"), DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  bool move2 = false;
  for (const auto& c : r.combinations)
    for (const auto& e : c)
      if (e.motion == "Move" && e.args.size() == 1 && e.args[0] == 2.0) move2 = true;
  EXPECT_TRUE(move2);
}

// A counter that reaches only motion arguments and payloads made the state space
// infinite and the run endless. Past the bound of distinct values (32 by default) it is untracked, the
// search starts again, and the arguments it reaches are unknown.
TEST(HandMade, ACounterThatDecidesNothingIsUntrackedPastTheBound) {
  const auto l = load({{"A", program_path("token-ring-a.pgcd")},
                       {"B", program_path("token-ring-b.pgcd")},
                       {"C", program_path("token-ring-c.pgcd")}});
  const auto r = check(l, DataSemantics::Tracked);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  EXPECT_TRUE(r.complete);
  ASSERT_TRUE(has_warning(r, "state-widened"));
  std::size_t works = 0;
  for (const auto& c : r.combinations)
    for (const auto& e : c) {
      if (e.motion != "Work") continue;
      ++works;
      ASSERT_EQ(e.args.size(), 1u);
      EXPECT_FALSE(e.args[0].has_value()) << "Work(" << *e.args[0] << ") after the widening";
    }
  // One combination per robot at work, the other two waiting.
  EXPECT_EQ(r.combinations.size(), 3u);
  EXPECT_EQ(works, 3u);
  bool named = false;
  for (const auto& w : r.warnings)
    named = named || (w.kind == "state-widened" && w.message.find("'A.n'") != std::string::npos &&
                      w.message.find("32") != std::string::npos);
  EXPECT_TRUE(named);

  // Without the bound, the search only ends at a limit.
  CheckOptions o;
  o.max_states = 5000;
  o.max_distinct_values = 0;
  frontend::Diagnostics diags;
  const auto unbounded = check_communication(l.system, o, diags);
  EXPECT_EQ(unbounded.verdict, Verdict::Unknown);
  EXPECT_FALSE(has_warning(unbounded, "state-widened"));
}

// A variable that decides a condition is never widened (that could change a verdict): the unbounded
// counter above still ends at the state limit.
TEST(HandMade, ACounterThatDecidesAConditionIsNotWidened) {
  const auto r = check(load({{"A", program_path("unbounded-counter.pgcd")}}), DataSemantics::Tracked, 3000);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  EXPECT_FALSE(has_warning(r, "state-widened"));
}

TEST(HandMade, UnreadCounterIsNotPartOfTheState) {
  const auto r = check(load({{"A", program_path("unread-counter.pgcd")}}), DataSemantics::Tracked, 1000);
  EXPECT_EQ(r.verdict, Verdict::Ok);
  EXPECT_LT(r.stats.states, 10u);
}

TEST(HandMade, StateLimitGivesUnknown) {
  const auto l = load({{"Arm", source_path("models/underpass/arm.pgcd")},
                       {"Cart", source_path("models/underpass/cart.pgcd")},
                       {"Carrier", source_path("models/underpass/carrier.pgcd")}});
  const auto r = check(l, DataSemantics::Tracked, 5);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.stats.states, 5u);
  EXPECT_NE(r.reason.find("state limit"), std::string::npos);
  EXPECT_TRUE(r.trace.empty());
}

TEST(HandMade, TimeLimitGivesUnknown) {
  const auto l = load({{"A", program_path("unbounded-counter.pgcd")}});
  CheckOptions o;
  o.time_limit_seconds = 0.2;
  frontend::Diagnostics diags;
  const auto r = check_communication(l.system, o, diags);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  EXPECT_NE(r.reason.find("time limit"), std::string::npos) << r.reason;
  EXPECT_LT(r.stats.seconds, 5.0);
}

TEST(HandMade, SendToUnknownProcessIsAnInputError) {
  const auto l = load({{"A", program_path("unknown-process.pgcd")}});
  frontend::Diagnostics diags;
  const auto r = check_communication(l.system, {}, diags);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  ASSERT_TRUE(diags.has_errors());
  EXPECT_EQ(diags.all()[0].pos.line, 3u);
  EXPECT_EQ(diags.all()[0].pos.col, 1u);
  EXPECT_NE(diags.all()[0].message.find("'Nobody'"), std::string::npos);
}

TEST(HandMade, DuplicateProcessNamesAreAnInputError) {
  const auto l = load({{"A", program_path("idle-forever-a.pgcd")}, {"A", program_path("idle-forever-b.pgcd")}});
  frontend::Diagnostics diags;
  check_communication(l.system, {}, diags);
  EXPECT_TRUE(diags.has_errors());
}

}  // namespace
}  // namespace pgcd::checker::testing
