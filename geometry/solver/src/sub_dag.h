// The part of the term DAG that a formula reads. A context holds every term of every VC of a model (for a
// fleet, millions), while one VC reads a few hundred: evaluating, contracting or searching over the whole
// context makes each VC's cost grow with the model. A SubDag lists the terms reachable from some roots,
// children before parents, with dense local indices, so that per-box work and memory follow the VC.
#pragma once

#include <cstdint>
#include <vector>

#include "pgcd/solver/formula.h"

namespace pgcd::solver {

struct SubDag {
  std::vector<TermId> terms;      // ascending ids: operands before the terms that use them
  std::vector<std::int32_t> a, b;  // per local term: the local index of its operands, -1 for none
  // The local index of `t`, -1 when t is not in the sub-DAG.
  [[nodiscard]] std::int32_t local(TermId t) const;
};

// The terms reachable from `roots`.
SubDag sub_dag(const Context& ctx, const std::vector<TermId>& roots);
// The terms of the atoms of formula `f` and everything they read.
SubDag sub_dag_of_formula(const Context& ctx, FormulaId f);
// The terms of the atoms of `f`, once each.
void atom_terms(const Context& ctx, FormulaId f, std::vector<TermId>& out);

}  // namespace pgcd::solver
