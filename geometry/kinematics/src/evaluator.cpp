#include "pgcd/geometry/evaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "pgcd/geometry/shape_membership.h"

namespace pgcd::geometry {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;
using frontend::ModelInfo;
using frontend::ResolvedProcess;
using frontend::ShapeKind;
using frontend::TransformKind;
using frontend::UnaryOp;

struct ModelEvaluator::Context {
  const ResolvedProcess* process = nullptr;               // null at the top level
  const std::map<std::string, Value>* bindings = nullptr; // motion parameters
  std::map<std::string, double> macro_args;
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d default_frame = Eigen::Isometry3d::Identity();  // of point(x, y, z)
};

namespace {

constexpr int kMaxDepth = 400;

// An error at expression `e` of the model: its file and position (frontend::error_at).
[[noreturn]] void fail(const ModelInfo& info, const Expr& e, const std::string& message) {
  throw EvaluationError{frontend::error_at(info, e, message)};
}

// An error about a name the caller gave (a process or frame the model does not have): it is at no place
// of a model file, so the diagnostic has no file and no position.
[[noreturn]] void fail_unplaced(const std::string& message) {
  throw EvaluationError{frontend::Diagnostic{frontend::Severity::Error, nullptr, {}, message}};
}

// Counts one level of nested evaluation (frames, parameters, definitions); restores it on every exit,
// including an EvaluationError, so that one failed evaluation does not poison the next.
class DepthGuard {
 public:
  DepthGuard(const ModelInfo& info, int& depth, const Expr& where) : depth_(depth) {
    if (++depth_ > kMaxDepth) {
      --depth_;
      fail(info, where, "definitions nested too deeply");
    }
  }
  ~DepthGuard() { --depth_; }
  DepthGuard(const DepthGuard&) = delete;
  DepthGuard& operator=(const DepthGuard&) = delete;

 private:
  int& depth_;
};

double as_scalar(const ModelInfo& info, const Value& v, const Expr& e) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  fail(info, e, "expected a scalar");
}
bool as_bool(const ModelInfo& info, const Value& v, const Expr& e) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  fail(info, e, "expected a formula");
}
Eigen::Vector3d as_point(const ModelInfo& info, const Value& v, const Expr& e) {
  if (const PointValue* p = std::get_if<PointValue>(&v)) return p->p;
  fail(info, e, "expected a point");
}
Eigen::Vector3d as_vector(const ModelInfo& info, const Value& v, const Expr& e) {
  if (const VectorValue* p = std::get_if<VectorValue>(&v)) return p->v;
  fail(info, e, "expected a vector");
}
Eigen::Isometry3d as_frame(const ModelInfo& info, const Value& v, const Expr& e) {
  if (const Eigen::Isometry3d* f = std::get_if<Eigen::Isometry3d>(&v)) return *f;
  fail(info, e, "expected a frame");
}

Eigen::Isometry3d rotation(int axis, double angle) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
  return t;
}

}  // namespace

ModelEvaluator::ModelEvaluator(const frontend::ModelInfo& info, StateValues state)
    : info_(info), state_(std::move(state)) {}

std::optional<Eigen::Isometry3d> ModelEvaluator::frame(const std::string& process, const std::string& frame,
                                                       frontend::Diagnostic* error) {
  try {
    if (!info_.process(process)) fail_unplaced("unknown process '" + process + "'");
    return frame == frontend::kRootFrame ? process_root(process) : process_frame(process, frame);
  } catch (const EvaluationError& e) {
    if (error) *error = e.diagnostic;
    return std::nullopt;
  }
}

std::optional<Eigen::Isometry3d> ModelEvaluator::world_mount(const std::string& mount, frontend::Diagnostic* error) {
  try {
    const auto it = info_.world_mounts.find(mount);
    if (it == info_.world_mounts.end()) fail_unplaced("the world has no mount '" + mount + "'");
    return as_frame(info_, eval(*it->second->value, Context{}), *it->second->value);
  } catch (const EvaluationError& e) {
    if (error) *error = e.diagnostic;
    return std::nullopt;
  }
}

