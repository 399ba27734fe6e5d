// A physical state of a whole model: one number per state variable and input, keyed "Process.var".
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "pgcd/frontend/model_check.h"

namespace pgcd::geometry {

using StateValues = std::map<std::string, double>;

// The model's initial state: each `initial` value, evaluated (they may use parameters); variables
// left out and inputs are 0. Returns nullopt and sets `error` if a value cannot be evaluated: a
// diagnostic at the value ("initial value of P.v: MESSAGE"), or the same on one line,
// "FILE:LINE:COL: initial value of P.v: MESSAGE" (frontend::located_message).
std::optional<StateValues> initial_state(const frontend::ModelInfo& info, frontend::Diagnostic* error);
std::optional<StateValues> initial_state(const frontend::ModelInfo& info, std::string* error);

// Applies one `Process.var=value` assignment (as given on the command line) to `state`. Returns false
// and sets `error` when the text is malformed or names no state variable or input of the model.
bool apply_assignment(const frontend::ModelInfo& info, std::string_view text, StateValues& state, std::string* error);

}  // namespace pgcd::geometry
