// Deciding the VCs: three-valued and honest (SEMANTICS §5).
//   proved  - a sound argument: the solver refuted the negation (outward-rounded interval arithmetic), or
//             every box of states satisfying the hypothesis has polytope enclosures that are exactly
//             separated (collisions) or inside the other footprint's inscribed polytopes (containment);
//   refuted - a witness re-checked with interval arithmetic: the state (and, for footprints, a point in
//             both footprints, or in the first and not the second); for "satisfiable" VCs, a proof that
//             the hypotheses contradict each other;
//   unknown - anything else (a budget ran out, an expression has no symbolic form), never a success.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/vc.h"

namespace pgcd::geometry {

enum class VcVerdict { Proved, Refuted, Unknown };
const char* to_string(VcVerdict v);  // "proved", "refuted", "unknown"

struct VcWitness {
  std::vector<std::pair<std::string, double>> state;  // the variables the VC reads, by name
  std::optional<Point3> point;                        // footprint VCs: the point
  std::vector<double> values;                         // every variable of the context (by index)
};

struct VcResult {
  VcVerdict verdict = VcVerdict::Unknown;
  std::string how;      // one line: the argument or why it is undecided
  std::optional<VcWitness> witness;
  std::size_t boxes = 0;  // state boxes examined by the enclosures, plus solver boxes
  double seconds = 0;
  bool vacuous = false;   // proved because no state satisfies the hypotheses (SEMANTICS §5: reported)
};

struct DischargeOptions {
  double eps = solver::kDefaultEps;  // equality tolerance of goals (SEMANTICS §5, --eps); also the
                                     // depth below which touching footprints do not collide
  std::size_t enclosure_boxes = 20000;  // state boxes per footprint VC
  std::size_t solver_boxes = 100000;   // branch-and-prune budget per solver call
  unsigned jobs = 0;                 // threads (0: all cores)
  // Wall-clock seconds for the whole discharge (0: none). A VC not started by then is unknown ("the
  // time limit was reached"), and one being decided stops there, unknown, as when its box budget runs out.
  double time_limit_seconds = 0.0;
  // Called after each VC (from the worker threads, serialised): the CLI's progress line.
  std::function<void(const Vc&, const VcResult&, std::size_t done, std::size_t total)> on_done;
  EnclosureOptions enclosure = [] {
    EnclosureOptions o;
    o.reduce_above = static_cast<std::size_t>(-1);  // separate() is linear in the points; reducing costs more
    return o;
  }();
  static constexpr double kMaxEps = 1e-2;  // beyond a centimetre an "equality" says little

  // True when the options can be used; otherwise false, with the reason in `why` (if given).
  bool is_valid(std::string* why = nullptr) const {
    auto fail = [&](const char* reason) {
      if (why) *why = reason;
      return false;
    };
    if (!(eps >= 0 && eps <= kMaxEps)) return fail("the equality tolerance must be between 0 and 0.01");
    if (enclosure_boxes == 0 || solver_boxes == 0) return fail("the box budgets must be at least 1");
    if (!(time_limit_seconds >= 0) || time_limit_seconds > 1e12)
      return fail("the time limit must be a finite number of seconds, not negative");
    return true;
  }
};

// The broad phase's outcome for one FootprintGroup (VcSet::groups, parallel): the pairs it proves
// disjoint by bounding boxes are not VCs; the others are (broad_phase.h says why this is sound).
struct GroupResult {
  // Per member: its footprint's bounding box over every state the hypothesis admits ({lo, hi}); nullopt
  // when there is none (not built, an enclosure failed, or no state), and then its pairs are VCs.
  std::vector<std::optional<std::array<Point3, 2>>> bounds;
  std::size_t apart = 0;         // pairs proved disjoint by their bounds
  std::vector<std::size_t> vcs;  // indices in VcSet::vcs of the VCs of the other pairs
  bool vacuous = false;          // the hypothesis is unsatisfiable (the audit says so)
};

// The broad phase: bounds every member of every group and adds to set.vcs a VC for each pair whose
// bounds are not apart (each group's before set.vcs[group.position], so the order is generation's;
// Vc::same_as follows). Requires options.is_valid(). Call it once, before discharge().
std::vector<GroupResult> separate_groups(VcSet& set, const DischargeOptions& options);

// Decides every VC of `set` (results in the order of set.vcs); requires options.is_valid(). Adds the queries it needs to set.ctx
// first (single-threaded), then decides the VCs in parallel.
std::vector<VcResult> discharge(VcSet& set, const DischargeOptions& options);

}  // namespace pgcd::geometry
