// The steps of SEMANTICS.md §3 over global states: zero-time steps (local steps, branch choices,
// exit / end, rendezvous) and time rounds.
//
// Zero-time steps are generated per process so that a partial-order reduction can later pick a
// subset of them; a round is global and only enabled when no zero-time step is.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model.h"
#include "pgcd/checker/check_result.h"
#include "state.h"

namespace pgcd::checker {

inline constexpr std::uint16_t kNoProcess = 0xFFFF;

// What a transition did, enough to replay and describe it from its source state.
struct Step {
  StepKind kind = StepKind::Local;
  std::uint16_t proc = kNoProcess;     // the process that moves; for a rendezvous the sender
  std::uint16_t partner = kNoProcess;  // for a rendezvous: the receiver
  std::uint16_t choice = 0;            // Branch: 0 true, 1 false; rendezvous: the receiver's case
  friend bool operator==(const Step&, const Step&) = default;
};

struct Successor {
  Step step;
  State state;
};

// Appends the zero-time steps in which process `p` takes part as the active side (its own local
// step, branch or exit, or its send together with the receiver's case).
void zero_time_steps_of(const Model& m, const State& s, std::size_t p, std::vector<Successor>& out);

// Appends every enabled zero-time step of `s`.
void zero_time_steps(const Model& m, const State& s, std::vector<Successor>& out);

// A list of successors that keeps its states' storage across clear(), so that refilling it allocates
// nothing once it has grown (the search's hot path). Element i < size() is valid until the next clear.
class SuccessorBuffer {
 public:
  void clear() { n_ = 0; }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  Successor& operator[](std::size_t i) { return items_[i]; }
  const Successor& operator[](std::size_t i) const { return items_[i]; }
  const Successor* begin() const { return items_.data(); }
  const Successor* end() const { return items_.data() + n_; }
  // Appends a successor: `step` and a copy of `s`.
  Successor& add(const Step& step, const State& s);

 private:
  std::vector<Successor> items_;
  std::size_t n_ = 0;
};

// The same as zero_time_steps, appending to `out` (the same successors in the same order).
void zero_time_steps(const Model& m, const State& s, SuccessorBuffer& out);

// True when every process that has not terminated stands at a motion point and at least one has not
// terminated. The caller must only take the round when no zero-time step is enabled (maximal
// progress).
bool round_ready(const Model& m, const State& s);

// What the time step from `s` does (SEMANTICS §3 "Durations"). A motion that has not started starts
// (its duration computed from its arguments); the step lasts until the earliest end of a motion, or
// one unit when only waiting motions run; motions that end then complete, the others stay in
// progress. A receive's waiting motion runs for the step, starting and ending with it, so unit
// durations give exactly the rounds of SEMANTICS §3. Requires round_ready(m, s).
struct RoundPlan {
  ExactTime length = ExactTime::one();
  std::vector<std::uint8_t> starts, ends;  // per process; 1 for waiting motions, 0 for terminated ones
  std::vector<ExactTime> running;          // per process at a motion statement: its time left at the start
  std::string error;                       // non-empty: a duration could not be computed, no step
};
RoundPlan plan_round(const Model& m, const State& s);

// The state after the step from `s`: motions that end complete (control moves past them), the others
// and receives stay, each moving process's last motion is the one it runs. Requires round_ready(m, s)
// and a plan without error.
State round_successor(const Model& m, const State& s, const RoundPlan& plan);
State round_successor(const Model& m, const State& s);

bool all_terminated(const State& s);

}  // namespace pgcd::checker
