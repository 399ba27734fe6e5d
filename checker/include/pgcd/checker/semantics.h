// The rules of SEMANTICS §3 as a next-state interface: a system, its states, the zero-time steps and
// the time step (durations included) from a state, and what each step records. The explorer and its
// partial-order reduction run on the same functions (transitions.h); a runtime or a simulator that
// executes the programs goes through this header instead of writing the rules again.
//
// Data is what the checker tracks (SEMANTICS §3 "Data"): a condition it does not track gives both
// branch steps, and an argument it does not track is unknown (nullopt) in the combination; the
// statement each step executes is given so that an executor with concrete values can pick the branch
// and evaluate the argument itself.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_options.h"
#include "pgcd/checker/check_result.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::frontend {
struct Stmt;
}

namespace pgcd::checker {

// A global state, by its canonical encoding: two states are the same exactly when their bytes are.
struct SystemState {
  std::string bytes;
  friend bool operator==(const SystemState&, const SystemState&) = default;
};

// One step from a state: what it does (for a time step, the combination of motions it runs, with
// starts/ends flags), how long it takes, and the state after it.
struct SemanticStep {
  TraceStep step;                             // kind, process, partner, location, text, message, motions
  const frontend::Stmt* statement = nullptr;  // the statement executed (null for time steps and the
                                              // step past a program's end)
  const frontend::Stmt* partner_statement = nullptr;  // Send: the receiver's receive statement
  std::uint32_t choice = 0;                   // Branch: 0 the true branch, 1 the false one; Send: the case
  std::int64_t length_num = 0;                // the time the step takes, length_num / length_den (exact);
  std::int64_t length_den = 1;                // 0 for zero-time steps
  SystemState next;
};

class Semantics {
 public:
  // The automata of `system` under `data`. Input errors go to `diags`; then the result is null.
  // Warnings of the construction (an unreceivable label, ...) go to `warnings` when given.
  static std::unique_ptr<Semantics> build(const SystemSpec& system, DataSemantics data,
                                          frontend::Diagnostics& diags, std::vector<Warning>* warnings = nullptr);
  ~Semantics();
  Semantics(const Semantics&) = delete;
  Semantics& operator=(const Semantics&) = delete;

  std::size_t process_count() const;
  const std::string& process_name(std::size_t p) const;
  bool timed() const;  // some motion takes other than one time unit

  SystemState initial() const;

  // Every enabled zero-time step of `s` (local steps, branches, the step past a program's end,
  // rendezvous), in the order the explorer takes them.
  std::vector<SemanticStep> zero_time_steps(const SystemState& s) const;
  // The index of process `name` (SystemSpec order); process_count() when there is none.
  std::size_t process_index(const std::string& name) const;

  // The time step from `s` when time may pass (no zero-time step is enabled and every process that
  // has not terminated stands at a motion point or in a motion); nullopt otherwise. When a duration
  // cannot be computed there, nullopt and the reason in `error`.
  std::optional<SemanticStep> time_step(const SystemState& s, std::string* error = nullptr) const;

  bool all_terminated(const SystemState& s) const;
  // No step at all and some process has not terminated (SEMANTICS §4).
  bool deadlocked(const SystemState& s) const;

  // Every process of `s`: where it stands and why it cannot move, as a deadlock report gives it.
  std::vector<ProcessStatus> processes(const SystemState& s) const;

 private:
  struct Impl;
  explicit Semantics(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgcd::checker
