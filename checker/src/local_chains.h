// Merging chains of invisible local steps into one transition (issue 16), on top of the ample sets
// of por.h: a state is stored only where the ample set is not a process's local step, i.e. where some
// process communicates, a round is due, nothing can move, or a local chain closes a loop.
//
// What a merged transition is
// ---------------------------
// From a state s whose ample set (PartialOrder::ample_steps) is the Local kind (one process p at an
// assignment, skip, print, checkpoint, branch, exit or end: all of p's steps), a merged transition is a
// path s = s0 -a1-> s1 -a2-> ... -ak-> sk of the reduced graph in which every s_i with i < k has an ample
// set of the Local kind and a_{i+1} is one of its steps, and sk is the first state of the path with
//   (a) an ample set of another kind (a receiver's senders, a full expansion), or no zero-time step at
//       all (a round is due, a deadlock, every process terminated), or
//   (b) an ample set of the Local kind for a process q standing at a location that q already stood at
//       earlier on this path (q's chain closes a loop of its CFA).
// merged_successors gives every such path (one per choice of a1..ak: the branches of undecided
// conditions), depth first, in the order of the ample sets' steps.
//
// Why the checker reports the same (SEMANTICS.md §3-4, por.h)
// ---------------------------------------------------------
// Each merged transition is a path of the reduced graph, and every path of the reduced graph from a
// stored state is a sequence of merged transitions followed by a prefix of one, because the states
// inside a merged transition (s1..s_{k-1}) have exactly one kind of ample set, and every one of their
// reduced successors is followed. So the stored states are exactly the states of the reduced graph
// that are not inside a merged transition: the initial state, the ends of merged transitions, and the
// successors of rounds and rendezvous (where the next merged transition starts), and:
// - rounds, deadlocks and all-terminated states have no zero-time step, so they end merged transitions
//   (a): each is stored iff the reduced graph reaches it, which por.h shows is iff the full graph does.
//   The combination set, the round and deadlock counts and the idle-forever situations are unchanged.
// - every merged transition is finite: along it some process moves in each step, at a location it
//   never stood at before on the path (else (b) stops it), so its length is at most the number of CFA
//   locations of all processes. So a cycle of the reduced graph passes through a stored state (going
//   round it, a process's location repeats), and the reduced graph has a zero-time cycle iff the graph
//   of merged transitions has one; find_zeno searches the merged transitions between stored states
//   (por.h: the reduced graph has a zero-time cycle iff the full one has). A lasso's steps are the
//   merged transitions' steps, so it is a real cycle of the semantics, step by step.
// - branch outcomes: every branch step inside a merged transition is recorded (the VCs follow the
//   branches the search found), so they are those of the reduced graph.
// - no send is inside a merged transition (a send is never of the Local kind), so the receives that
//   fire before a round are recorded where they were.
// Traces replay merged transitions and show every step. The search is breadth first over merged
// transitions, so a trace has the fewest merged transitions; like every POR trace it is a valid path,
// and without POR (--no-por) it is a shortest path of the full graph.
#pragma once

#include <cstdint>
#include <vector>

#include "model.h"
#include "por.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

struct ChainSuccessor {
  std::vector<Step> steps;           // a1..ak, k >= 1
  std::vector<std::uint16_t> froms;  // per step, the location its process stood at before it
  State state;                       // sk
};

// When the ample set of `s` is of the Local kind: appends every merged transition from `s` to `out`
// and returns true. Otherwise appends nothing and returns false (the caller takes the ample set).
bool merged_successors(const Model& m, const PartialOrder& por, const State& s, std::vector<ChainSuccessor>& out);

}  // namespace pgcd::checker