std::optional<Value> ModelEvaluator::evaluate(const Expr& expr, const std::string& process, frontend::Diagnostic* error,
                                              const std::map<std::string, Value>& bindings,
                                              const Eigen::Isometry3d& root_pose) {
  try {
    Context ctx;
    ctx.bindings = &bindings;
    if (!process.empty()) {
      ctx.process = info_.process(process);
      if (!ctx.process) fail_unplaced("unknown process '" + process + "'");
      ctx.root = ctx.default_frame = process_root(process);
    } else {
      ctx.root = ctx.default_frame = root_pose;
    }
    return eval(expr, ctx);
  } catch (const EvaluationError& e) {
    if (error) *error = e.diagnostic;
    return std::nullopt;
  }
}

Eigen::Isometry3d ModelEvaluator::process_root(const std::string& process) {
  const ResolvedProcess* p = info_.process(process);
  if (!p) fail_unplaced("unknown process '" + process + "'");
  if (p->parent.empty()) {
    if (p->mount.empty()) return Eigen::Isometry3d::Identity();
    frontend::Diagnostic error;
    const auto mount = world_mount(p->mount, &error);
    if (!mount) throw EvaluationError{error};
    return *mount;
  }
  return process_frame(p->parent, p->mount);
}

Eigen::Isometry3d ModelEvaluator::process_frame(const std::string& process, const std::string& frame) {
  if (frame == frontend::kRootFrame) return process_root(process);
  const std::string key = process + "." + frame;
  if (const auto it = frame_cache_.find(key); it != frame_cache_.end()) return it->second;
  const ResolvedProcess* p = info_.process(process);
  if (!p) fail_unplaced("unknown process '" + process + "'");
  const auto f = p->type->frame_by_name.find(frame);
  if (f == p->type->frame_by_name.end()) fail_unplaced("'" + process + "' has no frame '" + frame + "'");
  const DepthGuard guard(info_, depth_, *f->second->value);
  Context ctx;
  ctx.process = p;
  ctx.root = ctx.default_frame = process_root(process);
  const Eigen::Isometry3d pose = as_frame(info_, eval(*f->second->value, ctx), *f->second->value);
  frame_cache_[key] = pose;
  return pose;
}

double ModelEvaluator::param(const std::string& process, const std::string& name) {
  const ResolvedProcess* p = info_.process(process);
  const Expr* value = p->param_values.at(name);
  const DepthGuard guard(info_, depth_, *value);
  Context ctx;
  ctx.process = p;
  ctx.root = ctx.default_frame = process_root(process);
  return as_scalar(info_, eval(*value, ctx), *value);
}

Value ModelEvaluator::eval(const Expr& e, const Context& ctx) {
  switch (e.kind) {
    case ExprKind::Number: return e.number;
    case ExprKind::Bool: return e.boolean;
    case ExprKind::String: fail(info_, e, "a string has no value in a model");
    case ExprKind::Ident: return eval_name(e, e.text, ctx);
    case ExprKind::Field: return eval_field(e, ctx);
    case ExprKind::Unary: {
      const Value v = eval(*e.args[0], ctx);
      if (e.unary_op == UnaryOp::Not) return !as_bool(info_, v, *e.args[0]);
      if (const VectorValue* vec = std::get_if<VectorValue>(&v)) return VectorValue{-vec->v};
      return -as_scalar(info_, v, *e.args[0]);
    }
    case ExprKind::Binary: return eval_binary(e, ctx);
    case ExprKind::Call: return eval_call(e, ctx);
  }
  fail(info_, e, "unknown expression");
}

Value ModelEvaluator::eval_name(const Expr& e, const std::string& name, const Context& ctx) {
  if (const auto it = ctx.macro_args.find(name); it != ctx.macro_args.end()) return it->second;
  if (ctx.bindings) {
    if (const auto it = ctx.bindings->find(name); it != ctx.bindings->end()) return it->second;
  }
  if (ctx.process) {
    const frontend::ResolvedType& type = *ctx.process->type;
    const std::string& process = ctx.process->decl->name.text;
    if (type.state(name) || type.has_input(name)) {
      // A connected input is its source state at every moment (SEMANTICS §1).
      std::string key = process + "." + name;
      if (const auto c = info_.connections.find({process, name}); c != info_.connections.end()) {
        key = c->second.first + "." + c->second.second;
      }
      const auto it = state_.find(key);
      return it == state_.end() ? 0.0 : it->second;
    }
    if (ctx.process->param_values.count(name)) return param(process, name);
    if (type.frame_by_name.count(name)) return process_frame(process, name);
    if (const auto it = type.macros.find(name); it != type.macros.end()) {
      const DepthGuard guard(info_, depth_, e);
      Context inner;
      inner.process = ctx.process;
      inner.root = inner.default_frame = process_root(process);
      return eval(*it->second->body, inner);
    }
  }
  if (name == frontend::kPi) return M_PI;
  if (name == frontend::kRootFrame) return ctx.root;
  if (name == frontend::kWorldFrame) return Eigen::Isometry3d(Eigen::Isometry3d::Identity());
  fail(info_, e, "unknown name '" + name + "'");
}

