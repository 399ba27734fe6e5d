// Motion-primitive combinations (SEMANTICS.md §4): what each process does in one time round.
//
// A round from state s records, per process in system order: a running process's motion statement (or
// the waiting motion of its receive) with its argument values in s; a terminated process as a parked
// entry naming its last motion. The explorer deduplicates rounds by a compact byte key and builds the
// full Combination (with strings) only for keys it has not seen.
#pragma once

#include <string>

#include "model.h"
#include "pgcd/checker/check_result.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

// Appends the key of the round taken from `s` (requires round_ready): equal keys, equal combinations.
// In a timed model the key and the entries carry the plan's start and end flags.
void combination_key(const Model& m, const State& s, const RoundPlan& plan, std::string& out);

// The combination of the round taken from `s`.
Combination make_combination(const Model& m, const State& s, const RoundPlan& plan);
Combination make_combination(const Model& m, const State& s);

// "A1: Fold(1, 2) | C0: Idle (waiting) | Cart: parked after B11" — used by traces and the CLI.
std::string describe_combination(const Combination& c);

}  // namespace pgcd::checker
