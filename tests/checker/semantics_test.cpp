// The public next-state interface (pgcd/checker/semantics.h) against the explorer: a plain
// breadth-first search through it finds exactly the states, rounds, combinations and verdict that
// check_communication finds without partial-order reduction, on the paper programs, random program
// sets and a model with durations; and its time steps carry the exact lengths of the durations.
#include "pgcd/checker/semantics.h"

#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "pgcd/frontend/model_loader.h"
#include "pgcd/frontend/source.h"
#include "program_generator.h"
#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

struct Walk {
  std::size_t states = 0;
  std::uint64_t rounds = 0;
  std::uint64_t deadlocks = 0;
  std::set<Combination> combinations;
  std::vector<std::string> lengths;  // of the time steps, in BFS order ("3", "1/2")
  bool complete = true;
};

Walk walk(const Semantics& sem, std::size_t max_states = 400'000) {
  Walk w;
  std::unordered_set<std::string> seen;
  std::deque<SystemState> frontier;
  frontier.push_back(sem.initial());
  seen.insert(frontier.back().bytes);
  while (!frontier.empty()) {
    if (seen.size() > max_states) {
      w.complete = false;
      break;
    }
    const SystemState s = frontier.front();
    frontier.pop_front();
    std::vector<SemanticStep> steps = sem.zero_time_steps(s);
    if (steps.empty()) {
      std::string error;
      if (auto t = sem.time_step(s, &error)) {
        ++w.rounds;
        w.combinations.insert(t->step.motions);
        w.lengths.push_back(std::to_string(t->length_num) + (t->length_den == 1 ? "" : "/" + std::to_string(t->length_den)));
        steps.push_back(std::move(*t));
      } else {
        EXPECT_TRUE(error.empty()) << error;
        EXPECT_EQ(sem.deadlocked(s), !sem.all_terminated(s));
        if (sem.deadlocked(s)) ++w.deadlocks;
      }
    } else {
      EXPECT_FALSE(sem.deadlocked(s));
      EXPECT_FALSE(sem.time_step(s).has_value());  // maximal progress: no time step beside a zero-time one
      for (const auto& st : steps) EXPECT_EQ(st.length_num, 0);
    }
    for (auto& st : steps)
      if (seen.insert(st.next.bytes).second) frontier.push_back(std::move(st.next));
  }
  w.states = seen.size();
  return w;
}

void expect_same_as_explorer(const SystemSpec& system, DataSemantics data, const std::string& what) {
  CheckOptions o;
  o.data = data;
  o.partial_order_reduction = false;
  o.max_states = 400'000;
  frontend::Diagnostics diags;
  const CheckResult r = check_communication(system, o, diags);
  if (!r.complete) return;
  frontend::Diagnostics sem_diags;
  const auto sem = Semantics::build(system, data, sem_diags);
  ASSERT_TRUE(sem) << what;
  const Walk w = walk(*sem);
  ASSERT_TRUE(w.complete) << what;
  EXPECT_EQ(w.states, r.stats.states) << what;
  EXPECT_EQ(w.rounds, r.stats.rounds) << what;
  EXPECT_EQ(w.deadlocks, r.deadlock_states) << what;
  const std::set<Combination> explored(r.combinations.begin(), r.combinations.end());
  EXPECT_TRUE(w.combinations == explored) << what << ": " << w.combinations.size() << " vs " << explored.size();
  EXPECT_EQ(sem->process_count(), system.size());
}

TEST(Semantics, PaperProgramsWalkLikeTheExplorer) {
  const std::vector<std::vector<std::pair<std::string, std::string>>> systems = {
      {{"A", "models/fetch/arm.pgcd"}, {"C", "models/fetch/cart.pgcd"}},
      {{"Arm", "models/handover/arm.pgcd"}, {"Cart", "models/handover/cart.pgcd"}, {"Carrier", "models/handover/carrier.pgcd"}},
      {{"Arm", "models/twist-and-turn/arm.pgcd"}, {"Cart", "models/twist-and-turn/cart.pgcd"},
       {"Carrier", "models/twist-and-turn/carrier.pgcd"}},
      {{"Arm", "models/underpass/arm.pgcd"}, {"Cart", "models/underpass/cart.pgcd"}, {"Carrier", "models/underpass/carrier.pgcd"}},
  };
  for (const auto& procs : systems) {
    std::vector<std::pair<std::string, std::string>> paths;
    for (const auto& [name, rel] : procs) paths.push_back({name, source_path(rel)});
    const Loaded l = load(paths);
    for (auto data : {DataSemantics::Tracked, DataSemantics::Abstract})
      expect_same_as_explorer(l.system, data, procs.front().second);
  }
}

TEST(Semantics, RandomProgramSetsWalkLikeTheExplorer) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const auto c = differential::generate_case(seed);
    std::deque<frontend::Program> programs;
    SystemSpec system;
    bool ok = true;
    for (const auto& p : c.programs) {
      frontend::Diagnostics diags;
      auto prog = frontend::parse_program_text(p.text, p.path, diags);
      if (!prog) {
        ok = false;
        break;
      }
      programs.push_back(std::move(*prog));
      system.push_back({p.name, &programs.back()});
    }
    if (!ok) continue;
    const auto data = seed % 3 == 0 ? DataSemantics::Abstract : DataSemantics::Tracked;
    expect_same_as_explorer(system, data, "seed " + std::to_string(seed) + "\n" + c.describe());
    ++compared;
    if (::testing::Test::HasFailure()) break;  // one readable failure is enough
  }
  EXPECT_GE(compared, 150);
}

// models/durations: a 3-unit drive against three 1-unit turns; the steps last 1, 1, 1, then 1 each.
TEST(Semantics, TimeStepsCarryTheDurations) {
  frontend::Diagnostics diags;
  auto model = frontend::load_model(source_path("models/durations/model.pgcdm"), diags);
  ASSERT_TRUE(model);
  auto info = frontend::check_model(*model, diags);
  ASSERT_TRUE(info);
  const SystemSpec system = system_of_model(*model, *info);
  const auto sem = Semantics::build(system, DataSemantics::Tracked, diags);
  ASSERT_TRUE(sem);
  EXPECT_TRUE(sem->timed());
  expect_same_as_explorer(system, DataSemantics::Tracked, "durations");
  const Walk w = walk(*sem);
  ASSERT_FALSE(w.lengths.empty());
  for (const auto& l : w.lengths) EXPECT_EQ(l, "1");
  // The first step starts the drive, which continues: its entry neither ends nor is new later.
  const SemanticStep first = *sem->time_step([&] {
    SystemState s = sem->initial();
    for (auto z = sem->zero_time_steps(s); !z.empty(); z = sem->zero_time_steps(s)) s = z.front().next;
    return s;
  }());
  ASSERT_EQ(first.step.motions.size(), 2u);
  EXPECT_TRUE(first.step.motions[0].starts);
  EXPECT_FALSE(first.step.motions[0].ends);
  EXPECT_EQ(first.step.kind, StepKind::Round);
}

TEST(Semantics, InputErrorsGiveNoSemantics) {
  frontend::Diagnostics diags;
  SystemSpec system = {{"A", nullptr}};
  EXPECT_EQ(Semantics::build(system, DataSemantics::Tracked, diags), nullptr);
  EXPECT_TRUE(diags.has_errors());
}

}  // namespace
}  // namespace pgcd::checker::testing
