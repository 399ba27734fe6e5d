// Runs SPIN on a Promela model written by checker::emit_promela and reads back what the differential
// oracle compares: whether SPIN found an invalid end state (a SEMANTICS deadlock) and the set of
// distinct COMBO lines. Shared by the differential test and the differential fuzz executable.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"

namespace pgcd::differential {

struct SpinOptions {
  std::string spin = "spin";
  std::string cc;  // empty: clang if installed (faster on pan.c at -O0), else gcc
  // -O0: the models are tiny, so compiling pan.c dominates and optimising it does not pay. SAFETY:
  // no cycle detection needed. NOREDUCE: no partial-order reduction, so that every reachable round
  // (not only the deadlocks) is explored and printed. PRINTF: pan prints the COMBO lines.
  std::string cflags = "-O0 -w -DSAFETY -DNOREDUCE -DPRINTF -DMEMLIM=2048";
  unsigned hash_bits = 18;               // pan -w
  std::uint64_t depth = 200'000;         // pan -m; retried x10 (up to max_depth) when too small
  std::uint64_t max_depth = 20'000'000;
  unsigned time_limit_seconds = 120;     // per tool invocation (coreutils `timeout`)
  bool keep_files = false;               // keep the work directory (for debugging)
};

struct SpinResult {
  bool ok = false;         // SPIN ran to completion and its output was understood
  std::string error;       // when !ok: what went wrong (with the tool's output)
  bool deadlock = false;   // pan reported an invalid end state
  std::uint64_t errors = 0;
  std::uint64_t states = 0;
  std::set<std::string> combos;  // distinct COMBO lines, without the "COMBO" word
  double spin_seconds = 0.0;
  double cc_seconds = 0.0;
  double pan_seconds = 0.0;
  std::string work_dir;    // set when keep_files
};

// Checks that `spin` and the C compiler can be run; on failure says why.
bool spin_available(const SpinOptions& options, std::string* why);

// spin -a, cc pan.c, ./pan in a fresh temporary directory (removed afterwards unless keep_files).
// Thread-safe: each call has its own directory and spawns its own processes.
SpinResult run_spin(const std::string& promela, const SpinOptions& options = {});

// Runs several models in one pan (renamed apart, one chosen nondeterministically by init, so each
// behaves exactly as alone): spin -a and the compile, which dominate, are paid once. Deadlocks are
// attributed through the DEADLOCK line that emit_promela's scheduler prints in exactly the invalid
// end states; the batch is checked against pan's error count, and on any inconsistency or failure
// the models are run one by one. `states` is the batch's total.
std::vector<SpinResult> run_spin_batch(const std::vector<std::string>& models, const SpinOptions& options = {});

// The COMBO line (without "COMBO ") of a checker combination, in emit_promela's format, so that the
// two sides can be compared as strings.
std::string combo_text(const checker::Combination& combination);

// An integral number as an integer, anything else as frontend::format_number writes it.
std::string number_text(double value);

}  // namespace pgcd::differential
