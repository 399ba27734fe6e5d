#include "differential_case.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>

#include "pgcd/checker/promela.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::differential {

bool load_program(const std::string& name, const std::string& path, GeneratedProgram* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  out->name = name;
  out->path = path;
  out->text = ss.str();
  return true;
}

namespace {

// Parses, checks and emits; on success `model` holds the Promela text and the outcome waits for SPIN.
struct Prepared {
  CaseOutcome outcome;
  std::optional<std::string> model;
};

Prepared prepare(const std::vector<GeneratedProgram>& programs, checker::DataSemantics data) {
  Prepared pr;
  CaseOutcome& r = pr.outcome;
  frontend::Diagnostics diags;
  std::vector<frontend::Program> parsed;
  parsed.reserve(programs.size());
  for (const auto& p : programs) {
    auto prog = frontend::parse_program_text(p.text, p.path, diags);
    if (!prog) {
      std::ostringstream os;
      diags.print(os);
      r.message = "parse error in " + p.path + ":\n" + os.str();
      return pr;
    }
    parsed.push_back(std::move(*prog));
  }
  checker::SystemSpec system;
  for (std::size_t i = 0; i < programs.size(); ++i) system.push_back({programs[i].name, &parsed[i]});

  checker::CheckOptions options;
  options.data = data;
  options.max_states = kMaxCheckerStates;
  options.max_memory_mib = 2048;
  auto t0 = std::chrono::steady_clock::now();
  frontend::Diagnostics check_diags;
  checker::CheckResult result = checker::check_communication(system, options, check_diags);
  r.checker_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.verdict = result.verdict;
  r.checker_states = result.stats.states;
  if (!result.complete) {
    // A limit stopped the search: the combination set may be incomplete, nothing to compare.
    r.status = CaseOutcome::Status::Skipped;
    r.message = "skipped: " + result.reason + "\n";
    return pr;
  }
  if (result.verdict == checker::Verdict::Unknown) {
    std::ostringstream os;
    check_diags.print(os);
    r.message = "check_communication answered unknown: " + result.reason + "\n" + os.str();
    return pr;
  }
  // The verdict puts a deadlock before a Zeno cycle, so "zeno" already means "no deadlock"; the
  // count of deadlocked states must agree with it.
  if ((result.deadlock_states > 0) != (result.verdict == checker::Verdict::Deadlock)) {
    r.message = "check_communication's verdict (" + std::string(checker::to_string(result.verdict)) +
                ") and its deadlock_states (" + std::to_string(result.deadlock_states) + ") disagree\n";
    return pr;
  }
  for (const auto& c : result.combinations) r.checker_combos.insert(combo_text(c));

  frontend::Diagnostics emit_diags;
  pr.model = checker::emit_promela(system, data, emit_diags);
  if (!pr.model) {
    std::ostringstream os;
    emit_diags.print(os);
    r.message = "emit_promela refused the system:\n" + os.str();
  }
  return pr;
}

void finish(CaseOutcome& r, const SpinResult& s) {
  r.spin_seconds = s.spin_seconds + s.cc_seconds + s.pan_seconds;
  if (!s.ok) {
    r.message = "SPIN failed: " + s.error;
    return;
  }
  r.spin_deadlock = s.deadlock;
  r.spin_states = s.states;
  r.spin_combos = s.combos;
  const bool checker_deadlock = r.verdict == checker::Verdict::Deadlock;
  std::ostringstream why;
  if (checker_deadlock != s.deadlock) {
    why << "deadlock verdicts differ: checker " << checker::to_string(r.verdict) << ", SPIN "
        << (s.deadlock ? "deadlock (invalid end state)" : "no deadlock") << "\n";
  }
  if (r.checker_combos != r.spin_combos) why << "combination sets differ\n";
  r.message = why.str();
  r.status = r.message.empty() ? CaseOutcome::Status::Agree : CaseOutcome::Status::Disagree;
}

}  // namespace

CaseOutcome run_differential(const std::vector<GeneratedProgram>& programs, checker::DataSemantics data,
                             const SpinOptions& spin) {
  Prepared pr = prepare(programs, data);
  if (pr.model) finish(pr.outcome, run_spin(*pr.model, spin));
  return pr.outcome;
}

std::vector<CaseOutcome> run_differential_batch(const std::vector<DifferentialInput>& cases,
                                                const SpinOptions& spin) {
  std::vector<Prepared> prepared;
  std::vector<std::string> models;
  std::vector<std::size_t> which;
  for (const auto& c : cases) {
    prepared.push_back(prepare(c.programs, c.data));
    if (prepared.back().model) {
      models.push_back(*prepared.back().model);
      which.push_back(prepared.size() - 1);
    }
  }
  std::vector<SpinResult> results = run_spin_batch(models, spin);
  for (std::size_t i = 0; i < which.size(); ++i) finish(prepared[which[i]].outcome, results[i]);
  std::vector<CaseOutcome> out;
  for (auto& p : prepared) out.push_back(std::move(p.outcome));
  return out;
}

std::string describe(const CaseOutcome& o) {
  std::ostringstream os;
  os << o.message;
  os << "checker: " << checker::to_string(o.verdict) << ", " << o.checker_states << " states, "
     << o.checker_combos.size() << " combinations; SPIN: " << (o.spin_deadlock ? "deadlock" : "no deadlock")
     << ", " << o.spin_states << " states, " << o.spin_combos.size() << " combinations\n";
  for (const auto& c : o.checker_combos) {
    if (o.spin_combos.count(c) == 0) os << "  only checker: " << c << "\n";
  }
  for (const auto& c : o.spin_combos) {
    if (o.checker_combos.count(c) == 0) os << "  only SPIN:    " << c << "\n";
  }
  return os.str();
}

}  // namespace pgcd::differential
