// pgcd-run as the second judge of pgcd-mc: the models that `pgcd-mc --collisions` proves (the collisions
// tests assert those proofs) run without a collision, with every footprint inside its motion footprint and
// every motion within its contract. Twist and Turn as intended is one of them since its RotateAndGrab and
// RotateAndPut contracts were repaired: before, no continuous motion met them, and the run reported their
// invariants broken at t = 0.01 and t = 2.01 (models/twist-and-turn/README.md).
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
                            "models/twist-and-turn/as-intended.pgcdm", "models/underpass/as-intended.pgcdm",
                            "models/durations/model.pgcdm", "models/fetch-payloads/model.pgcdm"}) {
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

// Handover as published: the carts overlap (fact sheet; pgcd-mc refutes it), and the run finds it with its
// time: the Cart and the Carrier meet at t = 0.84, while the Carrier drives in.
TEST(PaperModels, AsPublishedHandoverShowsTheCartsOverlapWithItsTime) {
  const nlohmann::json r = run_model("models/handover/as-published.pgcdm");
  ASSERT_FALSE(r.is_discarded());
  EXPECT_EQ(r["exit_status"], 1) << r["message"];
  const nlohmann::json* first = nullptr;
  for (const nlohmann::json& v : r["violations"]) {
    if (v["check"] != "collision") continue;
    const auto parts = v["components"].get<std::vector<std::string>>();
    if (parts == std::vector<std::string>{"Cart", "Carrier"}) {
      first = &v;
      break;
    }
  }
  ASSERT_NE(first, nullptr) << r["violations"].dump(1);
  EXPECT_EQ((*first)["time"], "0.84");
}

}  // namespace
}  // namespace pgcd::runtime
