// The memos that the phases of one collision check share: the variables of each formula and the
// connected components of each hypothesis (substitution.h). The broad phase, the discharge and the audit
// ask about the same hypotheses; one set of memos splits each once rather than once per phase. The
// context only grows meanwhile, so what the memos hold stays true.
#pragma once

#include <vector>

#include "pgcd/geometry/vc_discharge.h"
#include "substitution.h"

namespace pgcd::geometry {

struct Analysis {
  explicit Analysis(const solver::Context& ctx) : variables(ctx), cone(ctx, variables) {}
  Analysis(const Analysis&) = delete;  // cone refers to variables
  Analysis& operator=(const Analysis&) = delete;
  FormulaVariables variables;
  ConeOfInfluence cone;
};

// separate_groups and discharge (vc_discharge.h) with shared memos; not safe from several threads at once.
std::vector<GroupResult> separate_groups(VcSet& set, const DischargeOptions& options, Analysis& analysis);
std::vector<VcResult> discharge(VcSet& set, const DischargeOptions& options, Analysis& analysis);

}  // namespace pgcd::geometry
