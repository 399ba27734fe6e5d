// Partial-order reduction (checker/src/por.h): with and without it, the same verdict, the same
// combination set, the same round and deadlock counts, and never more states stored with it. On the
// paper programs, the hand-made programs, random program sets from the differential generator, and a
// family of independent ping-pong pairs where the reduction must make the cost a sum, not a product.
// And the parallel search (-j N, concurrent visited set): results identical to -j 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "explorer.h"
#include "model.h"
#include "properties.h"
#include "program_generator.h"
#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

struct TextSystem {
  std::deque<frontend::Program> programs;
  SystemSpec system;
};

bool load_text(const std::vector<differential::GeneratedProgram>& ps, TextSystem& out) {
  for (const auto& p : ps) {
    frontend::Diagnostics diags;
    auto prog = frontend::parse_program_text(p.text, p.path, diags);
    if (!prog) return false;
    out.programs.push_back(std::move(*prog));
    out.system.push_back({p.name, &out.programs.back()});
  }
  return true;
}

CheckResult run(const SystemSpec& system, DataSemantics data, bool por, std::uint64_t max_states,
               unsigned jobs = 1, CheckOptions::Store store = CheckOptions::Store::Auto) {
  CheckOptions o;
  o.data = data;
  o.max_states = max_states;
  o.partial_order_reduction = por;
  o.jobs = jobs;
  o.store = store;
  frontend::Diagnostics diags;
  return check_communication(system, o, diags);
}

std::size_t count_warnings(const CheckResult& r, const std::string& kind) {
  std::size_t n = 0;
  for (const auto& w : r.warnings) n += w.kind == kind;
  return n;
}

struct OnOff {
  CheckResult on, off;
};

// Compares POR on and off; returns nothing (without failing) when the full search hit the limit.
std::optional<OnOff> expect_same(const SystemSpec& system, DataSemantics data, const std::string& what,
                 std::uint64_t max_states = 400'000) {
  const CheckResult off = run(system, data, false, max_states);
  if (!off.complete) return std::nullopt;
  CheckResult on = run(system, data, true, max_states);
  EXPECT_TRUE(on.complete) << what;
  EXPECT_EQ(on.verdict, off.verdict) << what;
  EXPECT_TRUE(on.combinations == off.combinations) << what << ": " << on.combinations.size() << " vs "
                                                   << off.combinations.size() << " combinations";
  EXPECT_EQ(on.stats.rounds, off.stats.rounds) << what;
  EXPECT_EQ(on.deadlock_states, off.deadlock_states) << what;
  EXPECT_EQ(count_warnings(on, "idle-forever"), count_warnings(off, "idle-forever")) << what;
  EXPECT_LE(on.stats.states, off.stats.states) << what;
  // A deadlock's trace must still end in a deadlocked state, a Zeno lasso must still be a cycle.
  if (on.verdict == Verdict::Deadlock) {
    EXPECT_FALSE(on.final_state.empty()) << what;
  }
  if (on.verdict == Verdict::Zeno) {
    EXPECT_LT(on.lasso_start, on.trace.size()) << what;
  }
  return OnOff{std::move(on), off};
}

const std::vector<std::pair<std::string, std::vector<std::string>>>& paper_systems() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> systems = {
      {"fetch", {"A=models/fetch/arm.pgcd", "C=models/fetch/cart.pgcd"}},
      {"handover", {"Arm=models/handover/arm.pgcd", "Cart=models/handover/cart.pgcd",
                    "Carrier=models/handover/carrier.pgcd"}},
      {"twist-and-turn", {"Arm=models/twist-and-turn/arm.pgcd", "Cart=models/twist-and-turn/cart.pgcd",
                          "Carrier=models/twist-and-turn/carrier.pgcd"}},
      {"underpass", {"Arm=models/underpass/arm.pgcd", "Cart=models/underpass/cart.pgcd",
                     "Carrier=models/underpass/carrier.pgcd"}},
  };
  return systems;
}

Loaded load_specs(const std::vector<std::string>& specs, const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> procs;
  for (const auto& s : specs) {
    const auto eq = s.find('=');
    procs.push_back({s.substr(0, eq), source_path(dir + s.substr(eq + 1))});
  }
  return load(procs);
}

