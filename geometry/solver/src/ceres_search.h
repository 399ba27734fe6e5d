// Local search for witness candidates with Ceres (internal; Ceres headers stay in ceres_search.cpp).
//
// Contract: local_search() never decides anything. It returns a point of the box (or nothing) that the
// caller must re-check with check_witness() before calling it a witness. The point minimises, from the
// box centre, the sum of squared violations of the formula's atoms (bounded least squares, autodiff):
// t < 0 and t <= 0 contribute max(0, t + margin), t = 0 contributes t, t != 0 contributes
// max(0, margin - |t|); a disjunction contributes the least violation of its branches and a nested
// conjunction the sum of its children's. Undefined operations are steered away from (sqrt of a
// negative evaluates as 0, atan2(0, 0) as 0), which only affects the search, not the re-check.
#pragma once

#include <optional>
#include <vector>

#include "pgcd/solver/formula.h"
#include "pgcd/solver/solver.h"

namespace pgcd::solver::detail {

struct LocalSearchOptions {
  int max_iterations = 30;
  double margin = 1e-12;  // inequalities are aimed slightly inside, to survive the interval re-check
};

struct LocalSearchResult {
  std::vector<double> point;  // inside the box
  double cost = 0;            // final 0.5 * sum of squared violations
};

std::optional<LocalSearchResult> local_search(const Context& ctx, FormulaId f, const Box& box,
                                              const LocalSearchOptions& options);

}  // namespace pgcd::solver::detail