Value ModelEvaluator::eval_field(const Expr& e, const Context& ctx) {
  (void)ctx;
  const Expr& object = *e.args[0];
  if (object.kind != ExprKind::Ident) fail(info_, e, "expected a process name");
  if (object.text == frontend::kWorldFrame) {
    frontend::Diagnostic error;
    const auto mount = world_mount(e.text, &error);
    if (!mount) throw EvaluationError{error};
    return *mount;
  }
  const ResolvedProcess* p = info_.process(object.text);
  if (!p) fail(info_, object, "unknown process '" + object.text + "'");
  Context inner;
  inner.process = p;
  inner.root = inner.default_frame = process_root(object.text);
  // The field expression itself is the place of an error in the member (a node of the model, with its
  // file; a copy made here would have none).
  return eval_name(e, e.text, inner);
}

Value ModelEvaluator::eval_binary(const Expr& e, const Context& ctx) {
  const Expr& le = *e.args[0];
  const Expr& re = *e.args[1];
  // A frame product: the right factor is a transform relative to the left frame.
  if (e.binary_op == BinaryOp::Mul && re.kind == ExprKind::Call && frontend::transform_kind(re.text)) {
    const Value left = eval(le, ctx);
    if (const Eigen::Isometry3d* f = std::get_if<Eigen::Isometry3d>(&left)) {
      Context relative = ctx;
      relative.root = Eigen::Isometry3d::Identity();
      return *f * as_frame(info_, eval(re, relative), re);
    }
  }
  const Value l = eval(le, ctx);
  const Value r = eval(re, ctx);
  const auto* ls = std::get_if<double>(&l);
  const auto* rs = std::get_if<double>(&r);
  const auto* lp = std::get_if<PointValue>(&l);
  const auto* rp = std::get_if<PointValue>(&r);
  const auto* lv = std::get_if<VectorValue>(&l);
  const auto* rv = std::get_if<VectorValue>(&r);
  switch (e.binary_op) {
    case BinaryOp::Add:
      if (ls && rs) return *ls + *rs;
      if (lp && rv) return PointValue{lp->p + rv->v};
      if (lv && rp) return PointValue{lv->v + rp->p};
      if (lv && rv) return VectorValue{lv->v + rv->v};
      break;
    case BinaryOp::Sub:
      if (ls && rs) return *ls - *rs;
      if (lp && rp) return VectorValue{lp->p - rp->p};
      if (lp && rv) return PointValue{lp->p - rv->v};
      if (lv && rv) return VectorValue{lv->v - rv->v};
      break;
    case BinaryOp::Mul:
      if (ls && rs) return *ls * *rs;
      if (ls && rv) return VectorValue{*ls * rv->v};
      if (lv && rs) return VectorValue{lv->v * *rs};
      break;
    case BinaryOp::Div:
      if (ls && rs) return *ls / *rs;
      if (lv && rs) return VectorValue{lv->v / *rs};
      break;
    case BinaryOp::Mod: return std::fmod(as_scalar(info_, l, le), as_scalar(info_, r, re));
    case BinaryOp::Pow: return std::pow(as_scalar(info_, l, le), as_scalar(info_, r, re));
    case BinaryOp::Lt: return as_scalar(info_, l, le) < as_scalar(info_, r, re);
    case BinaryOp::Le: return as_scalar(info_, l, le) <= as_scalar(info_, r, re);
    case BinaryOp::Gt: return as_scalar(info_, l, le) > as_scalar(info_, r, re);
    case BinaryOp::Ge: return as_scalar(info_, l, le) >= as_scalar(info_, r, re);
    case BinaryOp::Eq: return std::fabs(as_scalar(info_, l, le) - as_scalar(info_, r, re)) <= eps_;
    case BinaryOp::Ne: return std::fabs(as_scalar(info_, l, le) - as_scalar(info_, r, re)) > eps_;
    case BinaryOp::And: return as_bool(info_, l, le) && as_bool(info_, r, re);
    case BinaryOp::Or: return as_bool(info_, l, le) || as_bool(info_, r, re);
  }
  fail(info_, e, std::string("cannot apply '") + frontend::spelling(e.binary_op) + "' to these operands");
}

