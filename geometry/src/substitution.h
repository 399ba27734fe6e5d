// Renaming of variables in solver formulas: the VC generator evaluates every model formula once, at the
// current state, and re-expresses it at the round's start state (or at a parked process's earlier state)
// by substituting variables.
#pragma once

#include <map>

#include "pgcd/solver/formula.h"

namespace pgcd::geometry {

// `f` with every variable whose index is a key of `map` replaced by the mapped term.
solver::FormulaId substitute(solver::Context& ctx, solver::FormulaId f, const std::map<int, solver::TermId>& map);
solver::TermId substitute_term(solver::Context& ctx, solver::TermId t, const std::map<int, solver::TermId>& map);

// The variable indices (ctx.variables()) that `f` (the term `t`) reads, sorted, appended to `out`.
void formula_variables(const solver::Context& ctx, solver::FormulaId f, std::vector<int>& out);
void term_variables(const solver::Context& ctx, solver::TermId t, std::vector<int>& out);

}  // namespace pgcd::geometry
