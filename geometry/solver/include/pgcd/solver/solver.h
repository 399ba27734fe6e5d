// Branch-and-prune over the formula DAG (issue 6): HC4-revise contraction to a fixpoint, bisection of the
// widest variable, a box budget. Three-valued and honest:
//   unsat   - proved: every box of the domain was refuted by interval arithmetic with outward rounding;
//   sat     - a witness point at which every atom is certainly true when re-evaluated with interval
//             arithmetic on the degenerate box (equalities within eps; `equalities_exact` says whether
//             they hold exactly);
//   unknown - the budget ran out or boxes became too small to split; the remaining boxes are returned.
#pragma once

#include <cstddef>
#include <vector>

#include "pgcd/solver/formula.h"
#include "pgcd/solver/interval.h"

namespace pgcd::solver {

using Box = std::vector<Interval>;

struct Options {
  std::size_t max_boxes = 200000;  // boxes taken from the work list
  double min_width = 1e-13;        // relative: a box narrower than this (times 1 + |mid|) is not split
  double eps = 1e-9;               // equality tolerance of witnesses (SEMANTICS §5)
  int max_fixpoint_rounds = 20;    // contraction rounds per box
  double fixpoint_ratio = 0.95;    // stop contracting when no variable shrank below this width ratio
  std::size_t max_reported_boxes = 64;
};

struct Stats {
  std::size_t boxes = 0;         // boxes processed
  std::size_t contractions = 0;  // HC4-revise calls
  std::size_t bisections = 0;
  std::size_t pruned = 0;        // boxes refuted
  double seconds = 0;
};

enum class Verdict { Unsat, Sat, Unknown };

struct Witness {
  std::vector<double> point;
  bool equalities_exact = true;
};

struct Result {
  Verdict verdict = Verdict::Unknown;
  Witness witness;         // sat
  std::vector<Box> boxes;  // unknown: up to max_reported_boxes of the undecided boxes
  std::size_t undecided = 0;
  Stats stats;
};

enum class Truth { False, True, Unknown };

// Three-valued value of f on a box. True means: every point of the box is in the domain of every term and
// satisfies f (equality atoms: |t| <= eps; pass eps = 0 for exact equalities).
Truth evaluate(const Context& ctx, FormulaId f, const Box& box, double eps);

// Re-check of a candidate witness: f is certainly true at the degenerate box of `point` (equalities within
// eps). Sets `exact` to whether every equality it relied on holds exactly.
bool check_witness(const Context& ctx, FormulaId f, const std::vector<double>& point, double eps,
                   bool* exact = nullptr);

// Throws std::runtime_error when the floating-point rounding mode is not round-to-nearest.
Result solve(const Context& ctx, FormulaId f, const Box& domain, const Options& options = {});
inline Result solve(const Context& ctx, FormulaId f, const Options& options = {}) {
  return solve(ctx, f, ctx.domain(), options);
}

const char* to_string(Verdict v);

}  // namespace pgcd::solver
