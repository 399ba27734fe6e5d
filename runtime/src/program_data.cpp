#include "program_data.h"

#include "pgcd/frontend/program_names.h"

#include <cmath>
#include <sstream>

namespace pgcd::runtime {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;

DataValue DataValue::of_number(double d) {
  DataValue v;
  v.number = d;
  return v;
}
DataValue DataValue::of_bool(bool b) {
  DataValue v;
  v.kind = Kind::Bool;
  v.boolean = b;
  v.number = b ? 1 : 0;
  return v;
}
DataValue DataValue::of_point(const Eigen::Vector3d& p) {
  DataValue v;
  v.kind = Kind::Point;
  v.xyz = p;
  return v;
}
DataValue DataValue::of_vector(const Eigen::Vector3d& d) {
  DataValue v;
  v.kind = Kind::Vector;
  v.xyz = d;
  return v;
}

namespace {
std::string number_text(double d) {
  std::ostringstream s;
  s.precision(10);
  s << d;
  return s.str();
}
}  // namespace

std::string to_text(const DataValue& v) {
  switch (v.kind) {
    case DataValue::Kind::Number: return number_text(v.number);
    case DataValue::Kind::Bool: return v.boolean ? "true" : "false";
    case DataValue::Kind::String: return v.text;
    case DataValue::Kind::Point:
    case DataValue::Kind::Vector:
      return std::string(v.kind == DataValue::Kind::Point ? "Pnt(" : "Vec(") + number_text(v.xyz.x()) + ", " +
             number_text(v.xyz.y()) + ", " + number_text(v.xyz.z()) + ")";
  }
  return "?";
}

ProgramData::ProgramData(const frontend::ModelInfo& info, const frontend::SourceFilePtr& file) : info_(info), file_(file) {}

void ProgramData::fail(const Expr& at, const std::string& message) const {
  throw DataError{frontend::Diagnostic{frontend::Severity::Error, file_, at.range.begin, message}};
}

double ProgramData::number(const DataValue& v, const Expr& at) const {
  if (v.kind == DataValue::Kind::Number || v.kind == DataValue::Kind::Bool) return v.number;
  fail(at, "expected a number, found " + to_text(v));
}

std::optional<std::string> ProgramData::physical_name(const std::string& name) const {
  const auto p = frontend::physical_name(info_, name);
  if (!p) return std::nullopt;
  return p->process + "." + p->var;
}

bool ProgramData::truth(const Expr& e, const Store& store, const geometry::StateValues& physical) const {
  if (e.kind == ExprKind::Binary && (e.binary_op == BinaryOp::And || e.binary_op == BinaryOp::Or)) {
    const bool left = truth(*e.args[0], store, physical);
    if (e.binary_op == BinaryOp::And ? !left : left) return left;
    return truth(*e.args[1], store, physical);
  }
  const DataValue v = evaluate(e, store, physical);
  if (v.kind == DataValue::Kind::Bool) return v.boolean;
  const double d = number(v, e);
  return std::isnan(d) || d != 0;
}

DataValue ProgramData::evaluate(const Expr& e, const Store& store, const geometry::StateValues& physical) const {
  switch (e.kind) {
    case ExprKind::Number: return DataValue::of_number(e.number);
    case ExprKind::Bool: return DataValue::of_bool(e.boolean);
    case ExprKind::String: {
      DataValue v;
      v.kind = DataValue::Kind::String;
      v.text = e.text;
      return v;
    }
    case ExprKind::Ident: {
      if (const auto it = store.find(e.text); it != store.end()) return it->second;
      if (const auto key = physical_name(e.text)) {
        // A connected input is its source state at every moment (SEMANTICS §1).
        std::string k = *key;
        const std::string process = k.substr(0, k.find('.'));
        if (const auto c = info_.connections.find({process, k.substr(k.find('.') + 1)}); c != info_.connections.end())
          k = c->second.first + "." + c->second.second;
        const auto it = physical.find(k);
        return DataValue::of_number(it == physical.end() ? 0.0 : it->second);
      }
      fail(e, "'" + e.text + "' has no value here (it is never assigned before this read)");
    }
    case ExprKind::Field: {
      const DataValue object = evaluate(*e.args[0], store, physical);
      if (object.kind != DataValue::Kind::Point && object.kind != DataValue::Kind::Vector)
        fail(e, "'." + e.text + "' of " + to_text(object) + ", which is no point or vector");
      if (e.text == "x") return DataValue::of_number(object.xyz.x());
      if (e.text == "y") return DataValue::of_number(object.xyz.y());
      if (e.text == "z") return DataValue::of_number(object.xyz.z());
      fail(e, "a point has no field '" + e.text + "' (x, y or z)");
    }
    case ExprKind::Unary: {
      if (e.unary_op == frontend::UnaryOp::Not) return DataValue::of_bool(!truth(*e.args[0], store, physical));
      const DataValue v = evaluate(*e.args[0], store, physical);
      if (v.kind == DataValue::Kind::Vector) return DataValue::of_vector(-v.xyz);
      return DataValue::of_number(-number(v, *e.args[0]));
    }
    case ExprKind::Binary: {
      if (e.binary_op == BinaryOp::And || e.binary_op == BinaryOp::Or) return DataValue::of_bool(truth(e, store, physical));
      const DataValue l = evaluate(*e.args[0], store, physical);
      const DataValue r = evaluate(*e.args[1], store, physical);
      using K = DataValue::Kind;
      const bool lpv = l.kind == K::Point || l.kind == K::Vector;
      const bool rpv = r.kind == K::Point || r.kind == K::Vector;
      if (lpv || rpv) {
        // Points and vectors as the checker computes them (value.cpp): sums and differences, scaling.
        const K kind = l.kind == K::Point || r.kind == K::Point ? K::Point : K::Vector;
        auto made = [&](const Eigen::Vector3d& c) { return kind == K::Point ? DataValue::of_point(c) : DataValue::of_vector(c); };
        if (lpv && rpv && e.binary_op == BinaryOp::Add) return made(l.xyz + r.xyz);
        if (lpv && rpv && e.binary_op == BinaryOp::Sub) {
          if (l.kind == K::Point && r.kind == K::Point) return DataValue::of_vector(l.xyz - r.xyz);
          return made(l.xyz - r.xyz);
        }
        if (e.binary_op == BinaryOp::Mul && lpv && !rpv) return made(l.xyz * number(r, *e.args[1]));
        if (e.binary_op == BinaryOp::Mul && rpv && !lpv) return made(r.xyz * number(l, *e.args[0]));
        if (e.binary_op == BinaryOp::Div && lpv && !rpv) return made(l.xyz / number(r, *e.args[1]));
        if ((e.binary_op == BinaryOp::Eq || e.binary_op == BinaryOp::Ne) && lpv && rpv) {
          const bool same = l.xyz == r.xyz;
          return DataValue::of_bool(e.binary_op == BinaryOp::Eq ? same : !same);
        }
        fail(e, std::string("cannot apply '") + frontend::spelling(e.binary_op) + "' to " + to_text(l) + " and " + to_text(r));
      }
      const double a = number(l, *e.args[0]);
      const double b = number(r, *e.args[1]);
      switch (e.binary_op) {
        case BinaryOp::Add: return DataValue::of_number(a + b);
        case BinaryOp::Sub: return DataValue::of_number(a - b);
        case BinaryOp::Mul: return DataValue::of_number(a * b);
        // IEEE arithmetic (SEMANTICS §3 "Data"), as the checker computes tracked values: x / 0 is an
        // infinity, not an error, and `%` takes the divisor's sign.
        case BinaryOp::Div: return DataValue::of_number(a / b);
        case BinaryOp::Mod: {
          double m = std::fmod(a, b);
          if (m != 0.0 && ((m < 0.0) != (b < 0.0))) m += b;
          return DataValue::of_number(m);
        }
        case BinaryOp::Pow: return DataValue::of_number(std::pow(a, b));
        case BinaryOp::Lt: return DataValue::of_bool(a < b);
        case BinaryOp::Le: return DataValue::of_bool(a <= b);
        case BinaryOp::Gt: return DataValue::of_bool(a > b);
        case BinaryOp::Ge: return DataValue::of_bool(a >= b);
        case BinaryOp::Eq: return DataValue::of_bool(a == b);
        case BinaryOp::Ne: return DataValue::of_bool(a != b);
        case BinaryOp::And:
        case BinaryOp::Or: break;
      }
      fail(e, "unknown operator");
    }
    case ExprKind::Call: {
      const std::string& f = e.text;
      if (f == "Pnt" || f == "Vec") {
        if (e.args.size() != 3) fail(e, f + " takes three coordinates");
        Eigen::Vector3d c;
        for (int i = 0; i < 3; ++i) c[i] = number(evaluate(*e.args[static_cast<std::size_t>(i)], store, physical), *e.args[static_cast<std::size_t>(i)]);
        return f == "Pnt" ? DataValue::of_point(c) : DataValue::of_vector(c);
      }
      std::vector<double> xs;
      for (const frontend::ExprPtr& a : e.args) xs.push_back(number(evaluate(*a, store, physical), *a));
      if (xs.size() == 1) {
        if (f == "sin") return DataValue::of_number(std::sin(xs[0]));
        if (f == "cos") return DataValue::of_number(std::cos(xs[0]));
        if (f == "tan") return DataValue::of_number(std::tan(xs[0]));
        if (f == "abs") return DataValue::of_number(std::fabs(xs[0]));
        if (f == "sqrt") return DataValue::of_number(std::sqrt(xs[0]));
      }
      if (xs.size() == 2 && f == "atan2") return DataValue::of_number(std::atan2(xs[0], xs[1]));
      fail(e, "pgcd-run cannot compute '" + f + "' with " + std::to_string(xs.size()) + " argument(s)");
    }
  }
  fail(e, "unknown expression");
}

void ProgramData::assign(const Expr& target, DataValue value, Store& store) const {
  if (target.kind == ExprKind::Ident) {
    store[target.text] = std::move(value);
    return;
  }
  if (target.kind == ExprKind::Field && target.args[0]->kind == ExprKind::Ident) {
    const auto it = store.find(target.args[0]->text);
    if (it == store.end() || (it->second.kind != DataValue::Kind::Point && it->second.kind != DataValue::Kind::Vector))
      fail(target, "'" + target.args[0]->text + "' is no point or vector here");
    const int axis = target.text == "x" ? 0 : target.text == "y" ? 1 : target.text == "z" ? 2 : -1;
    if (axis < 0) fail(target, "a point has no field '" + target.text + "' (x, y or z)");
    it->second.xyz[axis] = number(value, target);
    return;
  }
  fail(target, "cannot assign to this expression");
}

}  // namespace pgcd::runtime
