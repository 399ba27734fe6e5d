// Numeric evaluation of model expressions at one state (docs/model-language.md §2-§4): frames to world
// transforms (Eigen::Isometry3d), points and vectors to world coordinates, shapes to placed shapes.
// This is the exact-state view used by `--show`, by the re-check of every witness and by the semantic
// oracle; the VCs reason over sets of states and enclose these same formulas with interval arithmetic
// through the symbolic model (symbolic.h), which is written apart from this one on purpose: see there.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"

namespace pgcd::geometry {

// A shape placed in the world. Points and vectors are coordinates in `frame` (the world pose of the
// shape's first argument; identity for hull and union, whose points are then world coordinates).
struct PlacedShape {
  frontend::ShapeKind kind = frontend::ShapeKind::Sphere;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  std::vector<double> scalars;           // the scalar arguments, in order
  std::vector<Eigen::Vector3d> points;   // point and vector arguments, in order
  std::vector<PlacedShape> parts;        // union and hull operands that are shapes

  // Every number of the shape and its parts is finite (a shape with an infinite or NaN number decides
  // nothing about membership or overlap).
  [[nodiscard]] bool all_finite() const;
  // Scalar argument i, or 0 when the shape has fewer.
  [[nodiscard]] double scalar(std::size_t i) const { return i < scalars.size() ? scalars[i] : 0.0; }
};

struct PointValue { Eigen::Vector3d p; };
struct VectorValue { Eigen::Vector3d v; };
using Value = std::variant<bool, double, PointValue, VectorValue, Eigen::Isometry3d, PlacedShape>;

// Thrown inside the evaluator only; the public functions catch it and hand its diagnostic to the caller.
// The diagnostic is at the expression's file and position (ModelInfo::file_of), or at no place when the
// caller named something the model does not have (an unknown process or frame).
struct EvaluationError {
  frontend::Diagnostic diagnostic;
};

class ModelEvaluator {
 public:
  // `info` must outlive the evaluator. Missing state values count as 0.
  ModelEvaluator(const frontend::ModelInfo& info, StateValues state);

  // World pose of frame `frame` ("root", a frame or a mount of the process's type) of `process`.
  // Each function returns nullopt and sets `error` when the value cannot be computed.
  std::optional<Eigen::Isometry3d> frame(const std::string& process, const std::string& frame,
                                         frontend::Diagnostic* error);
  // World pose of a world mount.
  std::optional<Eigen::Isometry3d> world_mount(const std::string& mount, frontend::Diagnostic* error);
  // An expression written in `process`'s type (process empty: the top level, e.g. an obstacle whose
  // `root` is `root_pose`), with optional bindings of motion parameters.
  std::optional<Value> evaluate(const frontend::Expr& expr, const std::string& process, frontend::Diagnostic* error,
                                const std::map<std::string, Value>& bindings = {},
                                const Eigen::Isometry3d& root_pose = Eigen::Isometry3d::Identity());

  // How far the state is from satisfying the formula `e`: 0 exactly when evaluate(e) is true (the same
  // equality tolerance, the same start state), otherwise a positive number that shrinks as the state approaches
  // a satisfying one (and, conjunct by conjunct, is continuous where the atoms are), for a local search. It
  // recurses with polarity through `&&`, `||` and `!` (a `!` is pushed in), and into `def`s and calls of defs
  // in their own context, as evaluate() expands them. Atoms: `a <= b` violated gives a - b, `a < b` gives
  // a - b plus a small positive gap (so equality is violated), `>=` and `>` alike; `a == b` gives
  // |a - b| - eps, `a != b` violated gives eps - |a - b| plus the gap; `inside(p, S)` gives the distance from
  // p to S where it is easy (sphere, half sphere, box, box_corners, cylinder, capsule, a union of these; the
  // depth to leave a sphere, box, box_corners or cylinder for its negation) and 1 for the other shapes; any
  // other formula gives 0 when it holds and 1 when not (also an atom that is undefined, NaN, where evaluate()
  // calls it false). nullopt and `error` as evaluate() (for well-sorted formulas: the model check's sorts).
  std::optional<double> violation(const frontend::Expr& e, const std::string& process, frontend::Diagnostic* error,
                                  const std::map<std::string, Value>& bindings = {});
  // The same, conjunct by conjunct: the formula split at its conjunctions (`&&`, a `!` of `||`, through defs),
  // one entry per conjunct, each >= 0 and 0 exactly when that conjunct holds; their number depends on the
  // formula only, never on the state. violation() is their sum. A local search takes them as its residuals.
  std::optional<std::vector<double>> violations(const frontend::Expr& e, const std::string& process,
                                                frontend::Diagnostic* error,
                                                const std::map<std::string, Value>& bindings = {});

  // `a == b` holds when |a - b| <= eps (and `!=` when it is more); 0 (the default) compares exactly.
  // The VCs use SEMANTICS §5's epsilon (the command's --eps) for equalities in goals.
  void set_equality_tolerance(double eps) { eps_ = eps; }

  // The state at which the current motion started: `start(v)` reads it (without it, the current value).
  void set_start_state(StateValues start) { start_state_ = std::move(start); }

  const frontend::ModelInfo& info() const { return info_; }
  const StateValues& state() const { return state_; }

 private:
  struct Context;
  Value eval(const frontend::Expr& e, const Context& ctx);
  // `name` as written at `e` (a field `P.name` reads it in P's context).
  Value eval_name(const frontend::Expr& e, const std::string& name, const Context& ctx);
  Value eval_field(const frontend::Expr& e, const Context& ctx);
  Value eval_binary(const frontend::Expr& e, const Context& ctx);
  Value eval_call(const frontend::Expr& e, const Context& ctx);
  Value eval_shape(frontend::ShapeKind kind, const frontend::Expr& e, const Context& ctx);
  // violation(): the conjuncts of `e` (positive) or of `!e` (negative) appended to `terms`; the violation of
  // one conjunct; of an `inside`; the def that `e` names (an identifier or a field `P.name`) or calls, as
  // eval_name and eval_call expand it, with `inner` set to its body's context (null when `e` names no def).
  void violation_terms(const frontend::Expr& e, const Context& ctx, bool positive, std::vector<double>& terms);
  double violation_of(const frontend::Expr& e, const Context& ctx, bool positive);
  double inside_violation(const frontend::Expr& e, const Context& ctx, bool positive);
  const frontend::MacroDecl* named_def(const frontend::Expr& e, const Context& ctx, Context& inner);
  void bind_def_arguments(const frontend::Expr& e, const Context& ctx, const frontend::MacroDecl& macro,
                          Context& inner);
  Eigen::Isometry3d process_root(const std::string& process);
  Eigen::Isometry3d process_frame(const std::string& process, const std::string& frame);
  double param(const std::string& process, const std::string& name);

  const frontend::ModelInfo& info_;
  StateValues state_;
  std::optional<StateValues> start_state_;
  double eps_ = 0.0;
  std::map<std::string, Eigen::Isometry3d> frame_cache_;  // "Process.frame"
  int depth_ = 0;
};

}  // namespace pgcd::geometry
