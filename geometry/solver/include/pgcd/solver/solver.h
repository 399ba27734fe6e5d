// Branch-and-prune over the formula DAG: HC4-revise contraction to a fixpoint, bisection of the
// widest variable, a box budget, and a bounded least-squares search (Ceres) for witness candidates on
// boxes that survive contraction. Three-valued and honest:
//   unsat   - proved: every box of the domain was refuted by interval arithmetic with outward rounding;
//   sat     - a witness point at which every atom is certainly true when re-evaluated with interval
//             arithmetic on the degenerate box (equalities within eps; `equalities_exact` says whether
//             they hold exactly);
//   unknown - the budget ran out or boxes became too small to split; the remaining boxes are returned.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <memory>
#include <vector>

#include "pgcd/solver/formula.h"
#include "pgcd/solver/interval.h"

namespace pgcd::solver {

using Box = std::vector<Interval>;

struct Options {
  std::size_t max_boxes = 200000;  // boxes taken from the work list
  double min_width = 1e-13;        // relative: a box narrower than this (times 1 + |mid|) is not split
  double eps = kDefaultEps;        // equality tolerance of witnesses (SEMANTICS §5)
  int max_fixpoint_rounds = 20;    // contraction rounds per box
  double fixpoint_ratio = 0.95;    // stop contracting when no variable shrank below this width ratio
  std::size_t max_reported_boxes = 64;
  // Local search for witnesses (Ceres, from the box centre, bounded by the box). Its points are only
  // candidates: each goes through check_witness like the midpoints.
  bool local_search = true;
  std::size_t max_ceres_runs = 64;   // per solve()
  int ceres_depth_stride = 3;        // run on boxes at depth 0, stride, 2 stride, ...
  int ceres_max_iterations = 30;
  // Bound narrowing: bisect the widest variable of the conjunct with the largest certified gap -- its
  // value at a point of the box (the local search's where it ran, else the midpoint) is an upper bound of
  // its minimum, the interval enclosure a lower bound -- instead of the widest variable overall. Keeps
  // splits off variables that the undecided conjunct does not depend on.
  bool gap_guided_split = true;
  // Stop at this moment as when the box budget runs out (Unknown unless decided by then): a time limit
  // bounds a search under way, not only the searches not yet started.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

struct Stats {
  std::size_t boxes = 0;         // boxes processed
  std::size_t contractions = 0;  // HC4-revise calls
  std::size_t bisections = 0;
  std::size_t pruned = 0;        // boxes refuted
  double seconds = 0;
  std::size_t ceres_runs = 0;       // local searches started
  std::size_t ceres_witnesses = 0;  // of them, those whose point passed check_witness
  std::size_t guided_splits = 0;    // bisections placed by the certified gap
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

// HC4-revise propagation of f on box to a fixpoint (options: max_fixpoint_rounds, fixpoint_ratio).
// Returns false when the box is proved to hold no point satisfying f (box is then unspecified); otherwise
// box is narrowed to a superset of the solutions it held. Throws like solve().
bool contract(const Context& ctx, FormulaId f, Box& box, const Options& options = {});

// A formula prepared for contract() on many boxes: the terms it reads and the cone of each of its atoms,
// found once (contract(ctx, f, ...) finds them on every call). Immutable: threads may share it.
struct PreparedFormula;
std::shared_ptr<const PreparedFormula> prepare_formula(const Context& ctx, FormulaId f);
// contract(ctx, f, box, options) for the f that `prepared` was made from (the same result).
bool contract(const Context& ctx, const PreparedFormula& prepared, Box& box, const Options& options = {});

// A cover of the solutions of f in box, at most max_boxes boxes: breadth-first, each box is contracted,
// dropped when refuted, kept when certainly inside f or no wider than min_width (relative, like
// Options::min_width), else bisected at its widest relative variable. When the budget is reached the
// boxes still queued are returned as they are (uncontracted). Every solution in box lies in some returned
// box; an empty result proves f unsat on box. Throws like solve().
std::vector<Box> pave(const Context& ctx, FormulaId f, const Box& box, std::size_t max_boxes,
                      double min_width, const Options& options = {});

// Throws std::runtime_error when the floating-point rounding mode is not round-to-nearest.
Result solve(const Context& ctx, FormulaId f, const Box& domain, const Options& options = {});
inline Result solve(const Context& ctx, FormulaId f, const Options& options = {}) {
  return solve(ctx, f, ctx.domain(), options);
}

const char* to_string(Verdict v);

}  // namespace pgcd::solver