TEST(PartialOrder, PaperProgramsAreUnchanged) {
  for (const auto& [name, specs] : paper_systems()) {
    const Loaded l = load_specs(specs, "");
    for (auto data : {DataSemantics::Tracked, DataSemantics::Abstract})
      EXPECT_TRUE(expect_same(l.system, data, name).has_value()) << name;
  }
}

TEST(PartialOrder, HandMadeProgramsAreUnchanged) {
  const std::vector<std::vector<std::string>> systems = {
      {"A=blocked-in-motion-a.pgcd", "B=blocked-in-motion-b.pgcd"},
      {"A=crossed-sends-a.pgcd", "B=crossed-sends-b.pgcd"},
      {"A=idle-forever-a.pgcd", "B=idle-forever-b.pgcd"},
      {"A=send-to-terminated-a.pgcd", "B=send-to-terminated-b.pgcd"},
      {"A=spurious-abstract-a.pgcd", "B=spurious-abstract-b.pgcd"},
      {"A=third-iteration-a.pgcd", "B=third-iteration-b.pgcd"},
      {"A=wrong-label-a.pgcd", "B=wrong-label-b.pgcd"},
      {"A=wrong-sender-a.pgcd", "B=wrong-sender-b.pgcd", "C=wrong-sender-c.pgcd"},
      {"B=wrong-sender-a.pgcd", "A=wrong-sender-b.pgcd", "C=wrong-sender-c.pgcd"},
      {"A=zeno-ping-pong-a.pgcd", "B=zeno-ping-pong-b.pgcd"},
      {"A=unread-counter.pgcd"},
  };
  for (const auto& specs : systems) {
    const Loaded l = load_specs(specs, "tests/checker/programs/");
    for (auto data : {DataSemantics::Tracked, DataSemantics::Abstract})
      EXPECT_TRUE(expect_same(l.system, data, specs[0]).has_value()) << specs[0];
  }
}

TEST(PartialOrder, RandomProgramSetsAreUnchanged) {
  int compared = 0, reduced = 0, deadlocks = 0, zenos = 0;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    const auto c = differential::generate_case(seed);
    TextSystem t;
    if (!load_text(c.programs, t)) continue;
    const auto data = seed % 3 == 0 ? DataSemantics::Abstract : DataSemantics::Tracked;
    const std::string what = "seed " + std::to_string(seed) + "\n" + c.describe();
    const auto r = expect_same(t.system, data, what, 200'000);
    if (!r) continue;
    ++compared;
    const CheckResult& on = r->on;
    const CheckResult& off = r->off;
    reduced += on.stats.states < off.stats.states;
    deadlocks += off.verdict == Verdict::Deadlock;
    zenos += off.verdict == Verdict::Zeno;
    if (::testing::Test::HasFailure()) break;  // one readable failure is enough
  }
  std::printf("compared %d random cases: %d reduced, %d deadlocks, %d Zeno\n", compared, reduced, deadlocks,
              zenos);
  EXPECT_GE(compared, 600);
  EXPECT_GT(deadlocks, 0);
  EXPECT_GT(reduced, compared / 4);
}

// The classic BFS cycle proviso (not needed for soundness, por.h) changes nothing that is reported.
TEST(PartialOrder, CycleProvisoChangesNothingReported) {
  int compared = 0;
  std::uint64_t states_without = 0, states_with = 0;
  for (std::uint64_t seed = 1000; seed < 1150; ++seed) {
    const auto c = differential::generate_case(seed);
    TextSystem t;
    if (!load_text(c.programs, t)) continue;
    frontend::Diagnostics diags;
    std::vector<Warning> warnings;
    const Model m = build_model(t.system, DataSemantics::Tracked, diags, warnings);
    if (diags.has_errors()) continue;
    ExploreLimits a;
    a.max_states = 200'000;
    a.partial_order_reduction = true;
    ExploreLimits b = a;
    b.cycle_proviso = true;
    const Exploration xa = explore(m, a);
    const Exploration xb = explore(m, b);
    if (!xa.complete || !xb.complete) continue;
    ++compared;
    states_without += xa.store.size();
    states_with += xb.store.size();
    EXPECT_LE(xa.store.size(), xb.store.size()) << "seed " << seed;
    EXPECT_EQ(xa.deadlock_count, xb.deadlock_count) << "seed " << seed;
    EXPECT_EQ(xa.rounds, xb.rounds) << "seed " << seed;
    EXPECT_EQ(xa.combos.size(), xb.combos.size()) << "seed " << seed;
    for (const auto& [k, v] : xa.combos) EXPECT_TRUE(xb.combos.count(k)) << "seed " << seed;
    EXPECT_EQ(find_zeno(m, xa).has_value(), find_zeno(m, xb).has_value()) << "seed " << seed;
  }
  std::printf("compared %d random cases: %llu states with POR, %llu with POR and the proviso\n", compared,
              static_cast<unsigned long long>(states_without), static_cast<unsigned long long>(states_with));
  EXPECT_GE(compared, 100);
}

