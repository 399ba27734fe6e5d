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

}  // namespace pgcd::geometry::testing
