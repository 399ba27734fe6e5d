// The `pgcd-mc --show` report: the component tree, and every frame and footprint placement in world
// coordinates, at one state.
#pragma once

#include <string>

#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/model_state.h"

namespace pgcd::geometry {

// The report as text (ends with a newline). Expressions that cannot be evaluated at `state` (e.g. a
// sqrt of a negative number) are reported in place, not thrown.
std::string show_model(const frontend::ModelInfo& info, const StateValues& state);

// One placed shape as the report prints it: its kind and arguments, then "in <pose>", each line starting
// with `indent`; union and hull parts follow, indented further.
std::string shape_text(const PlacedShape& s, const std::string& indent);

}  // namespace pgcd::geometry
