// The run-time monitor of pgcd-run (simulation.h): judges one concrete moment of a run against the model,
// with the numeric evaluator (geometry/evaluator.h) and exact tests of concrete shapes (concrete_shapes.h).
// It shares no code with the VCs, so a run is an independent judge of what pgcd-mc proves.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::runtime {

// A motion being executed by one process.
struct ActiveMotion {
  const frontend::ResolvedProcess* process = nullptr;
  const frontend::MotionDecl* motion = nullptr;
  std::optional<std::string> label;               // of the motion or receive statement
  std::map<std::string, geometry::Value> bindings;  // the parameters, fixed at the start (world coordinates)
  geometry::StateValues start;                    // the whole physical state at its start
  geometry::StateValues end;                      // where its modified variables end (the behaviour's target)
  std::set<std::string> modifies;                 // "P.v"
  std::map<std::string, const frontend::TrajectoryDecl*> trajectories;  // "P.v" -> the motion's trajectory of v
  double t_start = 0;
  double duration = 1;
  bool waiting = false;                           // a receive's waiting motion
  std::string text;                               // "MoveFromTo(Pnt(0, 0, 0), Pnt(2, 0, 0))"
  const std::string& name() const;                // the process's name
};

// One thing the monitor found wrong at a moment.
struct Finding {
  std::string check;                    // "pre", "inv", "post", "annotation", "invariant", "containment", "collision"
  std::vector<std::string> components;
  std::string message;
};

// Where a motion stands at the moment judged: its footprint role follows (pre at the start, post at the end).
enum class MotionPhase { Start, During, End };

class Monitor {
 public:
  Monitor(const frontend::ModelInfo& info, double eps);

  // The motion's pre and the annotation of its label, at its start.
  void at_start(const ActiveMotion& m, const geometry::StateValues& state, std::vector<Finding>& out);
  // The motion's inv (start(v) at the motion's start).
  void during(const ActiveMotion& m, const geometry::StateValues& state, std::vector<Finding>& out);
  // The motion's post.
  void at_end(const ActiveMotion& m, const geometry::StateValues& state, std::vector<Finding>& out);
  // Every process's state ranges and invariants.
  void invariants(const geometry::StateValues& state, std::vector<Finding>& out);
  // The shapes: each moving process's own footprint inside its motion footprint for `phase`, and every
  // pair of own footprints and own footprint and obstacle disjoint (touching where the model allows it).
  // `moving[p]`: process p's motion and its phase, absent for a parked process. Checks with no exact
  // answer go to `undecided` (one line each).
  void footprints(const geometry::StateValues& state,
                  const std::map<std::string, std::pair<const ActiveMotion*, MotionPhase>>& moving,
                  std::vector<Finding>& out, std::set<std::string>& undecided);

 private:
  // Whether `formula` of `process` holds; a formula that cannot be evaluated is a finding of `check`.
  void judge(const frontend::Expr* formula, const std::string& process, const geometry::StateValues& state,
             const geometry::StateValues* start, const std::map<std::string, geometry::Value>& bindings,
             const std::string& check, const std::string& what, std::vector<Finding>& out);

  const frontend::ModelInfo& info_;
  double eps_;
};

}  // namespace pgcd::runtime
