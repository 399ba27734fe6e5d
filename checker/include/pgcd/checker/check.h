// The communication check of SEMANTICS.md §3-4: explores the product of the processes' control-flow
// automata and reports deadlocks, Zeno cycles, warnings and the set of motion-primitive combinations.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pgcd/checker/check_result.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::checker {

enum class DataSemantics {
  Tracked,   // default: exactly tracked locals decide conditions (SEMANTICS §3 "Data")
  Abstract,  // --abstract-data: every condition except literal true/false is nondeterministic
};

struct CheckOptions {
  DataSemantics data = DataSemantics::Tracked;
  std::uint64_t max_states = 10'000'000;
  std::uint64_t max_memory_mib = 8192;
  double time_limit_seconds = 0.0;  // 0: none
  bool progress = false;            // print a progress line on stderr every progress_interval_seconds
  double progress_interval_seconds = 1.0;
  // SEMANTICS §3: a tracked variable that reaches no condition, only motion arguments and payloads,
  // and takes more than this many distinct values is untracked (its motion arguments and payloads
  // become unknown; a "state-widened" warning names it). 0: never.
  std::size_t max_distinct_values = 32;
  // Partial-order reduction over zero-time steps (explorer's por.h): the same verdict, deadlocks and
  // combination set with fewer states; traces stay valid but need not be the shortest.
  bool partial_order_reduction = true;
  // Threads expanding the frontier and inserting into the concurrent visited set (oneTBB); new states
  // still get the ids of the sequential order, so every result (states, verdict, trace, combinations)
  // is identical for every value. The CLI's default is 1 (-j N); --collisions decides its VCs on every
  // core unless -j is given.
  unsigned jobs = 1;
  // Hash compaction: store a 64-bit hash per state instead of its bytes. Not exhaustive: two states
  // with equal hashes are taken for one; the result says so (CheckResult::exhaustive) and bounds the
  // probability (CheckResult::omission_probability). Deadlock and Zeno traces stay concrete.
  bool hash_compact = false;
};

// Runs the check. Input errors that only show when the processes are put together (a send to an
// unknown process, duplicate process names) go to `diags` as errors, and the result is Unknown;
// a message label that no receive can take is a warning in both `diags` and the result.
CheckResult check_communication(const SystemSpec& system, const CheckOptions& options,
                                frontend::Diagnostics& diags);

}  // namespace pgcd::checker
