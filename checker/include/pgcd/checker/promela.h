// An independent encoding of SEMANTICS.md §3 in Promela, for differential testing against SPIN
// (`pgcd-mc --emit-promela`). It is generated from the AST, not from the checker's automata, so that a
// bug in one is not silently shared by the other.
#pragma once

#include <optional>
#include <string>

#include "pgcd/checker/check_options.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::checker {

// Returns the Promela model, or nullopt with errors in `diags` when the system uses something the
// encoding cannot express (e.g. non-integer arithmetic in a tracked condition); it never emits a model
// that silently means something else. Every time round prints one line
//   COMBO <process>=<line>:<col>:<motion>[(args)] ...
// (the format is documented in the implementation), so that a test can compare SPIN's combinations
// with check_communication's.
std::optional<std::string> emit_promela(const SystemSpec& system, DataSemantics data,
                                        frontend::Diagnostics& diags);

}  // namespace pgcd::checker