Value ModelEvaluator::eval_call(const Expr& e, const Context& ctx) {
  const std::string& f = e.text;
  if (ctx.process) {
    if (const auto it = ctx.process->type->macros.find(f); it != ctx.process->type->macros.end()) {
      const frontend::MacroDecl& macro = *it->second;
      if (macro.params.size() != e.args.size()) fail(info_, e, "wrong number of arguments");
      const DepthGuard guard(info_, depth_, e);
      Context inner;
      inner.process = ctx.process;
      inner.root = inner.default_frame = process_root(ctx.process->decl->name.text);
      for (std::size_t i = 0; i < e.args.size(); ++i) {
        inner.macro_args[macro.params[i].text] = as_scalar(info_, eval(*e.args[i], ctx), *e.args[i]);
      }
      return eval(*macro.body, inner);
    }
  }
  if (const auto kind = frontend::shape_kind(f)) return eval_shape(*kind, e, ctx);
  if (f == "start") {
    if (!ctx.process || e.args.size() != 1) fail(info_, e, "start() outside a component");
    std::string key = ctx.process->decl->name.text + "." + e.args[0]->text;
    if (const auto c = info_.connections.find({ctx.process->decl->name.text, e.args[0]->text});
        c != info_.connections.end()) {
      key = c->second.first + "." + c->second.second;
    }
    const StateValues& from = start_state_ ? *start_state_ : state_;
    const auto it = from.find(key);
    return it == from.end() ? 0.0 : it->second;
  }
  auto scalar = [&](std::size_t i) { return as_scalar(info_, eval(*e.args.at(i), ctx), *e.args[i]); };
  auto point = [&](std::size_t i) { return as_point(info_, eval(*e.args.at(i), ctx), *e.args[i]); };
  auto vector = [&](std::size_t i) { return as_vector(info_, eval(*e.args.at(i), ctx), *e.args[i]); };
  auto frame = [&](std::size_t i) { return as_frame(info_, eval(*e.args.at(i), ctx), *e.args[i]); };
  if (const auto t = frontend::transform_kind(f)) {
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    switch (*t) {
      case TransformKind::Translate:
        local.translation() = e.args.size() == 1 ? vector(0) : Eigen::Vector3d(scalar(0), scalar(1), scalar(2));
        break;
      case TransformKind::RotX: local = rotation(0, scalar(0)); break;
      case TransformKind::RotY: local = rotation(1, scalar(0)); break;
      case TransformKind::RotZ: local = rotation(2, scalar(0)); break;
    }
    return ctx.root * local;
  }
  if (f == "sin") return std::sin(scalar(0));
  if (f == "cos") return std::cos(scalar(0));
  if (f == "tan") return std::tan(scalar(0));
  if (f == "abs") return std::fabs(scalar(0));
  if (f == "sqrt") return std::sqrt(scalar(0));
  if (f == "atan2") return std::atan2(scalar(0), scalar(1));
  if (f == "min" || f == "max") {
    double v = scalar(0);
    for (std::size_t i = 1; i < e.args.size(); ++i) v = f == "min" ? std::min(v, scalar(i)) : std::max(v, scalar(i));
    return v;
  }
  if (f == "dist") return (point(0) - point(1)).norm();
  if (f == "norm") return vector(0).norm();
  if (f == "dot") return vector(0).dot(vector(1));
  if (f == "xcoord" || f == "ycoord" || f == "zcoord") {
    const Eigen::Isometry3d in = e.args.size() == 2 ? frame(1) : Eigen::Isometry3d::Identity();
    const Eigen::Vector3d local = in.inverse() * point(0);
    return local[f == "xcoord" ? 0 : f == "ycoord" ? 1 : 2];
  }
  if (f == "point" || f == "vector") {
    const bool framed = e.args.size() == 4;
    const Eigen::Isometry3d in = framed ? frame(0) : ctx.default_frame;
    const std::size_t o = framed ? 1 : 0;
    const Eigen::Vector3d local(scalar(o), scalar(o + 1), scalar(o + 2));
    if (f == "point") return PointValue{in * local};
    return VectorValue{in.linear() * local};
  }
  if (f == "origin") return PointValue{frame(0).translation()};
  if (f == "xaxis") return VectorValue{frame(0).linear().col(0)};
  if (f == "yaxis") return VectorValue{frame(0).linear().col(1)};
  if (f == "zaxis") return VectorValue{frame(0).linear().col(2)};
  if (f == "inside") {
    const Value shape = eval(*e.args.at(1), ctx);
    const PlacedShape* s = std::get_if<PlacedShape>(&shape);
    if (!s) fail(info_, *e.args[1], "expected a shape");
    const std::optional<bool> in = contains(*s, point(0));
    if (!in) fail(info_, e, "inside() of a hull is not evaluated at a single state");
    return *in;
  }
  fail(info_, e, "unknown function '" + f + "'");
}