// N independent pairs: A_i pings B_i and waits (Idle) for the pong, B_i waits for the ping, steps, and
// answers; a few local steps on each side. Without POR every interleaving of the pairs' zero-time
// steps between two rounds is stored (a product); with it one pair runs to its motion point at a time.
std::vector<differential::GeneratedProgram> ping_pong_pairs(int n) {
  // Built with streams: string concatenation here trips GCC 12's -Wrestrict false positive.
  std::vector<differential::GeneratedProgram> out;
  for (int i = 0; i < n; ++i) {
    std::ostringstream a, b, ta, tb;
    a << "A" << i;
    b << "B" << i;
    ta << "k = 0;\n"
          "while (true) {\n"
          "  k = k + 1;\n"
          "  send(" << b.str() << ", ping, 1);\n"
          "  receive(Idle) {\n"
          "    case pong() => skip;\n"
          "  }\n"
          "  Work();\n"
          "}\n";
    tb << "while (true) {\n"
          "  receive(Idle) {\n"
          "    case ping(x) => skip;\n"
          "  }\n"
          "  skip;\n"
          "  Step();\n"
          "  send(" << a.str() << ", pong);\n"
          "}\n";
    out.push_back({a.str(), a.str() + ".pgcd", ta.str()});
    out.push_back({b.str(), b.str() + ".pgcd", tb.str()});
  }
  return out;
}

TEST(PartialOrder, IndependentPairsCostASum) {
  std::uint64_t previous = 0;
  for (int n = 1; n <= 5; ++n) {
    TextSystem t;
    ASSERT_TRUE(load_text(ping_pong_pairs(n), t));
    const auto r = expect_same(t.system, DataSemantics::Tracked, "pairs " + std::to_string(n), 2'000'000);
    ASSERT_TRUE(r);
    const CheckResult& on = r->on;
    const CheckResult& off = r->off;
    EXPECT_EQ(on.verdict, Verdict::Ok);
    std::printf("pairs %d: %llu states with POR, %llu without\n", n,
                static_cast<unsigned long long>(on.stats.states),
                static_cast<unsigned long long>(off.stats.states));
    // Linear growth with POR: each extra pair adds a bounded number of states.
    if (n >= 3) {
      EXPECT_LE(on.stats.states, previous + 64) << n;
    }
    if (n >= 4) {
      EXPECT_LT(on.stats.states * 10, off.stats.states) << n;
    }
    previous = on.stats.states;
  }
}

