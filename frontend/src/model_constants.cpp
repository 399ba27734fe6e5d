#include "model_constants.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/printer.h"

namespace pgcd::frontend {

namespace {

ConstValue number(double v) {
  ConstValue c;
  c.kind = ConstValue::Kind::Number;
  c.number = v;
  return c;
}

ConstValue truth(bool b) {
  ConstValue c;
  c.kind = ConstValue::Kind::Bool;
  c.boolean = b;
  return c;
}

ConstValue unknown(std::string reads = {}) {
  ConstValue c;
  c.reads = std::move(reads);
  return c;
}

// The first reason of two unknowns, so that a diagnostic can name what was read.
ConstValue first_unknown(const ConstValue& a, const ConstValue& b) {
  if (a.kind == ConstValue::Kind::Unknown && !a.reads.empty()) return a;
  if (b.kind == ConstValue::Kind::Unknown && !b.reads.empty()) return b;
  return a.kind == ConstValue::Kind::Unknown ? a : b;
}

}  // namespace

std::map<std::string, const Expr*> type_params(const ResolvedType& type) {
  std::map<std::string, const Expr*> out;
  for (const auto& [name, decl] : type.params) out[name] = decl->value.get();
  return out;
}

ConstantEvaluator::ConstantEvaluator(const ModelInfo* info, const ResolvedType* type,
                                     const std::map<std::string, const Expr*>* params,
                                     const std::map<std::string, double>* state)
    : info_(info), type_(type), params_(params), state_(state) {}

ConstValue ConstantEvaluator::eval(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Number: return number(e.number);
    case ExprKind::Bool: return truth(e.boolean);
    case ExprKind::String: return unknown();
    case ExprKind::Ident: return name(e.text);
    case ExprKind::Field: {
      // `P.v` at the top level: evaluated in P with P's parameters; P's state is unknown here.
      const Expr& object = *e.args[0];
      const ResolvedProcess* p = info_ && object.kind == ExprKind::Ident ? info_->process(object.text) : nullptr;
      if (!p) return unknown();
      if (p->type->state(e.text) || p->type->has_input(e.text)) {
        return unknown(std::string(p->type->state(e.text) ? "the state variable '" : "the input '") + object.text +
                       "." + e.text + "'");
      }
      ConstantEvaluator inner(info_, p->type, &p->param_values);
      return inner.name(e.text);
    }
    case ExprKind::Unary: {
      const ConstValue v = eval(*e.args[0]);
      if (e.unary_op == UnaryOp::Not) return v.kind == ConstValue::Kind::Bool ? truth(!v.boolean) : v;
      return v.is_number() ? number(-v.number) : v;
    }
    case ExprKind::Binary: return binary(e);
    case ExprKind::Call: return call(e);
  }
  return unknown();
}

ConstValue ConstantEvaluator::name(const std::string& text) {
  if (const auto it = macro_args_.find(text); it != macro_args_.end()) return it->second;
  if (type_) {
    if (type_->state(text)) {
      if (state_) {
        if (const auto it = state_->find(text); it != state_->end()) return number(it->second);
      }
      return unknown("the state variable '" + text + "'");
    }
    if (type_->has_input(text)) return unknown("the input '" + text + "'");
    if (params_) {
      if (const auto it = params_->find(text); it != params_->end()) {
        const std::string key = "param " + text;
        if (const auto c = cache_.find(key); c != cache_.end()) return c->second;
        if (!params_in_progress_.insert(text).second) {
          cyclic_.insert(text);
          return unknown();
        }
        // A parameter's value is evaluated in the type, without the macro arguments of the caller.
        std::map<std::string, ConstValue> saved;
        saved.swap(macro_args_);
        const ConstValue v = eval(*it->second);
        saved.swap(macro_args_);
        params_in_progress_.erase(text);
        cache_[key] = v;
        return v;
      }
    }
    if (const auto it = type_->macros.find(text); it != type_->macros.end() && it->second->params.empty()) {
      return expand(*it->second, {});
    }
    if (type_->frame_by_name.count(text)) return unknown();
  }
  if (text == kPi) return number(std::numbers::pi);
  return unknown();  // a motion or macro parameter without a value, a frame
}

