// Turning explored paths and states into the user-facing TraceStep / ProcessStatus of check_result.h.
#pragma once

#include <vector>

#include "explorer.h"
#include "model.h"
#include "properties.h"
#include "pgcd/checker/check_result.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

// The step `step` taken from state `before`.
TraceStep describe_step(const Model& m, const State& before, const Step& step);

// The steps from the initial state to `target` along the BFS parent links (a shortest path); `end`,
// if given, receives the state reached. The steps are not stored: each is found again among the
// parent's successors (the ample set first, as the search took it) as the one stored as the child.
// Each step has the time at which it happens (the sum of the earlier time steps); `end_time`, if given,
// receives the time reached.
std::vector<TraceStep> path_to(const Model& m, const Exploration& x, StateId target, State* end = nullptr,
                               ExactTime* end_time = nullptr);

// The cycle of a Zeno lasso, from `entry` (the state stored as lasso.entry) back to it; every step
// happens at `time` (the cycle takes none).
std::vector<TraceStep> lasso_cycle(const Model& m, const Exploration& x, const Lasso& lasso, const State& entry,
                                   const ExactTime& time = ExactTime::zero());

// Every process of `s`, with why it cannot move (meant for deadlocked states).
std::vector<ProcessStatus> describe_state(const Model& m, const State& s);

}  // namespace pgcd::checker
