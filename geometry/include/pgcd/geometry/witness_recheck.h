// The independent re-check of refutations (SEMANTICS §5: "Witnesses are re-checked by independent
// code"). A refuted VC's witness was found and re-checked by the solver on its own formula DAG; here it
// is evaluated again by the numeric evaluator (evaluator.h, shape_membership.h: Eigen and doubles, no
// solver term) against the model's own expressions: the hypotheses of the VC's phase (every process's
// invariant, the moving processes' annotations at the round's start, their motions' inv or post) and
// the goal (false at the witness), or the witness point (in both footprints, deeper than eps where
// touching is allowed; or in the first and outside the second).
#pragma once

#include <string>
#include <vector>

#include "pgcd/geometry/vc.h"
#include "pgcd/geometry/vc_discharge.h"

namespace pgcd::geometry {

// Re-checks every refuted VC with a witness. One that fails is no refutation: it becomes unknown, with
// what failed. Parts that the numeric evaluator cannot judge (a hull's membership, the branch
// conditions of the program, what an annotation or a parked process's post said of other processes
// at an earlier moment, arguments it does not know) are skipped and named in the result's `how`.
void recheck_witnesses(const frontend::ModelInfo& info, const VcSet& set, std::vector<VcResult>& results, double eps);

}  // namespace pgcd::geometry
