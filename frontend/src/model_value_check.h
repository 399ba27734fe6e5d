// The checks of a model's numbers (docs/model-language.md §7 "Values"), run after the semantic checks
// succeeded: parameters and shape dimensions that are constant must be finite (radii, heights and
// distances also non-negative), ranges are finite expressions of constants and parameters, initial
// values are constants inside their ranges and satisfy the invariant where it can be decided, and a
// motion's duration is the constant 1 (durations are not supported yet). Each would otherwise make
// the geometry prove VCs about a model that contradicts itself, or ignore what the model says.
#pragma once

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"

namespace pgcd::frontend {

// Reports every problem; returns false if there was one.
bool check_model_values(const Model& model, const ModelInfo& info, Diagnostics& diags);

}  // namespace pgcd::frontend
