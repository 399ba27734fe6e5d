// A program's branch condition as a formula over the physical state (SEMANTICS §2: the program
// identifier `P_v` names process P's physical variable v). The VCs use the conditions along a CFA path
// (motion_paths.h) to rule out paths that the physical state makes impossible, such as Fetch's loop
// `while (dist > 0.1)` being skipped at distance 2.
#pragma once

#include <optional>

#include "pgcd/frontend/ast.h"
#include "pgcd/geometry/symbolic.h"

namespace pgcd::geometry {

// `cond == value` as a formula over the current state; nullopt when the condition reads anything but
// physical variables and constants (a local variable, a payload, a call without a symbolic form): the
// path is then not constrained by it, which is sound (it only weakens the hypothesis).
std::optional<solver::FormulaId> program_condition(SymbolicModel& model, const frontend::Expr& cond, bool value);

}  // namespace pgcd::geometry