Value ModelEvaluator::eval_shape(ShapeKind kind, const Expr& e, const Context& ctx) {
  PlacedShape shape;
  shape.kind = kind;
  if (kind == ShapeKind::Hull || kind == ShapeKind::Union) {
    for (const frontend::ExprPtr& arg : e.args) {
      Value v = eval(*arg, ctx);
      if (PlacedShape* part = std::get_if<PlacedShape>(&v)) {
        shape.parts.push_back(std::move(*part));
      } else if (kind == ShapeKind::Hull) {
        shape.points.push_back(as_point(info_, v, *arg));
      } else {
        fail(info_, *arg, "expected a shape");
      }
    }
    return shape;
  }
  shape.frame = as_frame(info_, eval(*e.args.at(0), ctx), *e.args[0]);
  Context in_shape = ctx;
  in_shape.default_frame = shape.frame;
  const Eigen::Isometry3d to_local = shape.frame.inverse();
  for (std::size_t i = 1; i < e.args.size(); ++i) {
    const Value v = eval(*e.args[i], in_shape);
    if (const double* d = std::get_if<double>(&v)) {
      shape.scalars.push_back(*d);
    } else if (const PointValue* p = std::get_if<PointValue>(&v)) {
      shape.points.push_back(to_local * p->p);
    } else if (const VectorValue* vec = std::get_if<VectorValue>(&v)) {
      shape.points.push_back(to_local.linear() * vec->v);
    } else {
      fail(info_, *e.args[i], "expected a scalar, a point or a vector");
    }
  }
  return shape;
}

// ---------------------------------------------------------------- violation (a measure for a local search)

namespace {

// The positive value a violated atom gives: `m` itself when it is a positive number; the smallest positive
// one when rounding made it 0 or less (the atom is violated, so 0 would be wrong); 1 when it is NaN.
double violated(double m) {
  if (m > 0) return m;
  if (std::isnan(m)) return 1.0;
  return std::numeric_limits<double>::min();
}

// Added to a strict comparison's or a disequality's violation, so that equality (or leaving a closed shape
// exactly at its boundary) is violated too: relative to the magnitude of the compared values.
double strict_gap(double a, double b) { return 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); }

double norm_of_positive(const Eigen::Vector3d& excess) { return excess.cwiseMax(0.0).norm(); }

