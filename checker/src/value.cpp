#include "value.h"

#include <cmath>
#include <limits>

#include "pgcd/frontend/printer.h"

namespace pgcd::checker {

using frontend::BinaryOp;
using frontend::ExprKind;
using frontend::UnaryOp;

Value Value::number(double d) {
  Value r;
  r.kind = Kind::Number;
  // One NaN bit pattern, so that equal states encode to equal bytes.
  r.v[0] = std::isnan(d) ? std::numeric_limits<double>::quiet_NaN() : d;
  return r;
}

Value Value::from_bool(bool b) {
  Value r;
  r.kind = Kind::Bool;
  r.boolean = b;
  return r;
}

Value Value::point(std::array<std::optional<double>, 3> c) {
  Value r;
  r.kind = Kind::Point;
  for (int i = 0; i < 3; ++i) {
    if (c[i]) {
      r.known |= static_cast<std::uint8_t>(1u << i);
      r.v[i] = std::isnan(*c[i]) ? std::numeric_limits<double>::quiet_NaN() : *c[i];
    }
  }
  return r;
}

Truth truth_of(const Value& v) {
  switch (v.kind) {
    case Value::Kind::Number: return v.v[0] != 0.0 ? Truth::True : Truth::False;
    case Value::Kind::Bool: return v.boolean ? Truth::True : Truth::False;
    default: return Truth::Unknown;
  }
}

void flatten_args(const Value& v, std::vector<std::optional<double>>& out) {
  switch (v.kind) {
    // NaN is reported as unknown: it is no JSON number, and it would break the ordering of
    // combinations.
    case Value::Kind::Number:
      if (std::isnan(v.v[0])) out.emplace_back(std::nullopt);
      else out.emplace_back(v.v[0]);
      break;
    case Value::Kind::Bool: out.emplace_back(v.boolean ? 1.0 : 0.0); break;
    case Value::Kind::Point:
      for (int i = 0; i < 3; ++i) {
        if ((v.known & (1u << i)) && !std::isnan(v.v[i])) out.emplace_back(v.v[i]);
        else out.emplace_back(std::nullopt);
      }
      break;
    case Value::Kind::Unknown: out.emplace_back(std::nullopt); break;
  }
}

std::string to_text(const Value& v) {
  switch (v.kind) {
    case Value::Kind::Number: return frontend::format_number(v.v[0]);
    case Value::Kind::Bool: return v.boolean ? "true" : "false";
    case Value::Kind::Point: {
      std::string s = v.in_sender_frame() ? (v.after_round ? "earlier shifted Pnt(" : "shifted Pnt(") : "Pnt(";
      for (int i = 0; i < 3; ++i) {
        if (i) s += ", ";
        s += (v.known & (1u << i)) ? frontend::format_number(v.v[i]) : "?";
      }
      return s + ")";
    }
    case Value::Kind::Unknown: break;
  }
  return "?";
}

bool is_bool_literal(const frontend::Expr& e) { return e.kind == ExprKind::Bool; }

namespace {

bool is_num(const Value& v) { return v.kind == Value::Kind::Number; }
bool is_pnt(const Value& v) { return v.kind == Value::Kind::Point; }

// A boolean that meets a number is 1 or 0, as in the original's Python (SEMANTICS §3): `b == 1`,
// `b + 1`, `-b`, `abs(b)`. Only `&&`, `||` and `!` read it as a truth value.
Value as_number(const Value& v) {
  return v.kind == Value::Kind::Bool ? Value::number(v.boolean ? 1.0 : 0.0) : v;
}

template <class F>
Value pointwise(const Value& a, const Value& b, F f) {
  std::array<std::optional<double>, 3> c;
  for (int i = 0; i < 3; ++i) {
    const bool ka = is_pnt(a) ? (a.known & (1u << i)) != 0 : true;
    const bool kb = is_pnt(b) ? (b.known & (1u << i)) != 0 : true;
    if (ka && kb) c[i] = f(is_pnt(a) ? a.v[i] : a.v[0], is_pnt(b) ? b.v[i] : b.v[0]);
  }
  return Value::point(c);
}

double floored_mod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0 && ((r < 0.0) != (b < 0.0))) r += b;
  return r;
}

