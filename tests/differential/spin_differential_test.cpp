// The differential oracle: check_communication and SPIN (on emit_promela's independent
// encoding) must give the same deadlock verdict and the same set of motion-primitive combinations.
//
// SPIN is required: without it these tests fail (CI installs it), they never skip.
// Knobs (environment): PGCD_DIFF_SEEDS (default 200), PGCD_DIFF_FIRST_SEED (default 1),
// PGCD_DIFF_JOBS (parallel SPIN runs, default 2), PGCD_DIFF_BATCH (cases per SPIN run, default 8).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "differential_case.h"
#include "pgcd/checker/promela.h"
#include "pgcd/frontend/parser.h"
#include "program_generator.h"
#include "spin_runner.h"

namespace pgcd::differential {
namespace {

using checker::DataSemantics;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtoull(v, nullptr, 10) : fallback;
}

// Fails the current test (never skips) when SPIN or the C compiler is missing.
bool require_spin() {
  std::string why;
  if (spin_available({}, &why)) return true;
  ADD_FAILURE() << "The differential tests need SPIN: " << why;
  return false;
}

const char* name(DataSemantics d) { return d == DataSemantics::Tracked ? "tracked" : "abstract"; }

GeneratedProgram text_program(const std::string& process, const std::string& text) {
  return {process, "hand/" + process + ".pgcd", text};
}

TEST(SpinDifferential, SpinIsInstalled) { require_spin(); }

// ------------------------------------------------------------------ the generator alone

TEST(ProgramGenerator, IsDeterministicPerSeed) {
  for (std::uint64_t seed : {1ull, 2ull, 77ull, 123456789ull}) {
    EXPECT_EQ(generate_case(seed).describe(), generate_case(seed).describe()) << seed;
  }
  EXPECT_NE(generate_case(1).describe(), generate_case(2).describe());
}

TEST(ProgramGenerator, ProgramsParseAndCoverTheFeatures) {
  std::map<std::string, int> seen;
  const std::vector<std::string> features = {"send(", "receive(", "receive(A, ", "while (true)", "exit(0)",
                                             " = i0 + 1", "while (i0 < ", "sensor > 0", "if (", "} else {"};
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    GeneratedCase gc = generate_case(seed);
    ASSERT_GE(gc.programs.size(), 2u);
    ASSERT_LE(gc.programs.size(), 5u);
    for (const auto& p : gc.programs) {
      frontend::Diagnostics diags;
      auto prog = frontend::parse_program_text(p.text, p.path, diags);
      std::ostringstream os;
      diags.print(os);
      ASSERT_TRUE(prog.has_value()) << gc.describe() << os.str();
      for (const auto& f : features) seen[f] += p.text.find(f) != std::string::npos ? 1 : 0;
    }
  }
  for (const auto& f : features) EXPECT_GT(seen[f], 5) << "the generator rarely writes '" << f << "'";
}

// ------------------------------------------------------------------ hand-checked cases
// The expected verdicts are worked out by hand from SEMANTICS.md §3-4; both tools must match them
// (so a bug shared by the two cannot hide here).

struct HandCase {
  const char* title;
  std::vector<GeneratedProgram> programs;
  bool deadlock;
  int combos;  // expected number of distinct combinations (tracked data), -1: not checked
};

