// Renaming of variables in solver formulas: the VC generator evaluates every model formula once, at the
// current state, and re-expresses it at the round's start state (or at a parked process's earlier state)
// by substituting variables.
#pragma once

#include <map>
#include <unordered_map>
#include <vector>

#include "pgcd/solver/formula.h"

namespace pgcd::geometry {

// `f` with every variable whose index is a key of `map` replaced by the mapped term.
solver::FormulaId substitute(solver::Context& ctx, solver::FormulaId f, const std::map<int, solver::TermId>& map);
solver::TermId substitute_term(solver::Context& ctx, solver::TermId t, const std::map<int, solver::TermId>& map);

// The variable indices (ctx.variables()) that `f` (the term `t`) reads, sorted, appended to `out`.
void formula_variables(const solver::Context& ctx, solver::FormulaId f, std::vector<int>& out);
void term_variables(const solver::Context& ctx, solver::TermId t, std::vector<int>& out);

// formula_variables with a memo per formula, its conjuncts and disjuncts included: every VC of a
// combination carries the same hypothesis, and collecting its variables once per VC (a set walk over
// every process's invariants) was most of the VC phase of a fleet. The context must not change the
// formulas it has (it only grows). Not safe to call from several threads at once.
class FormulaVariables {
 public:
  explicit FormulaVariables(const solver::Context& ctx) : ctx_(ctx) {}
  // Sorted, without duplicates; valid until the next call.
  const std::vector<int>& operator()(solver::FormulaId f);

 private:
  // The variables of a term, with a memo per term too: the membership atoms of the VCs of a combination
  // are new atoms over the same frames, and walking each one's whole DAG again was most of a fleet's
  // VC preparation.
  const std::vector<int>& term(solver::TermId t);

  const solver::Context& ctx_;
  std::unordered_map<solver::FormulaId, std::vector<int>> memo_;
  std::unordered_map<solver::TermId, std::vector<int>> term_memo_;
};

// The top-level conjuncts of a formula linked to `seed` (variables) through shared variables: a cone of
// influence. The others constrain only variables that neither `seed` nor a linked conjunct reads, so
// wherever the linked ones are unsatisfiable together with a formula over `seed`, so is the whole. Each
// formula is split into its connected components once (the VCs of a combination share a hypothesis).
// Not safe to call from several threads at once.
class ConeOfInfluence {
 public:
  ConeOfInfluence(const solver::Context& ctx, FormulaVariables& variables) : ctx_(ctx), variables_(variables) {}
  // The linked conjuncts of f, in the order of f.
  std::vector<solver::FormulaId> conjuncts(solver::FormulaId f, const std::vector<int>& seed);
  // The same as one formula: f itself when every conjunct is linked, true when none.
  solver::FormulaId formula(solver::Context& ctx, solver::FormulaId f, const std::vector<int>& seed);
  // f's top-level conjuncts grouped by component, each group sorted (a conjunct without variables alone):
  // f is satisfiable exactly when each group is (they share no variable), and unsatisfiable when one is
  // not. The same conjuncts are the same group in every formula (conj() builds a new node each time).
  std::vector<std::vector<solver::FormulaId>> components(solver::FormulaId f);

 private:
  struct Split {
    std::vector<solver::FormulaId> conjuncts;
    std::vector<int> component;                // per conjunct
    std::unordered_map<int, int> component_of;  // per variable read
    std::unordered_map<int, std::vector<int>> members;  // per component: its conjuncts (indices, ascending)
    std::vector<int> always;                             // the conjuncts without variables
  };
  const Split& split(solver::FormulaId f);
  const solver::Context& ctx_;
  FormulaVariables& variables_;
  std::unordered_map<solver::FormulaId, Split> memo_;
};

// The context's domain with every variable outside `vars` fixed at one value (0 when its domain holds
// it, else the midpoint): a formula that reads only `vars` is unchanged, and the solver splits nothing else.
std::vector<solver::Interval> domain_of_variables(const solver::Context& ctx, const std::vector<int>& vars);

}  // namespace pgcd::geometry