// The distance from `v` (coordinates in the shape's frame) to the shape where it is simple; nullopt otherwise.
std::optional<double> local_distance(const PlacedShape& s, const Eigen::Vector3d& v) {
  auto margin = [&](std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : 0.0; };
  const double rho = std::hypot(v.x(), v.y());
  switch (s.kind) {
    case ShapeKind::Box: {
      const Eigen::Vector3d& c = s.points.at(0);
      const Eigen::Vector3d& h = s.points.at(1);
      Eigen::Vector3d excess;
      for (int q = 0; q < 3; ++q) excess[q] = std::fabs(v[q] - c[q]) - (std::fabs(h[q]) + margin(q));
      return norm_of_positive(excess);
    }
    case ShapeKind::BoxCorners: {
      const Eigen::Vector3d& a = s.points.at(0);
      const Eigen::Vector3d& b = s.points.at(1);
      Eigen::Vector3d excess;
      for (int q = 0; q < 3; ++q) {
        excess[q] = std::fabs(v[q] - (a[q] + b[q]) / 2) - (std::fabs(b[q] - a[q]) / 2 + margin(q));
      }
      return norm_of_positive(excess);
    }
    case ShapeKind::Cylinder: {
      const double r = s.scalars.at(0), h = s.scalars.at(1), e = margin(2);
      const double dr = std::max(0.0, rho - (r + e));
      const double dz = std::max({0.0, -e - v.z(), v.z() - (h + e)});
      return std::hypot(dr, dz);
    }
    case ShapeKind::Sphere: return std::max(0.0, v.norm() - s.scalars.at(0));
    case ShapeKind::HalfSphere: {
      const double r = s.scalars.at(0);
      if (v.z() >= 0) return std::max(0.0, v.norm() - r);
      return std::hypot(std::max(0.0, rho - r), v.z());  // to the flat disc
    }
    case ShapeKind::Capsule: {
      const double r = s.scalars.at(0), h = s.scalars.at(1);
      const double z = std::clamp(v.z(), std::min(0.0, h), std::max(0.0, h));
      return std::max(0.0, (v - Eigen::Vector3d(0, 0, z)).norm() - r);
    }
    default: return std::nullopt;
  }
}

// How deep `v` lies inside the shape (the distance to leave it, closed) where it is simple; nullopt otherwise.
std::optional<double> local_depth(const PlacedShape& s, const Eigen::Vector3d& v) {
  auto margin = [&](std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : 0.0; };
  switch (s.kind) {
    case ShapeKind::Box:
    case ShapeKind::BoxCorners: {
      const bool corners = s.kind == ShapeKind::BoxCorners;
      const Eigen::Vector3d& p0 = s.points.at(0);
      const Eigen::Vector3d& p1 = s.points.at(1);
      double depth = std::numeric_limits<double>::infinity();
      for (int q = 0; q < 3; ++q) {
        const double c = corners ? (p0[q] + p1[q]) / 2 : p0[q];
        const double half = corners ? std::fabs(p1[q] - p0[q]) / 2 : std::fabs(p1[q]);
        depth = std::min(depth, half + margin(q) - std::fabs(v[q] - c));
      }
      return depth;
    }
    case ShapeKind::Cylinder: {
      const double r = s.scalars.at(0), h = s.scalars.at(1), e = margin(2);
      return std::min({r + e - std::hypot(v.x(), v.y()), v.z() + e, h + e - v.z()});
    }
    case ShapeKind::Sphere: return s.scalars.at(0) - v.norm();
    default: return std::nullopt;
  }
}

// The distance from a world point to a placed shape (a union: to its nearest part); nullopt where not simple.
std::optional<double> world_distance(const PlacedShape& s, const Eigen::Vector3d& world_point) {
  if (s.kind == ShapeKind::Union) {
    std::optional<double> best;
    for (const PlacedShape& part : s.parts) {
      const std::optional<double> d = world_distance(part, world_point);
      if (!d) return std::nullopt;
      best = best ? std::min(*best, *d) : *d;
    }
    return best;
  }
  return local_distance(s, s.frame.inverse() * world_point);
}

}  // namespace

std::optional<double> ModelEvaluator::violation(const Expr& e, const std::string& process, frontend::Diagnostic* error,
                                                const std::map<std::string, Value>& bindings) {
  const std::optional<std::vector<double>> terms = violations(e, process, error, bindings);
  if (!terms) return std::nullopt;
  double sum = 0.0;
  for (const double t : *terms) sum += t;  // each term is >= 0, so the sum is 0 exactly when each is
  return sum;
}

std::optional<std::vector<double>> ModelEvaluator::violations(const Expr& e, const std::string& process,
                                                              frontend::Diagnostic* error,
                                                              const std::map<std::string, Value>& bindings) {
  try {
    Context ctx;
    ctx.bindings = &bindings;
    if (!process.empty()) {
      ctx.process = info_.process(process);
      if (!ctx.process) fail_unplaced("unknown process '" + process + "'");
      ctx.root = ctx.default_frame = process_root(process);
    }
    std::vector<double> terms;
    violation_terms(e, ctx, true, terms);
    return terms;
  } catch (const EvaluationError& err) {
    if (error) *error = err.diagnostic;
    return std::nullopt;
  }
}

