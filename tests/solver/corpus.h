// The solver's test corpus: named formulas with their expected verdicts, shared by the verdict
// test (solver_test.cpp) and the sampling cross-check (sampling_test.cpp), and a plain double evaluator.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pgcd/solver/solver.h"

namespace pgcd::solver::corpus {

constexpr double kPi = 3.141592653589793;

struct Case {
  std::string name;
  std::function<FormulaId(Context&)> build;  // declares its variables (their domains are the domain)
  Verdict expected;
  Options options{};
};

std::vector<Case> solver_corpus();

// Tip (px, py) of a planar two-link arm (links 0.5 and 0.3) at angles t1, t2 in [-pi, pi].
std::pair<TermId, TermId> arm_tip(Context& c);

// f at point in plain double arithmetic, robustly: t < 0 and t <= 0 need t <= -tol, t = 0 needs
// |t| <= tol, t != 0 needs |t| > tol; an undefined or non-finite term makes its atom false. Rounding
// errors near a boundary thus never count as satisfying (no false alarms on touching cases).
bool satisfied_in_doubles(const Context& c, FormulaId f, const std::vector<double>& point, double tol);

}  // namespace pgcd::solver::corpus
