// Merging chains of invisible local steps into one transition (issue 16), on top of the ample sets
// of por.h: a state is stored only where the ample set is not a process's local step, i.e. where some
// process communicates, a round is due, nothing can move, or a local chain closes a loop. The steps
// of a chain are folded into the transition that leads into it as well: a round or a rendezvous
// followed by the local steps of the processes that it set moving is one transition, so the states
// just after a round or a rendezvous are not stored either (only the initial state may be of the
// Local kind among the stored states, besides the states where a chain closes a loop).
//
// What a merged transition is
// ---------------------------
// Call a state of the reduced graph *Local* when its ample set (PartialOrder::ample_steps) is of the
// Local kind (one process p at an assignment, skip, print, checkpoint, branch, exit or end: all of p's
// steps). A merged transition from a stored state s is a path s = s0 -a1-> s1 -a2-> ... -ak-> sk of the
// reduced graph (a1 a step of s's ample set, or its round when it has no zero-time step) in which
// every s_i with 0 < i < k is Local and a_{i+1} is one of its ample steps, and sk is the first state
// of the path after s0 that
//   (a) is not Local: its ample set is of another kind (a receiver's senders, a full expansion), or it
//       has no zero-time step at all (a round is due, a deadlock, every process terminated), or
//   (b) is Local for a process q standing at a location that q already stood at as the chosen
//       process of an earlier Local state of the path, s0 included (q's chain closes a loop of its
//       CFA).
// merged_successors gives every such path from a Local s (one per choice of a1..ak: the branches of
// undecided conditions), depth first, in the order of the ample sets' steps; extend_chain the paths
// that begin with a given first step (a send, a step of a full expansion, a round), and merged_edges
// all of them from any stored state.
//
// Why the checker reports the same (SEMANTICS.md §3-4, por.h)
// ---------------------------------------------------------
// Each merged transition is a path of the reduced graph, and every path of the reduced graph from a
// stored state is a sequence of merged transitions followed by a prefix of one: a merged transition
// ends exactly at the first state where (a) or (b) holds, and every reduced successor of the Local
// states inside it is followed. So the stored states are exactly the states of the reduced graph that
// are not inside a merged transition: the initial state and the ends of merged transitions, and:
// - rounds, deadlocks and all-terminated states have no zero-time step, so they end merged transitions
//   (a): each is stored iff the reduced graph reaches it, which por.h shows is iff the full graph does.
//   A round is the first step of a merged transition, taken from its stored source state, so its
//   combination is recorded there. The combination set, the round and deadlock counts and the
//   idle-forever situations are unchanged.
// - every merged transition is finite: after its first step some process moves in each step, at a
//   location it never stood at before on the path (else (b) stops it), so its length is at most one
//   plus the number of CFA locations of all processes. A cycle of the reduced graph passes through a
//   stored state: every non-Local state of the reduced graph is stored (it ends any transition that
//   reaches it), and a cycle of Local states only would, followed from where a merged transition
//   enters it, repeat a (process, location) pair within one turn. So the reduced graph has a zero-time
//   cycle iff the graph of merged transitions without a round has one. find_zeno searches the merged
//   transitions from every zero-time step of each stored state (a superset of the reduced graph's,
//   each a real path; por.h: the reduced graph has a zero-time cycle iff the full one has). A lasso's
//   steps are the merged transitions' steps, so it is a real cycle of the semantics, step by step.
// - branch outcomes: every branch step inside a merged transition is recorded (the VCs follow the
//   branches the search found), so they are those of the reduced graph.
// - a send is only ever the first step of a merged transition (a send is never of the Local kind),
//   taken from its stored source state, so the receives that fire before a round are recorded where
//   they were.
// Traces replay merged transitions and show every step. The search is breadth first over merged
// transitions, so a trace has the fewest merged transitions; the deadlock trace is taken from the
// reduced search without merging (check.cpp), the shortest of the reduced graph; without POR
// (--no-por) nothing is merged and a trace is a shortest path of the full graph.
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

// Appends every merged transition whose first step is `first`, taken at location `first_from` of its
// process (any value for a round), into the state `t`: `first` alone when `t` is not Local, else
// `first` followed by each chain of local steps from `t`.
void extend_chain(const Model& m, const PartialOrder& por, const Step& first, std::uint16_t first_from, State t,
                  std::vector<ChainSuccessor>& out);

// Which steps of a stored state that is not Local begin merged transitions: its ample set, or its
// round when it has no zero-time step (the explorer's edges; a round whose duration cannot be
// computed gives none); or every enabled zero-time step (find_zeno's edges, no round).
enum class EdgeSet { Ample, AllZeroTime };

// Appends the merged transitions from the stored state `s`: merged_successors when `s` is Local, else
// extend_chain over the steps `set` names.
void merged_edges(const Model& m, const PartialOrder& por, const State& s, EdgeSet set,
                  std::vector<ChainSuccessor>& out);

}  // namespace pgcd::checker