// -j N: chunks of the frontier are expanded and their successors claimed in the concurrent store in
// parallel, but new states get the ids of the sequential order (state_store.h: the smallest candidate
// wins), so every result is identical to -j 1, not only the verdict and the combination set: states,
// transitions, trace, discovery order, limits. The full comparison is kept because it is that strong.
// -j 1 against -j 2 and -j 3; with `store` Tree or Codes, the flat store at -j 1 against that store
// (state_tree.h) at -j 1, 2 and 3.
void expect_same_for_jobs(const SystemSpec& system, DataSemantics data, bool por, std::uint64_t max_states,
                          const std::string& what, CheckOptions::Store store = CheckOptions::Store::Auto) {
  const bool forced = store != CheckOptions::Store::Auto;
  const CheckResult a = run(system, data, por, max_states, 1, forced ? CheckOptions::Store::Flat : store);
  const std::vector<unsigned> jobs_list = forced ? std::vector<unsigned>{1u, 2u, 3u} : std::vector<unsigned>{2u, 3u};
  for (unsigned jobs : jobs_list) {
    const CheckResult b = run(system, data, por, max_states, jobs, store);
    EXPECT_EQ(a.verdict, b.verdict) << what;
    EXPECT_EQ(a.complete, b.complete) << what;
    EXPECT_EQ(a.stats.states, b.stats.states) << what;
    EXPECT_EQ(a.stats.transitions, b.stats.transitions) << what;
    EXPECT_EQ(a.stats.rounds, b.stats.rounds) << what;
    EXPECT_EQ(a.deadlock_states, b.deadlock_states) << what;
    EXPECT_TRUE(a.combinations == b.combinations) << what;
    EXPECT_EQ(a.discovery_order, b.discovery_order) << what;
    EXPECT_EQ(a.lasso_start, b.lasso_start) << what;
    EXPECT_EQ(a.branches_taken, b.branches_taken) << what;
    ASSERT_EQ(a.trace.size(), b.trace.size()) << what;
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
      EXPECT_EQ(a.trace[i].text, b.trace[i].text) << what;
      EXPECT_EQ(a.trace[i].process, b.trace[i].process) << what;
    }
    ASSERT_EQ(a.final_state.size(), b.final_state.size()) << what;
    for (std::size_t i = 0; i < a.final_state.size(); ++i) EXPECT_EQ(a.final_state[i].text, b.final_state[i].text) << what;
  }
}

// The collect-deadlock family of bench/families/generate_family.py: workers W1..Wn and a collector C
// taking results and failures from any worker; a failed worker also sends `retry`, which C never
// takes: a deadlock. n = 4 has 533,596 states without POR: chunks of 4096, many states reached from
// several of a chunk (duplicate candidates), and a trace to the first deadlock.
std::vector<differential::GeneratedProgram> collect_deadlock(int n) {
  std::ostringstream acks;
  for (int i = 1; i < n; ++i) acks << (i > 1 ? "        else " : "        ") << "if (k == " << i << ") send(W" << i << ", ack, 0);\n";
  acks << "        else send(W" << n << ", ack, 0);\n";
  auto receive = [&](const char* label, const char* motion, const char* on_result) {
    std::ostringstream r;
    r << "    " << label << ": receive(" << motion << ") {\n"
      << "      case result(k) => {\n        " << on_result << "\n" << acks.str() << "      }\n"
      << "      case fail(k) => {\n" << acks.str() << "      }\n    }\n";
    return r.str();
  };
  std::ostringstream c;
  c << "got = 0;\nwhile (true) {\n  if (got == 0) {\n" << receive("CW", "Idle", "got = 1;") << "  } else {\n"
    << receive("CS", "Store", "got = 0;") << "  }\n}\n";
  std::vector<differential::GeneratedProgram> out{{"C", "C.pgcd", c.str()}};
  for (int i = 1; i <= n; ++i) {
    std::ostringstream w, name;
    name << "W" << i;
    w << "while (true) {\n  W" << i << "J: Work(" << i << ");\n  while (more) {\n    W" << i << "M: Work(" << i
      << ");\n  }\n  if (broken) {\n    send(C, fail, " << i << ");\n    send(C, retry, " << i
      << ");\n  } else {\n    send(C, result, " << i << ");\n  }\n  W" << i
      << "A: receive(C, Idle) {\n    case ack() => skip;\n  }\n}\n";
    out.push_back({name.str(), name.str() + ".pgcd", w.str()});
  }
  return out;
}

