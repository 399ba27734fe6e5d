// Second looks at the discharged VCs that decide whether a "proved" is honest (SEMANTICS §5, "What makes
// a proved sound"): definedness and vacuity. Both run after discharge, on the same solver context.
#pragma once

#include <string>
#include <vector>

#include "pgcd/geometry/vc.h"
#include "analysis.h"
#include "pgcd/geometry/vc.h"
#include "pgcd/geometry/vc_discharge.h"

namespace pgcd::geometry {

struct AuditFindings {
  std::vector<std::string> warnings;  // a vacuous initial state, vacuous combinations
};

// Definedness: a VC whose hypotheses admit a state at which one of its terms (hypothesis, goal, shapes)
// is undefined (sqrt of a negative, division by zero, ...) is not proved (nor refuted by contradictory
// hypotheses) unless that is shown impossible; such verdicts become unknown, with the reason.
// Vacuity: a proved VC whose hypotheses are unsatisfiable is marked vacuous (VcResult::vacuous).
// Warnings name the combinations whose pre-state hypotheses and the initial state that are vacuous.
// The pairs of the footprint groups proved apart by the broad phase (`groups`, parallel to set.groups)
// get the same two looks: a member whose definedness is not shown makes its apart pairs VCs, unknown
// (appended to set.vcs and results), and a group whose hypothesis is unsatisfiable is marked vacuous.
AuditFindings audit_verdicts(VcSet& set, std::vector<VcResult>& results, std::vector<GroupResult>& groups,
                             const DischargeOptions& options, Analysis& analysis);

}  // namespace pgcd::geometry
