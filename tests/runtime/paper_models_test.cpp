// pgcd-run as the second judge of pgcd-mc: the models that `pgcd-mc --collisions` proves (the collisions
// tests assert those proofs) run without a collision and with every footprint inside its motion footprint.
// Twist and Turn as intended also runs clean of collisions, but its RotateAndGrab and RotateAndPut cannot be
// executed within their contract by any continuous motion (models/twist-and-turn/README.md): the run reports
// exactly those invariant violations, and nothing else.
#include <gtest/gtest.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "pgcd/cli/run_simulator.h"

namespace pgcd::runtime {
namespace {

nlohmann::json run_model(const std::string& relative) {
  std::ostringstream out, err;
  const int status = cli::run_simulator({std::string(PGCD_SOURCE_ROOT) + "/" + relative, "--json", "--keep-going"}, out, err);
  nlohmann::json j = nlohmann::json::parse(out.str(), nullptr, false);
  if (!j.is_discarded()) j["exit_status"] = status;
  return j;
}

TEST(PaperModels, ProvedModelsRunWithoutViolation) {
  for (const char* model : {"models/fetch/as-intended.pgcdm", "models/handover/as-intended.pgcdm",
                            "models/underpass/as-intended.pgcdm", "models/durations/model.pgcdm",
                            "models/fetch-payloads/model.pgcdm"}) {
    SCOPED_TRACE(model);
    const nlohmann::json r = run_model(model);
    ASSERT_FALSE(r.is_discarded());
    EXPECT_EQ(r["exit_status"], 0) << r.dump(1);
    EXPECT_EQ(r["status"], "completed") << r["message"];
    EXPECT_TRUE(r["violations"].empty()) << r["violations"].dump(1);
    EXPECT_TRUE(r["undecided"].empty()) << r["undecided"].dump(1);
    EXPECT_GT(r["samples"].get<int>(), 100);
  }
}

TEST(PaperModels, TwistAndTurnAsIntendedOnlyBreaksTheRotateInvariants) {
  const nlohmann::json r = run_model("models/twist-and-turn/as-intended.pgcdm");
  ASSERT_FALSE(r.is_discarded());
  EXPECT_EQ(r["exit_status"], 1);
  ASSERT_FALSE(r["violations"].empty());
  for (const auto& v : r["violations"]) {
    EXPECT_EQ(v["check"], "inv") << v.dump(1);
    const std::string message = v["message"];
    EXPECT_TRUE(message.find("RotateAndGrab") != std::string::npos || message.find("RotateAndPut") != std::string::npos) << message;
  }
  EXPECT_TRUE(r["undecided"].empty()) << r["undecided"].dump(1);
}

}  // namespace
}  // namespace pgcd::runtime