const frontend::MacroDecl* ModelEvaluator::named_def(const Expr& e, const Context& ctx, Context& inner) {
  // The lookup order of eval_name: macro arguments, motion parameters, then the process's state variables
  // and inputs, parameters, frames, and only then its defs. A field `P.name` looks up in P's context.
  const ResolvedProcess* process = nullptr;
  std::string name;
  if (e.kind == ExprKind::Ident) {
    if (ctx.macro_args.count(e.text)) return nullptr;
    if (ctx.bindings && ctx.bindings->count(e.text)) return nullptr;
    process = ctx.process;
    name = e.text;
  } else if (e.kind == ExprKind::Field) {
    const Expr& object = *e.args[0];
    if (object.kind != ExprKind::Ident || object.text == frontend::kWorldFrame) return nullptr;
    process = info_.process(object.text);
    name = e.text;
  } else if (e.kind == ExprKind::Call) {
    // eval_call: a def of the process's type comes before every builtin.
    process = ctx.process;
    name = e.text;
  } else {
    return nullptr;
  }
  if (!process) return nullptr;
  const frontend::ResolvedType& type = *process->type;
  if (e.kind != ExprKind::Call) {
    if (type.state(name) || type.has_input(name) || process->param_values.count(name) ||
        type.frame_by_name.count(name)) {
      return nullptr;
    }
  }
  const auto it = type.macros.find(name);
  if (it == type.macros.end() || it->second->is_shape) return nullptr;
  inner = Context{};
  inner.process = process;
  inner.root = inner.default_frame = process_root(process->decl->name.text);
  return it->second;
}

void ModelEvaluator::bind_def_arguments(const Expr& e, const Context& ctx, const frontend::MacroDecl& macro,
                                        Context& inner) {
  if (e.kind != ExprKind::Call) return;
  if (macro.params.size() != e.args.size()) fail(info_, e, "wrong number of arguments");
  for (std::size_t i = 0; i < e.args.size(); ++i) {
    inner.macro_args[macro.params[i].text] = as_scalar(info_, eval(*e.args[i], ctx), *e.args[i]);
  }
}

void ModelEvaluator::violation_terms(const Expr& e, const Context& ctx, bool positive, std::vector<double>& terms) {
  if (e.kind == ExprKind::Unary && e.unary_op == UnaryOp::Not) {
    violation_terms(*e.args[0], ctx, !positive, terms);
    return;
  }
  // A conjunction: `a && b`, or `!(a || b)`, which is `!a && !b`. Both sides are evaluated, as eval_binary
  // evaluates both operands (so an error in either is an error here too).
  if (e.kind == ExprKind::Binary && e.binary_op == (positive ? BinaryOp::And : BinaryOp::Or)) {
    violation_terms(*e.args[0], ctx, positive, terms);
    violation_terms(*e.args[1], ctx, positive, terms);
    return;
  }
  Context inner;
  if (const frontend::MacroDecl* macro = named_def(e, ctx, inner)) {
    const DepthGuard guard(info_, depth_, e);
    bind_def_arguments(e, ctx, *macro, inner);
    violation_terms(*macro->body, inner, positive, terms);
    return;
  }
  terms.push_back(violation_of(e, ctx, positive));
}

