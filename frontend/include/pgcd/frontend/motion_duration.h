// A motion's duration as the commands read it (SEMANTICS §3 "Durations"): `duration d` is a positive
// number, an expression over the motion's parameters, the type's parameters and constants; without it
// the motion takes one time unit. `duration between a and b` is rejected by the model checks (zones are
// not built yet), so it never reaches here.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "pgcd/frontend/model_check.h"

namespace pgcd::frontend {

struct MotionDuration {
  // Reads no motion parameter: its value (1 when not written). Otherwise nullopt.
  std::optional<double> constant;
  // The indices of the motion parameters the duration reads (empty when constant).
  std::vector<std::size_t> params_read;
};

MotionDuration motion_duration(const ModelInfo& info, const ResolvedProcess& process, const MotionDecl& motion);

// The duration of one call: the motion's parameters bound to `args` (numbers; one per parameter, in
// order; a point parameter's entry is ignored). nullopt when it is no finite positive number.
std::optional<double> evaluate_duration(const ModelInfo& info, const ResolvedProcess& process,
                                        const MotionDecl& motion, const std::vector<std::optional<double>>& args);

}  // namespace pgcd::frontend
