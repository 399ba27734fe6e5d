// The semantic oracle: random concrete executions of a model, judged point by point.
//
// It is a second, independent judge of `pgcd-mc --collisions`: it shares no code with the VC generation,
// the symbolic model, the solver or the discharge. It reads the model through the frontend, evaluates
// frames, formulas and shapes at one concrete state with the numeric evaluator (evaluator.h) and tests
// footprints with exact point membership (shape_membership.h). Everything else is here: a concrete
// interpreter of the programs (SEMANTICS §2-§3), a search for states that satisfy a motion's inv or post,
// and the point-sampling collision test.
//
// An execution is a real behaviour of the model under SEMANTICS: every violation it reports comes with
// the state (and for geometry a point in both shapes, re-checked with `contains`), so a model that
// `--collisions` proves must never show one.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pgcd/geometry/model_state.h"

namespace pgcd::oracle {

struct OracleOptions {
  int max_rounds = 10;          // an execution stops after this many rounds (programs may loop forever)
  int max_zero_time_steps = 2000;  // per phase between rounds: more is a Zeno run, ended
  int inv_samples = 3;          // intermediate states drawn per round
  int shape_samples = 250;      // interior points drawn per shape and check
  int boundary_samples = 60;    // boundary points per shape (bisection along rays)
  int search_restarts = 40;     // random starts of the state search
  double eps = 1e-9;            // SEMANTICS §5's epsilon for equalities in annotations and pres
};

// One thing the oracle found wrong in an execution.
struct Violation {
  // "collision" (two processes' own footprints), "obstacle" (a process's own footprint and an obstacle),
  // "annotation", "pre", "containment" (own footprint outside the current motion's footprint).
  std::string kind;
  std::string what;   // human-readable: who, where, which formula
  int round = 0;      // the round whose start / sampled state shows it (0: before the first round)
  std::string moment; // "start", "inv sample k", "end"
  geometry::StateValues state;
  std::optional<Eigen::Vector3d> point;  // a point in both shapes (collision) or in own, outside the motion's
  // Whether the violation is numerically robust: formulas fail by more than the oracle's own accuracy
  // (1e-10 beyond eps), points lie deeper than 1e-8 (plus eps for touching pairs) inside both shapes.
  // A marginal violation is reported but never counted as a disagreement.
  bool robust = true;
  double magnitude = 0.0;
};

struct ExecutionResult {
  enum class End { RoundLimit, Terminated, Deadlock, Zeno, Stuck, Violation, Unsupported };
  End end = End::RoundLimit;
  std::string end_reason;           // for Stuck, Deadlock, Unsupported
  int rounds = 0;
  std::vector<std::string> trace;   // zero-time steps and rounds, with states
  std::vector<Violation> violations;  // the first robust one ends the execution; marginal ones before it
  int states_checked = 0;
  int inv_samples_missed = 0;       // intermediate states the search could not find (not a violation)
  int unchecked_shapes = 0;         // shapes whose membership cannot be tested (hull)
};

const char* to_string(ExecutionResult::End end);

// A loaded model ready to execute. Owns the parsed model and its resolved view.
class Oracle {
 public:
  // Loads and checks `path` with the frontend; nullopt with the diagnostics in `error` if it fails.
  static std::unique_ptr<Oracle> load(const std::string& path, std::string* error);
  ~Oracle();

  ExecutionResult execute(std::mt19937_64& rng, const OracleOptions& options);

  // Best effort: whether a refuted VC's witness state is a state the model can be in at all: every
  // invariant and state range holds (within eps) and every connected input equals its source. `why`
  // says what fails. Keys are "P.v" and "P.v@start" as in pgcd-mc's JSON.
  bool witness_plausible(const geometry::StateValues& witness, std::string* why) const;

  struct Impl;

 private:
  explicit Oracle(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

std::string format_state(const geometry::StateValues& state);
std::string format_violation(const Violation& v);

}  // namespace pgcd::oracle