double ModelEvaluator::violation_of(const Expr& e, const Context& ctx, bool positive) {
  if (e.kind == ExprKind::Unary && e.unary_op == UnaryOp::Not) return violation_of(*e.args[0], ctx, !positive);
  if (e.kind == ExprKind::Binary) {
    const BinaryOp op = e.binary_op;
    if (op == BinaryOp::And || op == BinaryOp::Or) {
      const double l = violation_of(*e.args[0], ctx, positive);
      const double r = violation_of(*e.args[1], ctx, positive);
      // Both hold (a && b, or !(a || b)): the sum; either holds: the smaller.
      return (op == BinaryOp::And) == positive ? l + r : std::min(l, r);
    }
    if (op == BinaryOp::Lt || op == BinaryOp::Le || op == BinaryOp::Gt || op == BinaryOp::Ge ||
        op == BinaryOp::Eq || op == BinaryOp::Ne) {
      const Expr& le = *e.args[0];
      const Expr& re = *e.args[1];
      const Value lv = eval(le, ctx);
      const Value rv = eval(re, ctx);
      const double a = as_scalar(info_, lv, le);
      const double b = as_scalar(info_, rv, re);
      // Exactly as eval_binary judges it, so that 0 is returned exactly when evaluate() agrees.
      bool holds = false;
      switch (op) {
        case BinaryOp::Lt: holds = a < b; break;
        case BinaryOp::Le: holds = a <= b; break;
        case BinaryOp::Gt: holds = a > b; break;
        case BinaryOp::Ge: holds = a >= b; break;
        case BinaryOp::Eq: holds = std::fabs(a - b) <= eps_; break;
        case BinaryOp::Ne: holds = std::fabs(a - b) > eps_; break;
        default: break;
      }
      if (holds == positive) return 0.0;
      // What has to become true: the comparison itself, or its negation (NaN operands: 1, by violated()).
      BinaryOp goal = op;
      if (!positive) {
        switch (op) {
          case BinaryOp::Lt: goal = BinaryOp::Ge; break;
          case BinaryOp::Le: goal = BinaryOp::Gt; break;
          case BinaryOp::Gt: goal = BinaryOp::Le; break;
          case BinaryOp::Ge: goal = BinaryOp::Lt; break;
          case BinaryOp::Eq: goal = BinaryOp::Ne; break;
          case BinaryOp::Ne: goal = BinaryOp::Eq; break;
          default: break;
        }
      }
      switch (goal) {
        case BinaryOp::Lt: return violated(a - b + strict_gap(a, b));
        case BinaryOp::Le: return violated(a - b);
        case BinaryOp::Gt: return violated(b - a + strict_gap(a, b));
        case BinaryOp::Ge: return violated(b - a);
        case BinaryOp::Eq: return violated(std::fabs(a - b) - eps_);
        case BinaryOp::Ne: return violated(eps_ - std::fabs(a - b) + strict_gap(a, b));
        default: break;
      }
    }
  }
  Context inner;
  if (const frontend::MacroDecl* macro = named_def(e, ctx, inner)) {
    const DepthGuard guard(info_, depth_, e);
    bind_def_arguments(e, ctx, *macro, inner);
    return violation_of(*macro->body, inner, positive);
  }
  if (e.kind == ExprKind::Call && e.text == "inside") return inside_violation(e, ctx, positive);
  // Any other formula (a literal, a boolean that is not a def): 0 when it has the wanted truth value, else 1.
  return as_bool(info_, eval(e, ctx), e) == positive ? 0.0 : 1.0;
}

double ModelEvaluator::inside_violation(const Expr& e, const Context& ctx, bool positive) {
  // The evaluation of eval_call's `inside`, in the same order, with the same errors.
  const Value shape = eval(*e.args.at(1), ctx);
  const PlacedShape* s = std::get_if<PlacedShape>(&shape);
  if (!s) fail(info_, *e.args[1], "expected a shape");
  const Eigen::Vector3d p = as_point(info_, eval(*e.args.at(0), ctx), *e.args[0]);
  const std::optional<bool> in = contains(*s, p);
  if (!in) fail(info_, e, "inside() of a hull is not evaluated at a single state");
  if (*in == positive) return 0.0;
  if (positive) {  // outside, and should be inside: the distance to the shape
    const std::optional<double> d = world_distance(*s, p);
    return d ? violated(*d) : 1.0;
  }
  // inside, and should be outside: how deep it is, plus the gap (the boundary belongs to the closed shape)
  if (s->kind == ShapeKind::Union) return 1.0;
  const Eigen::Vector3d local = s->frame.inverse() * p;
  const std::optional<double> depth = local_depth(*s, local);
  return depth ? violated(std::max(0.0, *depth) + strict_gap(local.norm(), 0.0)) : 1.0;
}

bool PlacedShape::all_finite() const {
  if (!frame.matrix().allFinite()) return false;
  for (double v : scalars)
    if (!std::isfinite(v)) return false;
  for (const Eigen::Vector3d& p : points)
    if (!p.allFinite()) return false;
  for (const PlacedShape& p : parts)
    if (!p.all_finite()) return false;
  return true;
}

}  // namespace pgcd::geometry
