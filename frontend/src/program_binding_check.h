// The programs bound to a model's processes may not write a physical variable (SEMANTICS §2): the
// program identifier `P_v` names process P's state variable or input v, which only motion primitives
// (or, for an input, the world) change. An assignment to such a name, or a receive case that binds
// it to a payload, would be a local to the communication check while the geometry reads the physical
// value, so it is an input error at the assignment.
#pragma once

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"

namespace pgcd::frontend {

// Reports every such write in every process's program; returns false if there was one.
bool check_program_bindings(const ModelInfo& info, Diagnostics& diags);

}  // namespace pgcd::frontend
