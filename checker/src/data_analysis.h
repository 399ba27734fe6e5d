// Which data the explorer keeps in a state (SEMANTICS.md §3 "Data").
//
// Relevance (flow-insensitive, across processes): a variable is relevant when it is read by a
// condition or a motion argument, by the right-hand side of an assignment to a relevant variable, or
// by a send payload whose receiving parameter is relevant in the destination. Only relevant variables
// that the program can assign (by `=` or as a receive parameter) get a slot in the state; a relevant
// variable that is never assigned (a physical variable such as C_x, a sensor) is always Unknown. So
// `x = x + 1` in a loop that nothing reads never enters the state.
//
// Liveness (per location): a slot whose value is overwritten before it is read is dead there and is
// not stored, so states that differ only in dead values are one state. The same holds for the "last
// motion" of a process, which only matters if the process may terminate before its next motion (the
// parked entry of a terminated process names it, SEMANTICS §3).
//
// Bounded variables (SEMANTICS §3): a tracked variable that reaches no condition, only motion
// arguments and payloads (a counter sent around a ring, a step number passed to a motion), cannot
// change which paths the programs take, but may make the state space infinite. The explorer counts
// its distinct values and, past a bound, the check starts again with it untracked (`untracked`): its
// motion arguments and payloads are then Unknown, which over-approximates every value it had.
//
// Under --abstract-data no variable is tracked at all: conditions other than literal true/false are
// nondeterministic, and motion arguments are known only when they are constant expressions.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <unordered_map>
#include <vector>

#include "cfa.h"
#include "pgcd/checker/check_options.h"

namespace pgcd::checker {

struct ProcessData {
  std::vector<std::string> slot_names;  // the tracked variables; slot i holds slot_names[i]
  std::unordered_map<std::string, int> slot_of;
  // Per location: live[loc][slot] != 0 when the slot's value may still be read.
  std::vector<std::vector<std::uint8_t>> live;
  // Per location: whether the last motion may still be reported in a parked entry.
  std::vector<std::uint8_t> last_live;
  // Per slot: 1 when the variable reaches no condition (only motion arguments and payloads), so
  // bounding its distinct values cannot change a verdict.
  std::vector<std::uint8_t> bounded;

  int slot(const std::string& name) const {
    auto it = slot_of.find(name);
    return it == slot_of.end() ? -1 : it->second;
  }
};

// Variables kept out of the state: (process, variable).
using Untracked = std::set<std::pair<std::string, std::string>>;

// Per process, per motion location: the arguments that its motion's duration reads. What they read
// decides when motions end, so it is tracked as a condition is (and never bounded).
using TimingArgs = std::vector<std::map<std::uint32_t, std::vector<std::size_t>>>;

// Processes are identified by Cfa::process; sends to unknown processes are ignored here (they are
// input errors reported before the analysis runs). Variables in `untracked` get no slot.
std::vector<ProcessData> analyse_data(const std::vector<Cfa>& cfas, DataSemantics semantics,
                                      const Untracked& untracked = {}, const TimingArgs& timing = {});

}  // namespace pgcd::checker
