// Tests of the runtime property's classifier (run_oracle.h) on fabricated pgcd-run results: an eligible
// run with a collision, an obstacle hit, a violated pre/annotation/containment or a deadlock disagrees;
// a run that leaves an inv or post is ineligible whatever else it shows; limits, undecided checks, input
// errors and missing JSON are never clean.
#include <gtest/gtest.h>

#include "run_oracle.h"

namespace pgcd::oracle {
namespace {

using C = RunVerdict::Class;
using nlohmann::json;

json run(const std::string& status, json violations = json::array()) {
  return json{{"model", "m.pgcdm"},        {"status", status},       {"message", "how it ended"}, {"end_time", "3"},
              {"violations", violations}, {"undecided", json::array()}, {"deadlocked", json::array()},
              {"events", json::array({json{{"kind", "motion-start"}, {"time", "0"}, {"process", "A"}, {"what", "Go(1, 0)"}}})}};
}

json violation(const std::string& check, double t, const std::string& message = "something") {
  return json{{"time", std::to_string(t)}, {"t", t}, {"check", check}, {"components", {"A"}}, {"message", message},
              {"state", {{"A.x", 1.0}}}};
}

TEST(RunOracle, CleanRuns) {
  EXPECT_EQ(classify_run(run("completed"), 0).cls, C::Clean);
  EXPECT_EQ(classify_run(run("until-reached"), 0).cls, C::Clean);
}

TEST(RunOracle, EligibleViolationsDisagree) {
  for (const char* check : {"collision", "pre", "annotation", "containment"}) {
    // pgcd-run --keep-going --until ends "until-reached" with exit 0 even after violations: the classifier
    // reads the violations, not the exit code.
    const RunVerdict v = classify_run(run("until-reached", json::array({violation(check, 1.5)})), 0);
    EXPECT_EQ(v.cls, C::Disagreement) << check;
    ASSERT_EQ(v.disagreements.size(), 1u) << check;
    EXPECT_EQ(v.disagreements[0].kind, check);
    EXPECT_NE(v.disagreements[0].line.find("A.x=1"), std::string::npos) << v.disagreements[0].line;
  }
  const RunVerdict obstacle =
      classify_run(run("violation", json::array({violation("collision", 2, "A and obstacle O0 overlap")})), 1);
  EXPECT_EQ(obstacle.cls, C::Disagreement);
  EXPECT_EQ(obstacle.disagreements.at(0).kind, "obstacle");
  // A check this classifier has never heard of is not waved through.
  EXPECT_EQ(classify_run(run("violation", json::array({violation("something-new", 2)})), 1).cls, C::Disagreement);
}

TEST(RunOracle, DeadlockDisagrees) {
  json r = run("deadlock");
  r["deadlocked"] = json::array({json{{"process", "B"}, {"status", "blocked"}, {"statement", "receive(Stay)"}}});
  const RunVerdict v = classify_run(r, 1);
  EXPECT_EQ(v.cls, C::Disagreement);
  ASSERT_EQ(v.disagreements.size(), 1u);
  EXPECT_EQ(v.disagreements[0].kind, "deadlock");
  EXPECT_NE(v.disagreements[0].line.find("B: blocked at receive(Stay)"), std::string::npos) << v.disagreements[0].line;
}

TEST(RunOracle, LeavingInvOrPostMakesARunIneligible) {
  for (const char* check : {"inv", "post", "invariant"}) {
    const RunVerdict v = classify_run(run("violation", json::array({violation(check, 1.0), violation("collision", 1.0)})), 1);
    EXPECT_EQ(v.cls, C::Ineligible) << check;
    EXPECT_EQ(v.ineligible.at(check), 1);
    EXPECT_TRUE(v.disagreements.empty());
    EXPECT_TRUE(v.before_ineligible.empty()) << "same time: not before";
  }
  // What happened strictly before is reported as a note, never as a disagreement.
  const RunVerdict v = classify_run(run("until-reached", json::array({violation("pre", 0.5), violation("inv", 1.0)})), 0);
  EXPECT_EQ(v.cls, C::Ineligible);
  ASSERT_EQ(v.before_ineligible.size(), 1u);
  EXPECT_EQ(v.before_ineligible[0].kind, "pre");
}

TEST(RunOracle, NoVerdictIsNeverClean) {
  EXPECT_EQ(classify_run(run("limit"), 3).cls, C::Limit);
  EXPECT_EQ(classify_run(run("idle-forever"), 1).cls, C::IdleForever);
  json u = run("completed");
  u["undecided"] = json::array({"A and B: no exact test"});
  EXPECT_EQ(classify_run(u, 3).cls, C::Undecided);
  EXPECT_EQ(classify_run(run("input-error"), 2).cls, C::InputError);
  EXPECT_EQ(classify_run(json(), 2).cls, C::InputError);
  EXPECT_EQ(classify_run(json(), 134).cls, C::Error);
  EXPECT_EQ(classify_run(run("completed"), 124).cls, C::Error);        // timeout
  EXPECT_EQ(classify_run(run("completed"), 1).cls, C::Error);          // exit 1 with nothing to show for it
  EXPECT_EQ(classify_run(run("replay-diverged"), 3).cls, C::Undecided);  // exit 3: no verdict
}

TEST(RunOracle, Fingerprints) {
  EXPECT_EQ(run_fingerprint(run("completed")), run_fingerprint(run("completed")));
  json other = run("completed");
  other["events"][0]["what"] = "Go(2, 0)";
  EXPECT_NE(run_fingerprint(run("completed")), run_fingerprint(other));
}

}  // namespace
}  // namespace pgcd::oracle