// A definition's body with its parameters bound to `args` (and nothing of the caller's bindings).
ConstValue ConstantEvaluator::expand(const MacroDecl& macro, const std::vector<ConstValue>& args) {
  std::string key = "def " + macro.name.text;
  std::map<std::string, ConstValue> bound;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const ConstValue& a = args[i];
    key += a.kind == ConstValue::Kind::Number ? " n" + format_number(a.number)
           : a.kind == ConstValue::Kind::Bool ? std::string(a.boolean ? " true" : " false")
                                              : " ?" + a.reads;
    bound[macro.params[i].text] = a;
  }
  if (const auto c = cache_.find(key); c != cache_.end()) return c->second;
  bound.swap(macro_args_);
  const ConstValue v = eval(*macro.body);
  bound.swap(macro_args_);
  cache_[key] = v;
  return v;
}

ConstValue ConstantEvaluator::call(const Expr& e) {
  if (type_) {
    if (const auto it = type_->macros.find(e.text); it != type_->macros.end()) {
      const MacroDecl& macro = *it->second;
      if (macro.params.size() != e.args.size()) return unknown();
      std::vector<ConstValue> args;
      for (const ExprPtr& a : e.args) args.push_back(eval(*a));
      return expand(macro, args);
    }
  }
  // start(v) is v at the start of the motion; outside motions (where this evaluator is used) it is v.
  if (e.text == "start" && e.args.size() == 1) return eval(*e.args[0]);
  static const std::set<std::string, std::less<>> kScalar = {"sin", "cos", "tan", "abs", "sqrt", "atan2", "min", "max"};
  if (!kScalar.count(e.text) || e.args.empty()) return unknown();  // shapes, points, frames: geometry
  std::vector<double> v;
  for (const ExprPtr& a : e.args) {
    const ConstValue c = eval(*a);
    if (!c.is_number()) return c.kind == ConstValue::Kind::Unknown ? c : unknown();
    v.push_back(c.number);
  }
  const std::string& f = e.text;
  if (f == "sin") return number(std::sin(v[0]));
  if (f == "cos") return number(std::cos(v[0]));
  if (f == "tan") return number(std::tan(v[0]));
  if (f == "abs") return number(std::fabs(v[0]));
  if (f == "sqrt") return number(std::sqrt(v[0]));
  if (f == "atan2") return v.size() == 2 ? number(std::atan2(v[0], v[1])) : unknown();
  double r = v[0];
  // NaN propagates (std::min would drop it depending on the order of the arguments).
  for (double x : v) r = std::isnan(x) || std::isnan(r) ? std::nan("") : f == "min" ? std::min(r, x) : std::max(r, x);
  return number(r);
}

ConstValue ConstantEvaluator::binary(const Expr& e) {
  const ConstValue l = eval(*e.args[0]);
  const BinaryOp op = e.binary_op;
  if (op == BinaryOp::And || op == BinaryOp::Or) {
    // Three-valued: false && _ is false and true || _ is true, whatever the other side is.
    const bool absorbing = op == BinaryOp::Or;
    if (l.kind == ConstValue::Kind::Bool && l.boolean == absorbing) return l;
    const ConstValue r = eval(*e.args[1]);
    if (r.kind == ConstValue::Kind::Bool && r.boolean == absorbing) return r;
    if (l.kind == ConstValue::Kind::Bool && r.kind == ConstValue::Kind::Bool) return truth(!absorbing);
    return first_unknown(l, r);
  }
  const ConstValue r = eval(*e.args[1]);
  if (!l.is_number() || !r.is_number()) return first_unknown(l, r);
  const double a = l.number, b = r.number;
  const bool undefined = std::isnan(a) || std::isnan(b);
  switch (op) {
    case BinaryOp::Add: return number(a + b);
    case BinaryOp::Sub: return number(a - b);
    case BinaryOp::Mul: return number(a * b);
    case BinaryOp::Div: return number(a / b);
    case BinaryOp::Mod: return number(std::fmod(a, b));
    case BinaryOp::Pow: return number(std::pow(a, b));
    case BinaryOp::Lt: return undefined ? unknown() : truth(a < b);
    case BinaryOp::Le: return undefined ? unknown() : truth(a <= b);
    case BinaryOp::Gt: return undefined ? unknown() : truth(a > b);
    case BinaryOp::Ge: return undefined ? unknown() : truth(a >= b);
    case BinaryOp::Eq: return undefined || a != b ? unknown() : truth(true);
    case BinaryOp::Ne: return undefined || a != b ? unknown() : truth(false);
    case BinaryOp::And:
    case BinaryOp::Or: break;
  }
  return unknown();
}

}  // namespace pgcd::frontend
