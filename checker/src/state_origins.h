// Where the stored states come from (issue 16): every expanded state classified by the steps the
// search took from it, and by where its processes stand.
//
// Contract: `StateOrigins::count` is called once per expanded state, in id order (the judge phase of
// explorer.cpp), with the steps the search took from it; the counters are therefore the same for
// every number of jobs. It only reads the state and the steps: it never changes what is explored.
// The cost is a pass over the processes and the steps of each state (no allocation).
//
// Classes of `expanded_by` (exactly one per expanded state; they sum to `expanded`):
//   round        a time step;
//   terminal     no step: a deadlock, or every process terminated;
//   local        the steps of one process at an assignment, skip, print or checkpoint (one successor);
//   branch_if, branch_loop   one process at the condition of an if / a while, decided by tracked data
//                (one successor); branch_*_nondet: undecided (both branches);
//   exit_end     one process at exit or the end of its program;
//   rendezvous   sends to one receiver only (POR's receiver rule, or a full expansion that has only them);
//   full_mixed   several processes move in the steps taken (a full expansion: no ample candidate, or
//                --no-por), counted with `full_mixed_steps` (the steps) beside it.
// Besides, over the same states:
//   stable       no process stands at a local step, a branch, exit or end (each is at a send, a receive,
//                a motion, or terminated): the states a search would store if it merged the chains of
//                invisible local steps of one process into one transition;
//   local_while_others  states of class local/branch_*/exit_end in which some other process also stands
//                at such a location: the intermediate points of interleavings of local steps of
//                different processes (the chosen process's chain is taken first, the others wait);
//   proviso_full with the cycle proviso (ExploreLimits::cycle_proviso): reduced expansions replaced by
//                the full one because a successor was already stored.
#pragma once

#include <cstdint>
#include <vector>

#include "model.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

struct StateOrigins {
  std::uint64_t expanded = 0;
  std::uint64_t round = 0, terminal = 0, local = 0, branch_if = 0, branch_if_nondet = 0, branch_loop = 0,
                branch_loop_nondet = 0, exit_end = 0, rendezvous = 0, full_mixed = 0, full_mixed_steps = 0;
  std::uint64_t stable = 0, local_while_others = 0, proviso_full = 0;
  // Merged transitions among the edges (local_chains.h), and the steps they hold (counted by the
  // explorer, not by count()).
  std::uint64_t merged_edges = 0, merged_steps = 0;

  // Counts state `s`, from which the search took `steps` (empty: none; one Round step: a time step).
  void count(const Model& m, const State& s, const Step* steps, std::size_t n_steps, bool proviso_expanded);
};

}  // namespace pgcd::checker