TEST(ParallelSearch, JobsGiveIdenticalResults) {
  int compared = 0;
  for (std::uint64_t seed = 2000; seed < 2200; ++seed) {
    const auto c = differential::generate_case(seed);
    TextSystem t;
    if (!load_text(c.programs, t)) continue;
    ++compared;
    const auto data = seed % 3 == 0 ? DataSemantics::Abstract : DataSemantics::Tracked;
    expect_same_for_jobs(t.system, data, seed % 2 == 0, 100'000, "seed " + std::to_string(seed));
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(compared, 150);
  // A larger state space (many chunks), and a search stopped by the state limit mid-chunk.
  TextSystem pairs;
  ASSERT_TRUE(load_text(ping_pong_pairs(4), pairs));
  expect_same_for_jobs(pairs.system, DataSemantics::Tracked, false, 2'000'000, "pairs 4");
  expect_same_for_jobs(pairs.system, DataSemantics::Tracked, false, 5'000, "pairs 4, limit");
}

// A family of half a million states with a deadlock (the parallel commit: which candidates are new,
// their ids, the children of each state and so the trace), and a limit inside a chunk of 4096.
TEST(ParallelSearch, JobsGiveIdenticalResultsOnAGeneratedFamily) {
  TextSystem t;
  ASSERT_TRUE(load_text(collect_deadlock(4), t));
  const CheckResult r = run(t.system, DataSemantics::Tracked, false, 2'000'000);
  EXPECT_EQ(r.verdict, Verdict::Deadlock);
  EXPECT_EQ(r.stats.states, 533'596u);
  expect_same_for_jobs(t.system, DataSemantics::Tracked, false, 2'000'000, "collect-deadlock 4");
  expect_same_for_jobs(t.system, DataSemantics::Tracked, false, 300'001, "collect-deadlock 4, limit");
}

// The tree and codes stores (state_tree.h, both layouts) against the flat one: on the random corpus
// (POR on and off, both data semantics, deadlocks, Zeno lassos, limits), on 4 ping-pong pairs (many
// chunks, and a limit inside one) and on collect-deadlock 4 (half a million states, a deadlock trace),
// the same verdicts, counts, combinations, discovery order and traces, for -j 1, 2 and 3.
void expect_store_gives_the_flat_results(CheckOptions::Store store, const std::string& name) {
  int compared = 0;
  for (std::uint64_t seed = 3000; seed < 3120; ++seed) {
    const auto c = differential::generate_case(seed);
    TextSystem t;
    if (!load_text(c.programs, t)) continue;
    ++compared;
    const auto data = seed % 3 == 0 ? DataSemantics::Abstract : DataSemantics::Tracked;
    expect_same_for_jobs(t.system, data, seed % 2 == 0, seed % 5 == 0 ? 300 : 100'000,
                         name + ", seed " + std::to_string(seed), store);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(compared, 90);
  TextSystem pairs;
  ASSERT_TRUE(load_text(ping_pong_pairs(4), pairs));
  expect_same_for_jobs(pairs.system, DataSemantics::Tracked, false, 2'000'000, name + ", pairs 4", store);
  expect_same_for_jobs(pairs.system, DataSemantics::Tracked, false, 5'000, name + ", pairs 4, limit", store);
  TextSystem collect;
  ASSERT_TRUE(load_text(collect_deadlock(4), collect));
  expect_same_for_jobs(collect.system, DataSemantics::Tracked, false, 2'000'000, name + ", collect-deadlock 4", store);
  // The bytes per state on the 8 processes of 4 pairs (the codes store's fewer than the flat one's).
  const CheckResult flat = run(pairs.system, DataSemantics::Tracked, false, 2'000'000, 1, CheckOptions::Store::Flat);
  const CheckResult other = run(pairs.system, DataSemantics::Tracked, false, 2'000'000, 1, store);
  if (store == CheckOptions::Store::Codes) {
    EXPECT_LT(other.stats.bytes_per_state, flat.stats.bytes_per_state);
  }
  std::printf("pairs 4, no POR: %llu states, %.2f bytes/state flat, %.2f %s\n",
              static_cast<unsigned long long>(flat.stats.states), flat.stats.bytes_per_state,
              other.stats.bytes_per_state, name.c_str());
}

TEST(TreeStore, SearchesGiveTheFlatStoresResultsForEveryJobs) {
  expect_store_gives_the_flat_results(CheckOptions::Store::Tree, "tree");
}

TEST(CodesStore, SearchesGiveTheFlatStoresResultsForEveryJobs) {
  expect_store_gives_the_flat_results(CheckOptions::Store::Codes, "codes");
}

}  // namespace
}  // namespace pgcd::checker::testing
