#include "pgcd/geometry/model_state.h"

#include <charconv>

#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {

std::optional<StateValues> initial_state(const frontend::ModelInfo& info, std::string* error) {
  frontend::Diagnostic why;
  auto state = initial_state(info, &why);
  if (!state && error) *error = frontend::located_message(why);
  return state;
}

std::optional<StateValues> initial_state(const frontend::ModelInfo& info, frontend::Diagnostic* error) {
  StateValues state;
  for (const frontend::ResolvedProcess& p : info.processes) {
    for (const frontend::StateDecl* s : p.type->states) state[p.decl->name.text + "." + s->name.text] = 0.0;
    for (const frontend::Name* i : p.type->inputs) state[p.decl->name.text + "." + i->text] = 0.0;
  }
  // Initial values may use parameters only (the checker allows state names too; they read 0 here).
  ModelEvaluator evaluator(info, state);
  for (const frontend::ResolvedProcess& p : info.processes) {
    if (!p.initial) continue;
    for (const frontend::Assignment& a : p.initial->values) {
      frontend::Diagnostic why;
      const std::optional<Value> v = evaluator.evaluate(*a.value, p.decl->name.text, &why);
      const double* d = v ? std::get_if<double>(&*v) : nullptr;
      if (!d) {
        // A value that evaluates to no scalar has no error of the evaluator's: it is at the value itself.
        if (v) why = frontend::error_at(info, *a.value, "expected a scalar");
        why.message = "initial value of " + p.decl->name.text + "." + a.var.text + ": " + why.message;
        if (error) *error = std::move(why);
        return std::nullopt;
      }
      state[p.decl->name.text + "." + a.var.text] = *d;
    }
  }
  return state;
}

bool apply_assignment(const frontend::ModelInfo& info, std::string_view text, StateValues& state, std::string* error) {
  const std::size_t eq = text.find('=');
  const std::size_t dot = text.find('.');
  if (eq == std::string_view::npos || dot == std::string_view::npos || dot > eq) {
    if (error) *error = "expected PROCESS.VARIABLE=VALUE, got '" + std::string(text) + "'";
    return false;
  }
  const std::string process(text.substr(0, dot));
  const std::string var(text.substr(dot + 1, eq - dot - 1));
  const std::string_view number = text.substr(eq + 1);
  const frontend::ResolvedProcess* p = info.process(process);
  if (!p) {
    if (error) *error = "unknown process '" + process + "'";
    return false;
  }
  if (!p->type->state(var) && !p->type->has_input(var)) {
    if (error) *error = "'" + var + "' is not a state variable or input of '" + process + "'";
    return false;
  }
  double value = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (ec != std::errc() || end != number.data() + number.size() || number.empty()) {
    if (error) *error = std::string("'").append(number).append("' is not a number");
    return false;
  }
  state[process + "." + var] = value;
  return true;
}

}  // namespace pgcd::geometry
