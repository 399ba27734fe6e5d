// Numeric evaluation of the model expressions that do not depend on the physical state: numbers, `pi`,
// parameters (a process's overrides applied), definitions and the scalar built-ins, in the IEEE double
// arithmetic of geometry/evaluator.cpp. The frontend uses it to reject ranges, initial values,
// dimensions and durations that are no finite numbers (docs/model-language.md §7) before any command
// reads them; everything that depends on the state is left to the geometry.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "pgcd/frontend/model_check.h"

namespace pgcd::frontend {

// A number, a truth value, or unknown with the reason. Formulas are three-valued: an equality is known
// only when it holds exactly (within ε it may hold, and ε is an option of the commands), and an atom
// over an undefined term (NaN) is unknown.
struct ConstValue {
  enum class Kind { Number, Bool, Unknown };
  Kind kind = Kind::Unknown;
  double number = 0;
  bool boolean = false;
  std::string reads;  // Unknown: what it reads that has no value ("the state variable 'x'"), or ""

  bool is_number() const { return kind == Kind::Number; }
};

class ConstantEvaluator {
 public:
  // Evaluates in `type` (null at the top level, where only `P.v` names components) with the parameter
  // values `params` (a type's own definitions or a process's param_values). `state` gives values to
  // some state variables of `type` (the initial state); every other state variable and input is
  // unknown. `info` resolves `P.v` (may be null).
  ConstantEvaluator(const ModelInfo* info, const ResolvedType* type, const std::map<std::string, const Expr*>* params,
                    const std::map<std::string, double>* state = nullptr);

  ConstValue eval(const Expr& e);

  // The value of parameter `name` (so that a parameter that reaches itself is found cyclic).
  ConstValue param(const std::string& name) { return this->name(name); }

  // Gives `name` a value (or an unknown one) that hides the type's member of that name, as a motion's
  // or a definition's parameter does.
  void bind(const std::string& name, ConstValue value) { macro_args_[name] = std::move(value); }

  // Parameters found to depend on themselves while evaluating.
  const std::set<std::string>& cyclic_params() const { return cyclic_; }

 private:
  ConstValue name(const std::string& text);
  ConstValue call(const Expr& e);
  ConstValue binary(const Expr& e);
  ConstValue expand(const MacroDecl& macro, const std::vector<ConstValue>& args);

  const ModelInfo* info_;
  const ResolvedType* type_;
  const std::map<std::string, const Expr*>* params_;
  const std::map<std::string, double>* state_;
  std::map<std::string, ConstValue> macro_args_;  // of the definition being evaluated
  std::set<std::string> params_in_progress_;
  // Parameters and definitions evaluated already (by name and argument values): a chain of
  // definitions that each use the next twice would otherwise take exponential time.
  std::map<std::string, ConstValue> cache_;
  std::set<std::string> cyclic_;
};

// The value of every parameter of `type` as the type defines it (its most derived definitions).
std::map<std::string, const Expr*> type_params(const ResolvedType& type);

}  // namespace pgcd::frontend
