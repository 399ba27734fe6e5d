// Partial-order reduction over zero-time steps: at each state the explorer expands an ample
// (stubborn) subset of the enabled zero-time steps instead of all of them. Rounds are never reduced.
//
// Why this preserves everything the checker reports (SEMANTICS.md §3-4)
// ----------------------------------------------------------------------
// A round is enabled only when no zero-time step is (maximal progress), so the states where rounds
// happen, the true deadlocks and the all-terminated states are exactly the terminal states of the
// zero-time subsystem. The ample sets below satisfy, at every state s where a zero-time step is enabled:
//   C0  the set is non-empty;
//   C1  on every path of the full system from s, no step dependent on a step of the set can be taken
//       before some step of the set is taken (in particular no round can: a step of the set stays
//       enabled until one of them fires, and a round needs every zero-time step disabled).
// C0 + C1 preserve every reachable terminal state: a full path from s to a terminal state d must take
// a step a of the set (else a would still be enabled at d); the steps before the first such a are
// independent of a, so a can be moved to the front, and induction on the length gives a reduced path
// to d. Hence every round state (so the exact combination set and the idle-forever situations), every
// deadlock (the deadlock count too) and every round successor are reached, by induction on rounds.
// Zeno (an infinite path of zero-time steps) is preserved as well, without a cycle proviso: given an
// infinite zero-time full path π from s, either π takes a step a of the set (move the first one to the
// front, as above) or it takes none, so every step of π is independent of any a of the set and a·π is
// again an infinite zero-time path. Either way a reduced step from s leads to a state with an infinite
// zero-time full path, so the reduced graph has an infinite zero-time path, i.e. (finitely many
// states) a reachable zero-time cycle. find_zeno searches the stored states with all their zero-time
// steps between stored states: a superset of the reduced graph's edges, all of them real steps.
// The "ignoring" problem that cycle provisos address concerns properties of visible steps, of which
// there are none here. The explorer can still add the classic BFS proviso (a reduced expansion with an
// already stored successor is replaced by the full one, so every cycle of the reduced graph contains a
// fully expanded state) as a belt-and-braces option; the property tests compare both with --no-por.
//
// The ample sets (steps are dependent when they share a process; data is local to a process and a
// payload is written into the receiver's own slots, so steps of disjoint processes commute):
//   Local  process p stands at a local step, branch, exit or end: all of p's steps. p cannot take part
//          in any other step until it moves (it is neither at a send nor at a receive) and nothing can
//          disable its step.
//   Receiver  process q waits in a receive: all the enabled sends to q (each with every matching case),
//          provided no other process r can still reach, through zero-time edges of its CFA, a send to q
//          with a label q's receive takes and that q's sender filter lets r use. The senders stand at
//          their sends until one fires (their only step is the send to q), q stays at its receive until
//          it receives, and no other process can compete for q: so C1 holds. The reachability is a
//          syntactic over-approximation (data and partners ignored), precomputed per CFA location.
// A candidate of the first kind is preferred (one process); otherwise the receiver with the fewest
// enabled senders; when none qualifies, the state is expanded fully.
#pragma once

#include <cstdint>
#include <vector>

#include "model.h"
#include "state.h"
#include "transitions.h"

namespace pgcd::checker {

class PartialOrder {
 public:
  explicit PartialOrder(const Model& m);

  // Appends to `out` the steps of an ample set of the zero-time steps enabled at `s`. Returns true
  // when a reduced candidate was used (the set may still equal all enabled steps), false when `out`
  // got every enabled zero-time step (the full expansion; possibly none).
  bool ample_steps(const State& s, std::vector<Successor>& out) const;

  // The process whose steps form the ample set of the Local kind at `s` (the first process at a local
  // step, exit or end, else the first at a branch), or procs.size() when no process stands at one.
  std::size_t local_process(const State& s) const;

  // Whether process r, standing at location `at`, may reach through zero-time CFA edges (its own
  // location included) a send to `q` whose message the receive location `recv` of q accepts from r.
  bool may_send_to(std::size_t r, std::uint16_t at, std::size_t q, const MLoc& recv) const;

 private:
  const Model& m_;
  // reach_[p][l]: the sends (dest, message) reachable from location l of process p through
  // zero-time edges, sorted and unique.
  std::vector<std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>>> reach_;
};

}  // namespace pgcd::checker
