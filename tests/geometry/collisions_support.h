// Shared by the end-to-end collision tests: a model loaded and checked, its communication check, and its
// VCs generated and decided (what `pgcd-mc --collisions MODEL` does).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "model_test_support.h"
#include "pgcd/checker/check.h"
#include "pgcd/checker/system.h"
#include "pgcd/geometry/collisions.h"

namespace pgcd::geometry::testing {

struct CollisionRun {
  std::unique_ptr<frontend::testing::Checked> checked;
  checker::CheckResult communication;
  std::optional<CollisionReport> report;  // set only when the communication check is ok
};

// With `expect_ok`, a communication verdict other than ok is a test failure.
inline std::shared_ptr<CollisionRun> run_collisions(const std::string& path, bool expect_ok = true) {
  auto run = std::make_shared<CollisionRun>();
  run->checked = frontend::testing::load_and_check(path);
  if (!run->checked->info) {
    ADD_FAILURE() << path << ":\n" << frontend::testing::all_diagnostics(run->checked->diags);
    return run;
  }
  const checker::SystemSpec system = checker::system_of_model(*run->checked->model, *run->checked->info);
  frontend::Diagnostics diags;
  run->communication = checker::check_communication(system, checker::CheckOptions{}, diags);
  if (expect_ok) {
    EXPECT_EQ(run->communication.verdict, checker::Verdict::Ok) << path;
  }
  if (run->communication.verdict != checker::Verdict::Ok) return run;
  run->report = check_collisions(*run->checked->info, run->communication, DischargeOptions{});
  return run;
}

// Whether the pair `id` names ("c1/pre-collision/A/B", as its VC would be named) is one the broad phase
// proved apart: no VC, but two members of its group whose bounds are strictly apart along an axis.
inline bool apart_by_broad_phase(const CollisionReport& r, const std::string& id) {
  for (std::size_t g = 0; g < r.set.groups.size(); ++g) {
    const FootprintGroup& group = r.set.groups[g];
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      for (std::size_t j = i + 1; j < group.members.size(); ++j) {
        if (!group.pairs(i, j) || pair_vc(r.set, group, i, j).id != id) continue;
        const auto& a = r.groups[g].bounds[i];
        const auto& b = r.groups[g].bounds[j];
        if (!a || !b) return false;
        for (std::size_t k = 0; k < 3; ++k)
          if ((*a)[1][k] < (*b)[0][k] || (*b)[1][k] < (*a)[0][k]) return true;
        return false;
      }
    }
  }
  return false;
}

}  // namespace pgcd::geometry::testing
