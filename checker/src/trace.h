// Turning explored paths and states into the user-facing TraceStep / ProcessStatus of check_result.h.
#pragma once

#include <vector>

#include "explorer.h"
#include "model.h"
#include "pgcd/checker/check_result.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

// The step `step` taken from state `before`.
TraceStep describe_step(const Model& m, const State& before, const Step& step);

// The steps from the initial state to `target` along the BFS parent links (a shortest path).
std::vector<TraceStep> path_to(const Model& m, const Exploration& x, StateId target);

// Every process of `s`, with why it cannot move (meant for deadlocked states).
std::vector<ProcessStatus> describe_state(const Model& m, const State& s);

}  // namespace pgcd::checker
