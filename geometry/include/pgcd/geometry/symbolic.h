// Model expressions as solver terms: the symbolic twin of evaluator.h. Every frame is
// composed into the world frame, so a point is three terms of world coordinates over the state variables
// of the processes; a formula is a solver formula; a shape is its kind, its world frame and its arguments
// as terms. The verification conditions are built from these values; the numeric evaluator and this one
// read the same expression trees with the same rules (docs/model-language.md §2-§4).
//
// Why two evaluators and not one templated over its value type (as Drake's scalars or Ceres' Jets):
// the numeric one is the independent judge of this one. A refutation's witness is re-checked by it
// (witness_recheck.h), and the semantic oracle executes models with it, so that a mistake in the
// symbolic reading of the model cannot confirm itself. One template would make every such mistake
// shared by the VCs and by their checks. tests/geometry/symbolic_test.cpp keeps the two in step on
// every construct; the price is that a new construct is written twice.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/solver/formula.h"

namespace pgcd::geometry {

struct SymScalar { solver::TermId t = -1; };
struct SymBool { solver::FormulaId f = -1; };
struct SymPoint { std::array<solver::TermId, 3> c{}; };   // world coordinates
struct SymVector { std::array<solver::TermId, 3> c{}; };  // world components
// One factor of a frame as the model composes it: a translation by `t` (axis < 0) or a rotation by
// `angle` about the coordinate axis `axis` (0, 1, 2).
struct FrameFactor {
  int axis = -1;
  solver::TermId angle = -1;
  std::array<solver::TermId, 3> t{-1, -1, -1};
};

// A rigid transform from a frame's coordinates to world coordinates: world = r * local + t,
// r row-major (r[3 * i + j] is row i, column j).
struct SymFrame {
  std::array<solver::TermId, 9> r{};
  std::array<solver::TermId, 3> t{};
  // When known, how r and t were composed: world = f1 * f2 * ... * fn (empty: the world frame itself).
  // Null when unknown (a frame built otherwise). Whoever rewrites r and t rewrites these factors the same
  // way, or drops them: the enclosures read them as the same transform.
  std::shared_ptr<const std::vector<FrameFactor>> chain;
};

// A shape at a symbolic state. For every kind but hull and union: `frame` is the world pose of its first
// argument, `scalars` its scalar arguments in order, `points` its point and vector arguments in order as
// coordinates in `frame` (so a box's centre and half-extents, a prism's polygon, box_corners' corners).
// Hull: `parts` and `points` (world coordinates, frame unused); union: `parts`.
struct SymShape {
  frontend::ShapeKind kind = frontend::ShapeKind::Sphere;
  SymFrame frame;
  std::vector<solver::TermId> scalars;
  std::vector<SymPoint> points;
  std::vector<SymShape> parts;
};

using SymValue = std::variant<SymBool, SymScalar, SymPoint, SymVector, SymFrame, SymShape>;

// The parts of a union, nested unions flattened, in order; a shape that is not a union is its own one
// part. The pointers point into `s`.
std::vector<const SymShape*> union_parts(const SymShape& s);

// The world frame (identity rotation, zero translation) as constant terms of `ctx`.
SymFrame world_frame(solver::Context& ctx);

// Which copy of the state variables a name reads.
enum class Instant {
  Current,  // the state the formula speaks of ("P.v")
  Start,    // the state at which the current motion started ("P.v@start"); start(v) reads it
};

// What start(v) reads: in a motion's inv, post and inv/post footprints the value at the motion's start
// ("P.v@start"); anywhere else (annotations, preconditions, invariants, pre footprints) v itself.
enum class StartReads { Itself, MotionStart };

class SymbolicModel {
 public:
  // `info` and `ctx` must outlive this object. Formulas are built with exact equalities; the VC
  // generator relaxes its goals by the tolerance of `==` (solver::Context::vc), which is not ours.
  SymbolicModel(const frontend::ModelInfo& info, solver::Context& ctx);

  // The solver variable of a state variable or input of `process` ("P.v" or "P.v@start"), created on first
  // use with the range of its `state ... between` declaration. A connected input is its source state.
  solver::TermId variable(const std::string& process, const std::string& var, Instant instant = Instant::Current);
  // The solver variable named `name` (e.g. a footprint point "p.x"), created on first use with `domain`.
  solver::TermId free_variable(const std::string& name, solver::Interval domain);

  // An expression written in `process`'s type (empty: the top level, whose root is the world, or
  // `root_pose` for an obstacle placed on a mount), with motion parameters bound to values.
  // Returns nullopt and sets `error` (at the offending expression's file and position) when the
  // expression has no symbolic form (e.g. inside() of a hull, which needs a convex-combination witness).
  std::optional<SymValue> evaluate(const frontend::Expr& expr, const std::string& process, frontend::Diagnostic* error,
                                   const std::map<std::string, SymValue>& bindings = {},
                                   const std::optional<SymFrame>& root_pose = std::nullopt,
                                   StartReads start = StartReads::Itself);

  // Conjunction of `process`'s invariants and state ranges at `instant`.
  std::optional<solver::FormulaId> invariant(const std::string& process, Instant instant, frontend::Diagnostic* error);
  // World pose of `process`'s root frame (its place) and of a frame or mount of its type.
  std::optional<SymFrame> frame(const std::string& process, const std::string& frame, frontend::Diagnostic* error);

  // The membership formula "point p lies in the closed shape s" (shape_membership.h at a symbolic state).
  // nullopt for a hull (see evaluate).
  std::optional<solver::FormulaId> inside(const SymPoint& p, const SymShape& s);

  // From now on `process`'s root frame is the world frame (call it before anything is evaluated): the
  // footprint-abstraction VC compares a process's footprints in its own frame, where its ancestors'
  // state plays no part. Another SymbolicModel on the same context shares its variables.
  void detach(const std::string& process) { detached_.insert(process); }

  solver::Context& context() { return ctx_; }
  const frontend::ModelInfo& info() const { return info_; }

 private:
  struct Impl;
  const frontend::ModelInfo& info_;
  solver::Context& ctx_;
  std::map<std::string, solver::TermId> variables_;
  std::map<std::string, SymFrame> frame_cache_;  // "P.frame", "P.frame@start", "world.m"
  // "P.name" -> (value, whether it reads state variables): parameters fold to constants.
  std::map<std::string, std::pair<solver::TermId, bool>> param_cache_;
  long reads_ = 0;  // state variable reads so far (tells constant parameters from state-dependent ones)
  int depth_ = 0;
  std::set<std::string> detached_;
  friend struct Impl;
};

}  // namespace pgcd::geometry
