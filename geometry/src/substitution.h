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

// The context's domain with every variable outside `vars` fixed at one value (0 when its domain holds
// it, else the midpoint): a formula that reads only `vars` is unchanged, and the solver splits nothing else.
std::vector<solver::Interval> domain_of_variables(const solver::Context& ctx, const std::vector<int>& vars);

}  // namespace pgcd::geometry
