// Merged chains of local steps (checker/src/local_chains.h): on carts that branch on untracked data
// between motions and report to an any-sender base, the merged search stores only the ends of
// chains (rounds and rendezvous followed by their chains too), fewer states than POR alone, with the
// same combinations, rounds and deadlocks; and the deadlock trace pgcd-mc reports is as short as the
// reduced search's without merging.
#include <gtest/gtest.h>

#include <deque>
#include <sstream>
#include <string>
#include <vector>

#include "explorer.h"
#include "model.h"
#include "pgcd/checker/check.h"
#include "pgcd/frontend/parser.h"
#include "trace.h"

namespace pgcd::checker::testing {
namespace {

// The patrol family of bench/families/generate_family.py with n carts; `busy`: the base logs after
// each answer (a deadlock when two carts report at once).
std::vector<std::pair<std::string, std::string>> patrol(int n, bool busy) {
  std::vector<std::pair<std::string, std::string>> out;
  std::ostringstream base;
  base << "while (true) {\n  receive(Idle) {\n    case report(k) => {\n";
  for (int i = 1; i <= n; ++i) base << (i == 1 ? "      if" : "      else if") << " (k == " << i << ") send(P" << i << ", ok, 0);\n";
  if (busy) base << "      Log;\n";
  base << "    }\n  }\n}\n";
  out.emplace_back("B", base.str());
  for (int i = 1; i <= n; ++i) {
    std::ostringstream cart;
    cart << "laps = 0;\nwhile (true) {\n  Scan(" << i << ");\n  if (blocked) { Avoid; } else { skip; }\n"
         << "  while (far) { Drive(1); }\n  laps = laps + 1;\n  if (laps == 2) {\n    laps = 0;\n"
         << "    send(B, report, " << i << ");\n    receive(B, Idle) { case ok() => skip; }\n  }\n}\n";
    std::ostringstream name;
    name << "P" << i;
    out.emplace_back(name.str(), cart.str());
  }
  return out;
}

struct Loaded {
  std::deque<frontend::Program> programs;
  SystemSpec system;
};

void load(const std::vector<std::pair<std::string, std::string>>& texts, Loaded& l) {
  for (const auto& [name, text] : texts) {
    frontend::Diagnostics diags;
    auto p = frontend::parse_program_text(text, name, diags);
    ASSERT_TRUE(p) << text;
    l.programs.push_back(std::move(*p));
    l.system.push_back({name, &l.programs.back()});
  }
}

Exploration run(const Model& m, bool merge) {
  ExploreLimits limits;
  limits.partial_order_reduction = true;
  limits.merge_local_chains = merge;
  return explore(m, limits);
}

TEST(LocalChains, StoreOnlyChainEndsWithTheSameCombinations) {
  for (const bool busy : {false, true}) {
    Loaded l;
    load(patrol(3, busy), l);
    frontend::Diagnostics diags;
    std::vector<Warning> warnings;
    const Model m = build_model(l.system, DataSemantics::Tracked, diags, warnings);
    ASSERT_FALSE(diags.has_errors());
    const Exploration merged = run(m, true), plain = run(m, false);
    ASSERT_TRUE(merged.merged);
    ASSERT_FALSE(plain.merged);
    std::vector<std::string> a, b;
    for (const auto& [k, c] : merged.combos) a.push_back(k);
    for (const auto& [k, c] : plain.combos) b.push_back(k);
    EXPECT_EQ(a, b) << busy;
    EXPECT_EQ(merged.rounds, plain.rounds) << busy;
    EXPECT_EQ(merged.deadlock_count, plain.deadlock_count) << busy;
    EXPECT_EQ(merged.first_deadlock.has_value(), busy);
    EXPECT_EQ(merged.branch_outcomes, plain.branch_outcomes) << busy;
    // A merged transition ends at the first state of another kind than Local (no zero-time loop here),
    // and rounds and rendezvous are followed by the chains they start: the only stored state of the
    // Local kind is the initial one, and every other stored state is stable (no process at a local
    // step). Before rounds and rendezvous were merged too, their successors were stored: 3,134 states
    // here against 1,460.
    const StateOrigins& o = merged.origins;
    const std::uint64_t local_kind =
        o.local + o.branch_if + o.branch_if_nondet + o.branch_loop + o.branch_loop_nondet + o.exit_end;
    EXPECT_EQ(local_kind, 1u) << busy;
    EXPECT_EQ(merged.store.size(), o.stable + 1) << busy;
    EXPECT_EQ(o.merged_edges, merged.transitions) << busy;
    EXPECT_LT(merged.store.size() * 2, plain.store.size()) << merged.store.size() << " vs " << plain.store.size();
  }
}

TEST(LocalChains, DeadlockTraceIsAsShortAsWithoutMerging) {
  Loaded l;
  load(patrol(3, true), l);
  frontend::Diagnostics diags;
  std::vector<Warning> warnings;
  const Model m = build_model(l.system, DataSemantics::Tracked, diags, warnings);
  const Exploration plain = run(m, false);
  ASSERT_TRUE(plain.first_deadlock);
  const auto expected = path_to(m, plain, *plain.first_deadlock);
  const Exploration merged = run(m, true);
  ASSERT_TRUE(merged.first_deadlock);
  // The merged search's own BFS counts merged transitions: its first deadlock is reached in more steps.
  EXPECT_GT(path_to(m, merged, *merged.first_deadlock).size(), expected.size());
  CheckOptions o;
  frontend::Diagnostics d2;
  const CheckResult r = check_communication(l.system, o, d2);
  ASSERT_EQ(r.verdict, Verdict::Deadlock);
  EXPECT_EQ(r.trace.size(), expected.size());
  EXPECT_EQ(r.stats.states, merged.store.size());
}

// A Zeno cycle that passes through a rendezvous followed by local steps of both sides: the state
// after the send is inside a merged transition (not stored), so the Zeno search must follow the send's
// chains too; the lasso shows every step and its cycle returns to where it started.
TEST(LocalChains, ZenoCycleThroughARendezvousAndItsChains) {
  Loaded l;
  load({{"A", "n = 0;\nwhile (true) {\n  send(B, m, 0);\n  if (far) { n = 1; } else { skip; }\n}\n"},
        {"B", "while (true) {\n  receive(Idle) {\n    case m(v) => skip;\n  }\n  k = 1;\n}\n"}},
       l);
  frontend::Diagnostics diags;
  std::vector<Warning> warnings;
  const Model m = build_model(l.system, DataSemantics::Tracked, diags, warnings);
  ASSERT_FALSE(diags.has_errors());
  // Stored: the initial state and the one where A sends and B waits; every other state is inside a
  // merged transition.
  EXPECT_EQ(run(m, true).store.size(), 2u);
  for (const bool por : {true, false}) {
    CheckOptions o;
    o.partial_order_reduction = por;
    frontend::Diagnostics d;
    const CheckResult r = check_communication(l.system, o, d);
    ASSERT_EQ(r.verdict, Verdict::Zeno) << por;
    ASSERT_LT(r.lasso_start, r.trace.size());
    std::size_t sends = 0, b_steps = 0;
    for (std::size_t i = r.lasso_start; i < r.trace.size(); ++i) {
      sends += r.trace[i].kind == StepKind::Send;
      b_steps += r.trace[i].process == "B";
    }
    EXPECT_EQ(sends, 1u) << por;
    EXPECT_EQ(b_steps, 3u) << por;  // skip, k = 1, the loop head
    EXPECT_EQ(r.trace.size() - r.lasso_start, 7u) << por;
  }
}

}  // namespace
}  // namespace pgcd::checker::testing
