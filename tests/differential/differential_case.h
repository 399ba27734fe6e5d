// One differential comparison: parse a program set, run check_communication and SPIN (on
// emit_promela's model), and compare the deadlock verdict and the combination set (SEMANTICS §4).
// Shared by the differential test and the differential fuzz executable.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "pgcd/checker/check.h"
#include "program_generator.h"
#include "spin_runner.h"

namespace pgcd::differential {

struct CaseOutcome {
  enum class Status {
    Agree,     // same deadlock verdict and same combination set
    Disagree,  // the tools differ: `message` says how
    Error,     // a tool could not answer (parse error, emitter refusal, SPIN failure)
    Skipped,   // the checker's state space exceeded `max_checker_states`: too big to compare
  };
  Status status = Status::Error;
  std::string message;
  checker::Verdict verdict = checker::Verdict::Unknown;
  bool spin_deadlock = false;
  std::set<std::string> checker_combos;
  std::set<std::string> spin_combos;
  std::uint64_t checker_states = 0;
  std::uint64_t spin_states = 0;
  double checker_seconds = 0.0;
  double spin_seconds = 0.0;  // spin -a + cc + pan
};

// Reads a program file into a GeneratedProgram (name = process name); on failure sets `error`.
bool load_program(const std::string& name, const std::string& path, GeneratedProgram* out, std::string* error);

// Cases whose checker state space is larger than this are Skipped (SPIN's is ~3x larger).
inline constexpr std::uint64_t kMaxCheckerStates = 300'000;

CaseOutcome run_differential(const std::vector<GeneratedProgram>& programs, checker::DataSemantics data,
                             const SpinOptions& spin = {});

// The same for several cases, with one SPIN run for the batch (run_spin_batch).
struct DifferentialInput {
  std::vector<GeneratedProgram> programs;
  checker::DataSemantics data = checker::DataSemantics::Tracked;
};
std::vector<CaseOutcome> run_differential_batch(const std::vector<DifferentialInput>& cases,
                                                const SpinOptions& spin = {});

// A readable account of an outcome: verdicts, and the combinations only one side has.
std::string describe(const CaseOutcome& outcome);

}  // namespace pgcd::differential
