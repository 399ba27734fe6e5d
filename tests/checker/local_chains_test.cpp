// Merged chains of local steps (checker/src/local_chains.h): on carts that branch on untracked data
// between motions and report to an any-sender base, the merged search stores only the ends of
// chains (and the successors of rounds and rendezvous), fewer states than POR alone, with the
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
    // A merged transition starts at a stored state of the Local kind and ends at the first state of
    // another kind (no zero-time loop here): such a state is stored only as the initial state or as the
    // successor of a round or a rendezvous, never inside a chain.
    const StateOrigins& o = merged.origins;
    const std::uint64_t local_kind =
        o.local + o.branch_if + o.branch_if_nondet + o.branch_loop + o.branch_loop_nondet + o.exit_end;
    EXPECT_LE(local_kind, 1 + o.round + (merged.transitions - o.merged_edges - o.round)) << busy;
    EXPECT_GT(o.merged_edges, 0u);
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

}  // namespace
}  // namespace pgcd::checker::testing