Value eval_binary(BinaryOp op, const Value& a_in, const Value& b_in) {
  // Coordinates in another process's frame are not comparable with this process's (value.h).
  if (a_in.in_sender_frame() || b_in.in_sender_frame()) return Value::unknown();
  const bool logical = op == BinaryOp::And || op == BinaryOp::Or;
  const Value a = logical ? a_in : as_number(a_in);
  const Value b = logical ? b_in : as_number(b_in);
  switch (op) {
    case BinaryOp::And: {
      const Truth ta = truth_of(a), tb = truth_of(b);
      if (ta == Truth::False || tb == Truth::False) return Value::from_bool(false);
      if (ta == Truth::True && tb == Truth::True) return Value::from_bool(true);
      return Value::unknown();
    }
    case BinaryOp::Or: {
      const Truth ta = truth_of(a), tb = truth_of(b);
      if (ta == Truth::True || tb == Truth::True) return Value::from_bool(true);
      if (ta == Truth::False && tb == Truth::False) return Value::from_bool(false);
      return Value::unknown();
    }
    case BinaryOp::Eq:
    case BinaryOp::Ne: {
      bool eq;
      if (is_num(a) && is_num(b)) {
        eq = a.v[0] == b.v[0];  // booleans too, as 1 and 0
      } else if (is_pnt(a) && is_pnt(b) && a.known == 7 && b.known == 7) {
        eq = a.v == b.v;
      } else {
        return Value::unknown();
      }
      return Value::from_bool(op == BinaryOp::Eq ? eq : !eq);
    }
    default: break;
  }
  if (is_num(a) && is_num(b)) {
    const double x = a.v[0], y = b.v[0];
    switch (op) {
      case BinaryOp::Add: return Value::number(x + y);
      case BinaryOp::Sub: return Value::number(x - y);
      case BinaryOp::Mul: return Value::number(x * y);
      case BinaryOp::Div: return Value::number(x / y);
      case BinaryOp::Mod: return Value::number(floored_mod(x, y));
      case BinaryOp::Pow: return Value::number(std::pow(x, y));
      case BinaryOp::Lt: return Value::from_bool(x < y);
      case BinaryOp::Le: return Value::from_bool(x <= y);
      case BinaryOp::Gt: return Value::from_bool(x > y);
      case BinaryOp::Ge: return Value::from_bool(x >= y);
      default: return Value::unknown();
    }
  }
  // Vector arithmetic on points: enough for Pnt(...) + Pnt(...) and scaling by a number.
  if (is_pnt(a) && is_pnt(b) && (op == BinaryOp::Add || op == BinaryOp::Sub)) {
    return op == BinaryOp::Add ? pointwise(a, b, [](double x, double y) { return x + y; })
                               : pointwise(a, b, [](double x, double y) { return x - y; });
  }
  if (op == BinaryOp::Mul && ((is_pnt(a) && is_num(b)) || (is_num(a) && is_pnt(b)))) {
    return pointwise(a, b, [](double x, double y) { return x * y; });
  }
  if (op == BinaryOp::Div && is_pnt(a) && is_num(b)) {
    return pointwise(a, b, [](double x, double y) { return x / y; });
  }
  return Value::unknown();
}

Value eval_call(CExpr::Fn fn, const std::vector<Value>& args_in) {
  std::vector<Value> args;
  args.reserve(args_in.size());
  for (const Value& a : args_in) {
    if (a.in_sender_frame()) return Value::unknown();
    args.push_back(as_number(a));
  }
  auto num1 = [&](double (*f)(double)) {
    if (args.size() == 1 && is_num(args[0])) return Value::number(f(args[0].v[0]));
    return Value::unknown();
  };
  switch (fn) {
    case CExpr::Fn::Sin: return num1([](double x) { return std::sin(x); });
    case CExpr::Fn::Cos: return num1([](double x) { return std::cos(x); });
    case CExpr::Fn::Tan: return num1([](double x) { return std::tan(x); });
    case CExpr::Fn::Abs: return num1([](double x) { return std::fabs(x); });
    case CExpr::Fn::Sqrt: return num1([](double x) { return std::sqrt(x); });
    case CExpr::Fn::Atan2:
      if (args.size() == 2 && is_num(args[0]) && is_num(args[1]))
        return Value::number(std::atan2(args[0].v[0], args[1].v[0]));
      return Value::unknown();
    case CExpr::Fn::Pnt: {
      if (args.size() != 3) return Value::unknown();
      std::array<std::optional<double>, 3> c;
      for (int i = 0; i < 3; ++i)
        if (is_num(args[i])) c[i] = args[i].v[0];
      return Value::point(c);
    }
    case CExpr::Fn::Other: break;
  }
  return Value::unknown();
}

