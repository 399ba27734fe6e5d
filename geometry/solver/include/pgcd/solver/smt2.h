// SMT-LIB2 text of a satisfiability query (--emit-smt2), for cross-checking with other solvers.
// Constants are written as exact decimals of their doubles; every shared term is one define-fun (the DAG
// stays linear in size). Polynomial formulas are in QF_NRA (Z3 reads them); sqrt, sin, cos, tan, atan2,
// abs, min and max are written as dReal spells them. Caveat: SMT-LIB's division by zero is an unspecified
// total value, while an atom over an undefined term is false here (formula.h).
#pragma once

#include <string>

#include "pgcd/solver/formula.h"
#include "pgcd/solver/solver.h"

namespace pgcd::solver {

// The exact decimal expansion of a finite double (e.g. 0.1 -> 0.1000000000000000055511151231257827...).
std::string exact_decimal(double v);

// (set-logic QF_NRA), declarations with domain bounds, the formula, (check-sat).
std::string to_smt2(const Context& ctx, FormulaId f, const Box& domain);

}  // namespace pgcd::solver
