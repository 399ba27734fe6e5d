// The concrete end state of a motion that has no trajectory of its own: among the states that satisfy the
// motion's post (start(v) read at the start state, the motion's arguments bound), one nearest to the start,
// changing only the state variables the motion modifies (frontend::modified_states). The simulator then
// moves the process from the start to it (linearly; not here).
//
// How it is found (nearest_post.cpp): a bounded least-squares search (Ceres) over the modified variables,
// whose residuals are the post's violations conjunct by conjunct (ModelEvaluator::violations, equalities
// aimed at exactly, with tolerance 0), weighted by a growing penalty, and a small pull to the start; the
// variables' declared ranges are its bounds. It starts from the start state, then, if that fails, from the
// ranges' midpoints and a few fixed pseudo-random points (the results are deterministic). The point found
// is polished: variables within 1e-6 of their start value are put back there, and the point is rounded to
// the decimal grids 1e-15 ... 1e-6, so that a post that pins a value at a decimal number (`theta == 1`,
// `dist(pos, dst) <= 0` with dst = (2, 0, 0)) can hold exactly. Among the candidates that hold, the one
// whose violation at tolerance 0 is least wins (an equality met exactly rather than at the edge of eps),
// then the one nearest to the start; one that meets the post exactly is then moved towards the start, by
// bisection on the segment, as far as the post still holds exactly (a hinge `x >= 1` ends at 1). Every
// candidate is CONFIRMED by ModelEvaluator::evaluate() at the given tolerance (`set_equality_tolerance(eps)`,
// `set_start_state(start)`) and inside the ranges;
// there is NO tolerance for the other comparisons: a state evaluate() rejects is never returned.
//
// Limits: a local search, so "nearest" is local: the least-norm steps from the start reach the nearest
// solution of a post whose conjuncts are (nearly) linear in the variables, and a nearby one otherwise; one
// found from a later start is the first that holds, not the nearest of all. A post it cannot solve gives an error: an unsatisfiable one; one whose
// solutions the search does not reach from its starts (far, disconnected, behind a flat violation such as
// `inside` of a shape without a distance, an atom that is 0 or 1); and a non-strict comparison that pins a
// value floating point cannot reach exactly (`dist(p, q) <= 0` where q is no decimal point after the
// frames' rounding: write `== 0`, which holds within eps, for such a post).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/model_state.h"

namespace pgcd::runtime {

struct PostSearch {
  std::optional<geometry::StateValues> end;  // the start with the modified variables moved; nullopt: none found
  std::string error;                         // why none was found, naming the motion and the process, one line
};

// `bindings`: the motion's parameters (geometry::Value, as the evaluator takes them). `eps`: the equality
// tolerance (SEMANTICS §5's epsilon). No post, or the post already true at the start: the start itself.
// Inputs and the other processes' states are never changed.
PostSearch nearest_post(const frontend::ModelInfo& info, const std::string& process, const frontend::MotionDecl& motion,
                        const geometry::StateValues& start, const std::map<std::string, geometry::Value>& bindings,
                        double eps);

}  // namespace pgcd::runtime
