// The communication check of SEMANTICS.md §3-4: explores the product of the processes' control-flow
// automata and reports deadlocks, Zeno cycles, warnings and the set of motion-primitive combinations.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pgcd/checker/check_options.h"
#include "pgcd/checker/check_result.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::checker {

// Runs the check; requires options.is_valid(). Input errors that only show when the processes are
// put together (a send to an unknown process, duplicate process names) go to `diags` as errors, and
// the result is Unknown; a message label that no receive can take is a warning in both `diags` and
// the result. The result records `options`.
CheckResult check_communication(const SystemSpec& system, const CheckOptions& options,
                                frontend::Diagnostics& diags);

}  // namespace pgcd::checker
