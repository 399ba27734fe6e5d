// The properties of SEMANTICS.md §4 that need more than the BFS: Zeno cycles, the paper's syntactic
// check for CFA cycles without a motion, and the idle-forever warning.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "explorer.h"
#include "model.h"
#include "pgcd/checker/check_result.h"

namespace pgcd::checker {

// Per process, whether its CFA has a cycle of zero-time edges (one that no motion breaks; a receive
// does not break it, since a message may arrive at once), with a warning for each such cycle.
// A product cycle of zero-time steps projects onto such a cycle of every process that moves in it,
// so without any the Zeno search can be skipped.
std::vector<bool> zero_time_cycles(const Model& m, std::vector<Warning>& warnings);

// A reachable cycle of zero-time steps: trace to `entry`, then `cycle` (each step with the state it
// is taken from) leads from `entry` back to `entry`.
struct Lasso {
  StateId entry = 0;
  std::vector<std::pair<StateId, Step>> cycle;
};

// Depth-first search over the stored states' zero-time steps (white/grey/black colouring, iterative).
std::optional<Lasso> find_zeno(const Model& m, const Exploration& x);

// One warning per idle-forever situation found by the exploration.
void idle_forever_warnings(const Model& m, const Exploration& x, std::vector<Warning>& warnings);

}  // namespace pgcd::checker