std::vector<HandCase> hand_cases() {
  return {
      {"send to a terminated process",
       {text_program("A", "Move(1);\n"), text_program("B", "Move(2);\nMove(3);\nsend(A, hi);\n")},
       true,
       2},
      {"crossed sends", {text_program("A", "send(B, x);\nreceive(Idle) { case y() => skip; }\n"),
                         text_program("B", "send(A, y);\nreceive(Idle) { case x() => skip; }\n")},
       true,
       0},
      {"wrong label", {text_program("A", "send(B, nope);\n"), text_program("B", "receive(Idle) { case ok() => skip; }\n")},
       true,
       0},
      {"wrong sender",
       {text_program("A", "send(B, ok);\n"), text_program("B", "receive(C, Idle) { case ok() => skip; }\n"),
        text_program("C", "Move(1);\n")},
       true,
       0},
      {"sender blocked while the receiver is in a plain motion",
       {text_program("A", "send(B, ok);\n"), text_program("B", "Move(1);\nreceive(Idle) { case ok() => skip; }\n")},
       true,
       0},
      {"the receiver waits (idle rounds) until the sender is done moving",
       {text_program("A", "Move(1);\nMove(2);\nsend(B, ok, 7);\n"),
        text_program("B", "receive(A, Idle) { case ok(v) => Step(v); }\n")},
       false,
       3},
      {"idle forever is not a deadlock",
       {text_program("A", "Move(1);\n"), text_program("B", "receive(Idle) { case ok() => skip; }\n")},
       false,
       2},
      {"deadlock only in a tracked counter's third iteration",
       {text_program("A", "i = 0;\nwhile (i < 3) {\n  if (i == 2) { send(B, late); } else { send(B, ok); }\n"
                          "  Move(i);\n  i = i + 1;\n}\n"),
        text_program("B", "while (true) {\n  receive(A, Idle) { case ok() => skip; }\n}\n")},
       true,
       2},
      {"zeno ping-pong is not a deadlock",
       {text_program("A", "while (true) { send(B, ping); receive(Idle) { case pong() => skip; } }\n"),
        text_program("B", "while (true) { receive(Idle) { case ping() => send(A, pong); } }\n")},
       false,
       0},
      {"a condition on an untracked sensor takes both branches",
       {text_program("A", "if (sensor > 0) { Move(1); } else { Move(2); }\n")}, false, 2},
      {"terminated processes park with their last motion",
       {text_program("A", "L1: Move(1);\n"), text_program("B", "Move(1);\nMove(2);\n")},
       false,
       2},
      // The original's syntax: checkpoint is a zero-time no-op, a receive without cases and a
      // receive from the process itself never fire, trailing commas change nothing.
      {"a checkpoint is no motion, so the sender meets the receive",
       {text_program("A", "checkpoint(1);\nreceive(B, Idle) { case m() => skip; }\nMove(1);\ncheckpoint(2, b);\n"),
        text_program("B", "send(A, m);\ncheckpoint(1);\nMove(2);\n")},
       false,
       1},
      {"a receive without cases waits for ever",
       {text_program("A", "receive(B, Idle) { }\n"), text_program("B", "Move(1);\n")}, false, 2},
      {"a send to a receive without cases deadlocks",
       {text_program("A", "receive(Idle) {}\n"), text_program("B", "send(A, m);\n")}, true, 0},
      {"a receive from the process itself never fires",
       {text_program("A", "receive(A, Idle) { case m() => skip; }\n"), text_program("B", "Move(1);\nsend(A, m);\n")},
       true,
       1},
      {"trailing commas",
       {text_program("A", "Move(1, 2,);\nsend(B, m, 3,);\n"),
        text_program("B", "receive(A, Wait(1,)) { case m(x,) => Step(x,); }\n")},
       false,
       2},
  };
}

// Runs f(0..n-1) on PGCD_DIFF_JOBS threads (each SPIN run is a separate process).
template <class F>
void parallel_for(std::size_t n, F f) {
  const unsigned jobs = static_cast<unsigned>(std::max<std::uint64_t>(1, env_or("PGCD_DIFF_JOBS", 2)));
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < jobs; ++j) {
    threads.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) f(i);
    });
  }
  for (auto& t : threads) t.join();
}

TEST(SpinDifferential, HandCheckedCases) {
  if (!require_spin()) return;
  const std::vector<HandCase> cases = hand_cases();
  const std::vector<DataSemantics> modes = {DataSemantics::Tracked, DataSemantics::Abstract};
  std::vector<CaseOutcome> outcomes(cases.size() * modes.size());
  parallel_for(outcomes.size(), [&](std::size_t i) {
    outcomes[i] = run_differential(cases[i / modes.size()].programs, modes[i % modes.size()]);
  });
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const HandCase& hc = cases[i / modes.size()];
    const DataSemantics d = modes[i % modes.size()];
    {
      const CaseOutcome& o = outcomes[i];
      SCOPED_TRACE(std::string(hc.title) + " (" + name(d) + ")");
      ASSERT_NE(o.status, CaseOutcome::Status::Error) << o.message;
      EXPECT_EQ(o.status, CaseOutcome::Status::Agree) << describe(o);
      const bool spurious_in_abstract = std::string(hc.title).find("third iteration") != std::string::npos;
      if (d == DataSemantics::Tracked || !spurious_in_abstract) {
        EXPECT_EQ(o.spin_deadlock, hc.deadlock) << describe(o);
      } else {
        EXPECT_TRUE(o.spin_deadlock) << "abstract data over-approximates: the late send is possible";
      }
      if (d == DataSemantics::Tracked && hc.combos >= 0) {
        EXPECT_EQ(o.spin_combos.size(), static_cast<std::size_t>(hc.combos)) << describe(o);
      }
    }
  }
}

