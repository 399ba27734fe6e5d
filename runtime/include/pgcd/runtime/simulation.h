// pgcd-run's embedded simulator: the programs of a model executed concretely (SEMANTICS §3: rendezvous with
// payloads shifted between frames, maximal progress, durations, parked processes), each motion given a
// concrete behaviour (the post-state nearest to its start, reached linearly over the motion's duration),
// and a monitor that judges the run at every sample and every event: the motion's pre at its start, inv
// during it, post at its end, the annotation at every motion point, each process's own footprint inside
// its motion footprint, and every pair of own footprints and every own footprint and obstacle disjoint
// (exactly, on the concrete shapes; a pair with no exact test is reported as undecided, never as clear).
//
// The control flow is the checker's (pgcd/checker/semantics.h); the data is the runtime's own: every local
// has a value, and branches the checker leaves open are decided by those values.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"

namespace pgcd::runtime {

// One step of a trace of `pgcd-mc --deadlock --json` (its "trace" array): what --replay follows.
struct ReplayStep {
  std::string kind;     // "local", "send", "branch", "round", ... (checker::to_string(StepKind))
  std::string process;  // empty for a round
  std::uint32_t line = 0, col = 0;
  std::string text;     // the step's canonical text, as the trace prints it
};

struct SimulationOptions {
  double dt = 0.01;                    // time between two samples of the monitor (time units)
  std::optional<double> until;         // stop at this time (the run then ends without a verdict on later times)
  std::optional<std::uint64_t> seed;   // pick among concurrent zero-time steps at random; none: declaration order
  bool keep_going = false;             // record every violation instead of stopping at the first
  double eps = 1e-9;                   // equalities hold within eps (SEMANTICS §5), as in pgcd-mc
  std::uint64_t max_zero_time_steps = 100000;  // in a row, without time passing: a limit (a Zeno cycle)
  std::uint64_t max_time_steps = 1000000;
  geometry::StateValues initial;       // the physical state at time 0 (geometry::initial_state, overrides)
  // Follow these steps instead of choosing (--replay): the run takes each step of the trace in turn while
  // the concrete data allow it, and ends where the trace ends or where it cannot be followed.
  std::optional<std::vector<ReplayStep>> replay;
};

enum class EventKind { Step, MotionStart, MotionEnd, Print, Terminate, Violation, Undecided, Deadlock };

struct Event {
  EventKind kind = EventKind::Step;
  std::string time;      // exact: "0", "2", "1/3"
  double t = 0;
  std::string process;   // empty for events of the whole system
  std::string what;      // one line: the statement, the motion and its arguments, the violation
  std::string where;     // "FILE:LINE" of the statement, when there is one
};

struct Violation {
  std::string time;
  double t = 0;
  std::string check;                    // "pre", "inv", "post", "annotation", "invariant", "containment", "collision"
  std::vector<std::string> components;  // the processes (and obstacle) involved
  std::string message;                  // one line
  geometry::StateValues state;          // the physical state at that moment
};

enum class RunStatus {
  Completed,     // every process terminated
  UntilReached,  // --until T reached
  Violation,     // the monitor found a violation
  Deadlock,      // no step possible, some process not terminated
  IdleForever,   // time passes and nothing can ever change: every process left waits in a receive that
                 // nothing serves (pgcd-mc's idle-forever warning), its waiting motion moving nothing
  Limit,         // a limit was hit (a zero-time cycle, the number of time steps)
  ReplayEnded,   // --replay: every step of the trace was taken; the run stops there (no deadlock there)
  ReplayDiverged,  // --replay: a step of the trace is not possible with the concrete data (message says which)
  InputError,    // the model cannot be run (a program error, a motion without a behaviour)
};

struct SimulationResult {
  RunStatus status = RunStatus::Completed;
  std::vector<Event> events;
  std::vector<Violation> violations;
  std::vector<std::string> undecided;             // monitor checks that have no exact answer, each once
  std::vector<checker::ProcessStatus> deadlocked;  // every process, when status is Deadlock
  frontend::Diagnostics diagnostics;              // why, when status is InputError
  std::string message;                            // one line on how the run ended
  std::string end_time;
  std::uint64_t samples = 0;
  std::uint64_t time_steps = 0;
  geometry::StateValues final_state;
};

// Called at every sample with the time and the physical state (for --trace).
using SampleSink = std::function<void(double t, const geometry::StateValues& state)>;

// Runs the model. `info` and the programs of `system` must outlive the call.
SimulationResult simulate(const frontend::ModelInfo& info, const checker::SystemSpec& system,
                          const SimulationOptions& options, const SampleSink& sink = {});

const char* to_string(RunStatus s);  // "completed", "until-reached", "violation", "deadlock", "idle-forever", "limit",
                                     // "replay-ended", "replay-diverged", "input-error"

}  // namespace pgcd::runtime