CExpr::Fn fn_of(const std::string& name) {
  if (name == "sin") return CExpr::Fn::Sin;
  if (name == "cos") return CExpr::Fn::Cos;
  if (name == "tan") return CExpr::Fn::Tan;
  if (name == "atan2") return CExpr::Fn::Atan2;
  if (name == "abs") return CExpr::Fn::Abs;
  if (name == "sqrt") return CExpr::Fn::Sqrt;
  // Points and vectors are the same value until the model language gives frames (SEMANTICS §3
  // shifts them differently between frames; with a single frame both pass unchanged).
  if (name == "Pnt" || name == "Vec") return CExpr::Fn::Pnt;
  return CExpr::Fn::Other;
}

}  // namespace

CExpr compile_expr(const frontend::Expr& e, const std::function<int(const std::string&)>& slot_of) {
  CExpr c;
  switch (e.kind) {
    case ExprKind::Number: c.value = Value::number(e.number); return c;
    case ExprKind::Bool: c.value = Value::from_bool(e.boolean); return c;
    case ExprKind::String: c.value = Value::unknown(); return c;  // strings only matter to print
    case ExprKind::Ident: {
      const int s = slot_of(e.text);
      if (s >= 0) {
        c.op = CExpr::Op::Slot;
        c.slot = s;
      }
      return c;  // untracked: constant Unknown
    }
    case ExprKind::Unary: c.op = CExpr::Op::Unary; c.unary = e.unary_op; break;
    case ExprKind::Binary: c.op = CExpr::Op::Binary; c.binary = e.binary_op; break;
    case ExprKind::Call: c.op = CExpr::Op::Call; c.fn = fn_of(e.text); break;
    case ExprKind::Field:
      c.op = CExpr::Op::Field;
      c.field = e.text == "x" ? 0 : e.text == "y" ? 1 : e.text == "z" ? 2 : -1;
      break;
  }
  bool all_const = true;
  for (const auto& a : e.args) {
    c.args.push_back(compile_expr(*a, slot_of));
    all_const = all_const && c.args.back().op == CExpr::Op::Const;
  }
  if (all_const) {
    // Fold constants once, so that evaluation in the explorer only touches variables.
    CExpr folded;
    folded.value = eval(c, nullptr);
    return folded;
  }
  return c;
}

Value eval(const CExpr& e, const Value* slots) {
  switch (e.op) {
    case CExpr::Op::Const: return e.value;
    case CExpr::Op::Slot: return slots[e.slot];
    case CExpr::Op::Unary: {
      if (e.args.size() != 1) return Value::unknown();
      const Value a = eval(e.args[0], slots);
      if (a.in_sender_frame()) return Value::unknown();
      if (e.unary == UnaryOp::Not) {
        const Truth t = truth_of(a);
        return t == Truth::Unknown ? Value::unknown() : Value::from_bool(t == Truth::False);
      }
      if (a.kind == Value::Kind::Bool) return Value::number(a.boolean ? -1.0 : 0.0);
      if (is_num(a)) return Value::number(-a.v[0]);
      if (is_pnt(a)) return pointwise(a, Value::number(-1.0), [](double x, double y) { return x * y; });
      return Value::unknown();
    }
    case CExpr::Op::Binary: {
      if (e.args.size() != 2) return Value::unknown();
      return eval_binary(e.binary, eval(e.args[0], slots), eval(e.args[1], slots));
    }
    case CExpr::Op::Call: {
      std::vector<Value> args;
      args.reserve(e.args.size());
      for (const auto& a : e.args) args.push_back(eval(a, slots));
      return eval_call(e.fn, args);
    }
    case CExpr::Op::Field: {
      if (e.args.size() != 1 || e.field < 0) return Value::unknown();
      const Value a = eval(e.args[0], slots);
      if (is_pnt(a) && !a.in_sender_frame() && (a.known & (1u << e.field))) return Value::number(a.v[e.field]);
      return Value::unknown();
    }
  }
  return Value::unknown();
}

}  // namespace pgcd::checker
