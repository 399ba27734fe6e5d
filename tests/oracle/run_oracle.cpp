#include "run_oracle.h"

#include <functional>
#include <limits>
#include <sstream>

namespace pgcd::oracle {

const char* to_string(RunVerdict::Class c) {
  switch (c) {
    case RunVerdict::Class::Clean: return "clean";
    case RunVerdict::Class::Disagreement: return "disagreement";
    case RunVerdict::Class::Ineligible: return "ineligible";
    case RunVerdict::Class::IdleForever: return "idle-forever";
    case RunVerdict::Class::Limit: return "limit";
    case RunVerdict::Class::Undecided: return "undecided";
    case RunVerdict::Class::InputError: return "input-error";
    case RunVerdict::Class::Error: return "error";
  }
  return "?";
}

namespace {

std::string str(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "";
  const nlohmann::json& v = j[key];
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

double time_of(const nlohmann::json& v) {
  if (v.is_object() && v.contains("t") && v["t"].is_number()) return v["t"].get<double>();
  return std::numeric_limits<double>::infinity();
}

std::string state_text(const nlohmann::json& v) {
  if (!v.is_object() || !v.contains("state") || !v["state"].is_object()) return "";
  std::string s;
  for (const auto& [k, x] : v["state"].items()) s += " " + k + "=" + x.dump();
  return s;
}

std::string line_of(const nlohmann::json& v) {
  std::string l = "t=" + str(v, "time") + ": " + str(v, "check") + ": " + str(v, "message");
  const std::string s = state_text(v);
  if (!s.empty()) l += "\n    state:" + s;
  return l;
}

bool is_ineligible_check(const std::string& check) { return check == "inv" || check == "post" || check == "invariant"; }

}  // namespace

std::string violation_kind(const nlohmann::json& v) {
  const std::string check = str(v, "check");
  if (check == "collision" && str(v, "message").find(" and obstacle ") != std::string::npos) return "obstacle";
  return check.empty() ? "unnamed" : check;
}

RunVerdict classify_run(const nlohmann::json& run, int exit_code) {
  RunVerdict r;
  if (exit_code == 124) {
    r.cls = RunVerdict::Class::Error;
    r.message = "the run's time bound was reached (timeout)";
    return r;
  }
  if (!run.is_object() || !run.contains("status") || !run["status"].is_string()) {
    r.cls = exit_code == 2 ? RunVerdict::Class::InputError : RunVerdict::Class::Error;
    r.message = exit_code == 2 ? "input error (no JSON)" : "no JSON result (exit " + std::to_string(exit_code) + ")";
    return r;
  }
  r.status = run["status"].get<std::string>();
  r.message = str(run, "message");
  if (exit_code == 2 || r.status == "input-error") {
    r.cls = RunVerdict::Class::InputError;
    return r;
  }
  const nlohmann::json violations = run.contains("violations") && run["violations"].is_array() ? run["violations"] : nlohmann::json::array();
  double first_ineligible = std::numeric_limits<double>::infinity();
  for (const nlohmann::json& v : violations) {
    const std::string check = str(v, "check");
    if (!is_ineligible_check(check)) continue;
    ++r.ineligible[check];
    first_ineligible = std::min(first_ineligible, time_of(v));
  }
  r.deadlock = r.status == "deadlock";
  r.undecided = run.contains("undecided") && run["undecided"].is_array() && !run["undecided"].empty();
  std::vector<RunVerdict::Finding> bad;
  for (const nlohmann::json& v : violations) {
    if (is_ineligible_check(str(v, "check"))) continue;
    RunVerdict::Finding f{violation_kind(v), line_of(v)};
    if (r.ineligible.empty()) r.disagreements.push_back(f);
    else if (time_of(v) < first_ineligible) r.before_ineligible.push_back(f);
  }
  if (r.deadlock) {
    std::string who;
    if (run.contains("deadlocked") && run["deadlocked"].is_array())
      for (const nlohmann::json& p : run["deadlocked"])
        who += " " + str(p, "process") + ": " + str(p, "status") + (str(p, "statement").empty() ? "" : " at " + str(p, "statement")) + ";";
    RunVerdict::Finding f{"deadlock", "t=" + str(run, "end_time") + ": deadlock: " + r.message + (who.empty() ? "" : " (" + who.substr(1) + ")")};
    if (r.ineligible.empty()) r.disagreements.push_back(f);
    else r.before_ineligible.push_back(f);  // at the end of the run: after every inv/post violation
  }
  if (!r.ineligible.empty()) r.cls = RunVerdict::Class::Ineligible;
  else if (!r.disagreements.empty()) r.cls = RunVerdict::Class::Disagreement;
  else if (r.status == "limit") r.cls = RunVerdict::Class::Limit;
  else if (r.status == "idle-forever") r.cls = RunVerdict::Class::IdleForever;
  else if (r.undecided || exit_code == 3) r.cls = RunVerdict::Class::Undecided;
  else if ((r.status == "completed" || r.status == "until-reached") && exit_code == 0) r.cls = RunVerdict::Class::Clean;
  else {
    // A status and exit code this classifier does not know (e.g. exit 1 without a violation): never clean.
    r.cls = RunVerdict::Class::Error;
    r.message = "status " + r.status + " with exit " + std::to_string(exit_code) + " and no violation: " + r.message;
  }
  return r;
}

std::string run_fingerprint(const nlohmann::json& run) {
  std::ostringstream s;
  if (run.is_object() && run.contains("events") && run["events"].is_array())
    for (const nlohmann::json& e : run["events"]) s << str(e, "kind") << "|" << str(e, "time") << "|" << str(e, "process") << "|" << str(e, "what") << "\n";
  if (run.is_object() && run.contains("violations")) s << run["violations"].dump();
  return std::to_string(std::hash<std::string>{}(s.str()));
}

}  // namespace pgcd::oracle