// The emitter refuses what it cannot represent rather than emit a model that means something else.
TEST(SpinDifferential, EmitterRefusesRealArithmeticInTrackedConditions) {
  frontend::Diagnostics diags;
  auto prog = frontend::parse_program_text("x = 1.5;\nif (x > 1) { Move(1); }\n", "real.pgcd", diags);
  ASSERT_TRUE(prog.has_value());
  checker::SystemSpec sys{{"A", &*prog}};
  EXPECT_FALSE(checker::emit_promela(sys, DataSemantics::Tracked, diags).has_value());
  EXPECT_TRUE(diags.has_errors());
  // Under the paper's abstraction the condition is not evaluated, so the same program is fine.
  frontend::Diagnostics d2;
  EXPECT_TRUE(checker::emit_promela(sys, DataSemantics::Abstract, d2).has_value());
}

TEST(SpinDifferential, EmitterRefusesWhatItCannotRepresentAndAcceptsUntrackedReals) {
  struct Case {
    const char* a;
    const char* b;
    bool ok;
  };
  const std::vector<Case> cases = {
      {"x = 3;\nif (x / 2 > 1) { Move(1); }\n", "skip;\n", false},             // division
      {"send(B, p, Pnt(1, 2, 3));\n", "receive(Idle) { case p(v) => Move(v); }\n", false},  // a tracked point
      {"send(B, p, 2.5);\n", "receive(Idle) { case p(v) => skip; }\n", true},  // unused payload
      {"if (sqrt(C_x ** 2) > 0.1) { Move(2.5, Pnt(1, 0, 0)); }\n", "skip;\n", true},  // untracked
      {"x = 7;\nMove(x % 3, -x);\n", "skip;\n", true},
  };
  for (const auto& c : cases) {
    frontend::Diagnostics diags;
    auto a = frontend::parse_program_text(c.a, "a.pgcd", diags);
    auto b = frontend::parse_program_text(c.b, "b.pgcd", diags);
    ASSERT_TRUE(a && b) << c.a << c.b;
    checker::SystemSpec sys{{"A", &*a}, {"B", &*b}};
    EXPECT_EQ(checker::emit_promela(sys, DataSemantics::Tracked, diags).has_value(), c.ok) << c.a << c.b;
    EXPECT_EQ(diags.has_errors(), !c.ok) << c.a << c.b;
  }
}

TEST(SpinDifferential, MissingSpinIsReportedClearly) {
  SpinOptions o;
  o.spin = "spin-that-does-not-exist";
  std::string why;
  EXPECT_FALSE(spin_available(o, &why));
  EXPECT_NE(why.find("SPIN"), std::string::npos) << why;
}

// ------------------------------------------------------------------ the paper's programs

struct PaperCase {
  const char* dir;
  std::vector<std::pair<std::string, std::string>> processes;  // name, file in the model dir
  std::size_t combos;
};

TEST(SpinDifferential, PaperPrograms) {
  if (!require_spin()) return;
  const std::string root = std::string(PGCD_SOURCE_ROOT) + "/models/";
  const std::vector<PaperCase> cases = {
      {"fetch", {{"A", "arm.pgcd"}, {"C", "cart.pgcd"}}, 5},
      {"handover", {{"Arm", "arm.pgcd"}, {"Cart", "cart.pgcd"}, {"Carrier", "carrier.pgcd"}}, 6},
      {"twist-and-turn", {{"Arm", "arm.pgcd"}, {"Cart", "cart.pgcd"}, {"Carrier", "carrier.pgcd"}}, 3},
      {"underpass", {{"Arm", "arm.pgcd"}, {"Cart", "cart.pgcd"}, {"Carrier", "carrier.pgcd"}}, 13},
  };
  for (const auto& pc : cases) {
    std::vector<GeneratedProgram> programs;
    for (const auto& [proc, file] : pc.processes) {
      GeneratedProgram g;
      std::string error;
      ASSERT_TRUE(load_program(proc, root + pc.dir + "/" + file, &g, &error)) << error;
      programs.push_back(std::move(g));
    }
    for (DataSemantics d : {DataSemantics::Tracked, DataSemantics::Abstract}) {
      SCOPED_TRACE(std::string(pc.dir) + " (" + name(d) + ")");
      CaseOutcome o = run_differential(programs, d);
      ASSERT_NE(o.status, CaseOutcome::Status::Error) << o.message;
      EXPECT_EQ(o.status, CaseOutcome::Status::Agree) << describe(o);
      EXPECT_FALSE(o.spin_deadlock);
      EXPECT_EQ(o.spin_combos.size(), pc.combos) << describe(o);
    }
  }
}

// The original deadlocked with 12 or 14 Idles (terminated processes stopped time); ours parks them.
TEST(SpinDifferential, UnderpassCartWithTwelveOrFourteenIdles) {
  if (!require_spin()) return;
  const std::string root = std::string(PGCD_SOURCE_ROOT);
  for (int idles : {12, 14}) {
    std::vector<GeneratedProgram> programs(3);
    std::string error;
    ASSERT_TRUE(load_program("Arm", root + "/models/underpass/arm.pgcd", &programs[0], &error)) << error;
    ASSERT_TRUE(load_program("Cart", root + "/tests/corpus/programs/underpass-cart-" + std::to_string(idles) +
                                         "-idles.pgcd",
                             &programs[1], &error))
        << error;
    ASSERT_TRUE(load_program("Carrier", root + "/models/underpass/carrier.pgcd", &programs[2], &error)) << error;
    for (DataSemantics d : {DataSemantics::Tracked, DataSemantics::Abstract}) {
      SCOPED_TRACE(std::to_string(idles) + " idles (" + name(d) + ")");
      CaseOutcome o = run_differential(programs, d);
      ASSERT_NE(o.status, CaseOutcome::Status::Error) << o.message;
      EXPECT_EQ(o.status, CaseOutcome::Status::Agree) << describe(o);
      EXPECT_FALSE(o.spin_deadlock);
      bool parked = false;
      for (const auto& c : o.spin_combos) parked = parked || c.find("=parked@") != std::string::npos;
      EXPECT_TRUE(parked) << "a process that finished first must appear parked:\n" << describe(o);
    }
  }
}

// ------------------------------------------------------------------ generated cases

TEST(SpinDifferential, GeneratedCases) {
  if (!require_spin()) return;
  const std::uint64_t count = env_or("PGCD_DIFF_SEEDS", 200);
  const std::uint64_t first = env_or("PGCD_DIFF_FIRST_SEED", 1);
  const unsigned jobs = static_cast<unsigned>(std::max<std::uint64_t>(1, env_or("PGCD_DIFF_JOBS", 2)));

  const std::uint64_t batch = std::max<std::uint64_t>(1, env_or("PGCD_DIFF_BATCH", 8));

  std::atomic<std::uint64_t> next{0};
  std::mutex mu;
  std::vector<std::string> failures;
  std::uint64_t deadlocks = 0;
  std::uint64_t zenos = 0;
  std::uint64_t combos = 0;
  std::uint64_t skipped = 0;
  double spin_seconds = 0.0;
  auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (;;) {
      const std::uint64_t begin = next.fetch_add(batch);
      if (begin >= count) return;
      const std::uint64_t end = std::min(count, begin + batch);
      std::vector<GeneratedCase> gcs;
      std::vector<DifferentialInput> inputs;
      for (std::uint64_t i = begin; i < end; ++i) {
        const std::uint64_t seed = first + i;
        gcs.push_back(generate_case(seed));
        // Alternate the data semantics by seed, so both are covered at the cost of one SPIN run.
        inputs.push_back({gcs.back().programs, seed % 2 == 0 ? DataSemantics::Tracked : DataSemantics::Abstract});
      }
      std::vector<CaseOutcome> outcomes = run_differential_batch(inputs);
      std::lock_guard<std::mutex> lock(mu);
      for (std::size_t j = 0; j < outcomes.size(); ++j) {
        const CaseOutcome& o = outcomes[j];
        spin_seconds += o.spin_seconds;
        if (o.status == CaseOutcome::Status::Skipped) {
          ++skipped;
          continue;
        }
        if (o.status != CaseOutcome::Status::Agree) {
          failures.push_back((o.status == CaseOutcome::Status::Error ? "ERROR" : "DISAGREEMENT") +
                             std::string(" (") + name(inputs[j].data) + " data) " + gcs[j].describe() + describe(o));
          continue;
        }
        deadlocks += o.spin_deadlock ? 1 : 0;
        zenos += o.verdict == checker::Verdict::Zeno ? 1 : 0;
        combos += o.spin_combos.size();
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::cout << "[differential] " << count << " cases from seed " << first << " on " << jobs << " jobs: " << wall
            << " s wall, " << spin_seconds / static_cast<double>(count) << " s SPIN per case; " << deadlocks
            << " deadlock, " << zenos << " zeno, " << combos << " combinations, " << skipped << " skipped (over " << kMaxCheckerStates
            << " checker states), " << failures.size() << " failures\n";
  for (const auto& f : failures) ADD_FAILURE() << f;
  // The generator must keep nearly every case comparable and produce both verdicts often, or the
  // comparison says little.
  EXPECT_LE(skipped, count / 50);
  EXPECT_GT(deadlocks, count / 5);
  EXPECT_LT(deadlocks, count - count / 5);
}

}  // namespace
}  // namespace pgcd::differential
