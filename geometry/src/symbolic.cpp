// Symbolic evaluation of model expressions: the twin of evaluator.cpp over solver terms. The
// name resolution, the frame products and the shape arguments follow evaluator.cpp line by line, so that
// at a degenerate box the terms enclose the numeric values; membership follows shape_membership.cpp.
// The two are kept as separate implementations on purpose: the tests re-check every witness and sample
// every proved VC with the numeric evaluator (Eigen), and that check is only independent of the VCs if it
// does not run the same code. A slip in one of them shows up as a disagreement in those tests.
#include "pgcd/geometry/symbolic.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>

#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;
using frontend::ResolvedProcess;
using frontend::ShapeKind;
using frontend::TransformKind;
using frontend::UnaryOp;
using solver::FormulaId;
using solver::Interval;
using solver::Op;
using solver::TermId;

namespace {

constexpr int kMaxDepth = 400;
// The domain of inputs and of states without a range: unbounded (SEMANTICS §5, "No invented bounds").
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// Thrown inside the symbolic evaluator only; the public functions catch it and hand its diagnostic on.
struct SymbolicError {
  frontend::Diagnostic diagnostic;
};

// An error at expression `e` of the model: its file and position (frontend::error_at).
[[noreturn]] void fail(const frontend::ModelInfo& info, const Expr& e, const std::string& message) {
  throw SymbolicError{frontend::error_at(info, e, message)};
}

// An error about a name the caller gave (a process or frame the model does not have), or about a value
// with no expression of its own: it is at no place of a model file, so it has no file and no position.
[[noreturn]] void fail_unplaced(const std::string& message) {
  throw SymbolicError{frontend::Diagnostic{frontend::Severity::Error, nullptr, {}, message}};
}

// As evaluator.cpp's DepthGuard: counts nested frames, parameters and definitions, restored on every exit.
class DepthGuard {
 public:
  DepthGuard(const frontend::ModelInfo& info, int& depth, const Expr& where) : depth_(depth) {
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

bool same_frame(const SymFrame& a, const SymFrame& b) { return a.r == b.r && a.t == b.t; }

}  // namespace

struct SymbolicModel::Impl {
  struct Ctx {
    const ResolvedProcess* process = nullptr;                 // null at the top level
    const std::map<std::string, SymValue>* bindings = nullptr;  // motion parameters
    std::map<std::string, TermId> macro_args;
    // The root frame, computed on first use: a formula that never says `root` must not read the state
    // variables its place depends on (they would become free variables of every VC it is part of).
    mutable std::optional<SymFrame> root;      // null: the process's place (the world at the top level)
    std::optional<SymFrame> default_frame;     // of point(x, y, z); null: default_from's, else the root
    const Ctx* default_from = nullptr;         // a frame product's factors keep their caller's default
    Instant instant = Instant::Current;
    StartReads start = StartReads::Itself;      // what start(v) reads (SEMANTICS §5)
  };

  SymbolicModel& m;
  solver::Context& ctx;

  explicit Impl(SymbolicModel& model) : m(model), ctx(model.ctx_) {}

  // ------------------------------------------------------------------ term helpers with extra folding
  // The solver folds x + 0 and x * 1 but not x * 0 (it keeps definedness); rotation matrices are full of
  // zeros whose products must vanish, or every frame would drag dead subterms along.
  TermId c(double v) { return ctx.constant(v); }
  bool is_const(TermId t, double v) const {
    const solver::TermNode& n = ctx.term(t);
    return n.op == Op::Const && n.value == v;
  }
  bool is_const(TermId t) const { return ctx.term(t).op == Op::Const; }
  TermId mul(TermId a, TermId b) {
    if (is_const(a, 0) || is_const(b, 0)) return c(0);
    if (is_const(a, -1)) return ctx.neg(b);
    if (is_const(b, -1)) return ctx.neg(a);
    return ctx.mul(a, b);
  }
  TermId add(TermId a, TermId b) { return ctx.add(a, b); }
  TermId sub(TermId a, TermId b) {
    if (a == b) return c(0);  // the same hash-consed term: exact (a frame's own origin)
    return ctx.sub(a, b);
  }
  TermId neg(TermId a) { return ctx.neg(a); }
  TermId sq(TermId a) { return is_const(a, 0) ? c(0) : ctx.pow(a, 2); }
  TermId dot3(const std::array<TermId, 3>& a, const std::array<TermId, 3>& b) {
    return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]));
  }
  TermId norm2(const std::array<TermId, 3>& a) { return add(add(sq(a[0]), sq(a[1])), sq(a[2])); }

  SymFrame identity() { return world_frame(ctx); }
  // a * b: b's coordinates to a's, then to the world.
  SymFrame compose(const SymFrame& a, const SymFrame& b) {
    if (a.chain && b.chain) {
      auto chain = std::make_shared<std::vector<FrameFactor>>(*a.chain);
      chain->insert(chain->end(), b.chain->begin(), b.chain->end());
      SymFrame f = from_chain(*chain);
      f.chain = std::move(chain);
      return f;
    }
    SymFrame f;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        f.r[3 * i + j] =
            add(add(mul(a.r[3 * i], b.r[j]), mul(a.r[3 * i + 1], b.r[3 + j])), mul(a.r[3 * i + 2], b.r[6 + j]));
      }
      f.t[i] = add(add(add(mul(a.r[3 * i], b.t[0]), mul(a.r[3 * i + 1], b.t[1])), mul(a.r[3 * i + 2], b.t[2])), a.t[i]);
    }
    return f;
  }
  // The frame f1 * f2 * ... * fn with successive rotations about one axis fused into one rotation by the
  // sum of their angles (R_k(x) R_k(y) = R_k(x + y), exactly; translations in between do not enter the
  // rotation part). The same transform as the plain product, but the world enclosures of a turntable on
  // a turning cart see cos(theta + c), one interval, instead of cos theta cos c - sin theta sin c, whose
  // interval evaluation counts each angle's range twice.
  SymFrame from_chain(const std::vector<FrameFactor>& chain) {
    SymFrame prefix = identity();  // the rotations before the current run
    SymFrame current = prefix;     // prefix * R_axis(angle): the rotation part so far
    std::array<TermId, 3> t = prefix.t;
    int axis = -1;
    TermId angle = -1;
    for (const FrameFactor& factor : chain) {
      if (factor.axis < 0) {
        const std::array<TermId, 3> moved = apply_linear(current, factor.t);
        for (std::size_t i = 0; i < 3; ++i) t[i] = add(t[i], moved[i]);
        continue;
      }
      if (factor.axis == axis) {
        angle = add(angle, factor.angle);
      } else {
        prefix = current;
        axis = factor.axis;
        angle = factor.angle;
      }
      current = rotation_product(prefix, rotation_matrix(axis, angle));
    }
    current.t = t;
    return current;
  }
  // a's rotation part times b's (translations zero).
  SymFrame rotation_product(const SymFrame& a, const SymFrame& b) {
    SymFrame f = identity();
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        f.r[3 * i + j] =
            add(add(mul(a.r[3 * i], b.r[j]), mul(a.r[3 * i + 1], b.r[3 + j])), mul(a.r[3 * i + 2], b.r[6 + j]));
      }
    }
    return f;
  }
  // Right-handed rotation about axis 0, 1 or 2 (Eigen::AngleAxisd of a unit axis), without its chain.
  SymFrame rotation_matrix(int axis, TermId angle) {
    SymFrame f = identity();
    const TermId co = ctx.cos(angle);
    const TermId si = ctx.sin(angle);
    const std::size_t p = axis == 0 ? 1 : axis == 1 ? 2 : 0;  // the rotated plane (p, q), q = p + 1 mod 3
    const std::size_t q = (p + 1) % 3;
    f.r[3 * p + p] = co;
    f.r[3 * p + q] = neg(si);
    f.r[3 * q + p] = si;
    f.r[3 * q + q] = co;
    return f;
  }
  // Right-handed rotation about axis 0, 1 or 2 (Eigen::AngleAxisd of a unit axis).
  SymFrame rotation(int axis, TermId angle) {
    SymFrame f = rotation_matrix(axis, angle);
    FrameFactor factor;
    factor.axis = axis;
    factor.angle = angle;
    f.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{factor});
    return f;
  }
  std::array<TermId, 3> apply_linear(const SymFrame& f, const std::array<TermId, 3>& v) {
    std::array<TermId, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      out[i] = add(add(mul(f.r[3 * i], v[0]), mul(f.r[3 * i + 1], v[1])), mul(f.r[3 * i + 2], v[2]));
    }
    return out;
  }
  std::array<TermId, 3> apply_point(const SymFrame& f, const std::array<TermId, 3>& v) {
    std::array<TermId, 3> out = apply_linear(f, v);
    for (std::size_t i = 0; i < 3; ++i) out[i] = add(out[i], f.t[i]);
    return out;
  }
  // R^T v: world components to the frame's.
  std::array<TermId, 3> to_local_vector(const SymFrame& f, const std::array<TermId, 3>& v) {
    std::array<TermId, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      out[i] = add(add(mul(f.r[i], v[0]), mul(f.r[3 + i], v[1])), mul(f.r[6 + i], v[2]));
    }
    return out;
  }
  // R^T (p - t): world coordinates to the frame's.
  std::array<TermId, 3> to_local_point(const SymFrame& f, const std::array<TermId, 3>& p) {
    return to_local_vector(f, {sub(p[0], f.t[0]), sub(p[1], f.t[1]), sub(p[2], f.t[2])});
  }

  // ------------------------------------------------------------------ value accessors
  TermId as_scalar(const SymValue& v, const Expr& e) const {
    if (const SymScalar* s = std::get_if<SymScalar>(&v)) return s->t;
    fail(m.info_, e, "expected a scalar");
  }
  FormulaId as_bool(const SymValue& v, const Expr& e) const {
    if (const SymBool* b = std::get_if<SymBool>(&v)) return b->f;
    fail(m.info_, e, "expected a formula");
  }
  SymPoint as_point(const SymValue& v, const Expr& e) const {
    if (const SymPoint* p = std::get_if<SymPoint>(&v)) return *p;
    fail(m.info_, e, "expected a point");
  }
  SymVector as_vector(const SymValue& v, const Expr& e) const {
    if (const SymVector* p = std::get_if<SymVector>(&v)) return *p;
    fail(m.info_, e, "expected a vector");
  }
  SymFrame as_frame(const SymValue& v, const Expr& e) const {
    if (const SymFrame* f = std::get_if<SymFrame>(&v)) return *f;
    fail(m.info_, e, "expected a frame");
  }

  // ------------------------------------------------------------------ variables, parameters, frames
  TermId find_or_make(const std::string& name, Interval domain) {
    if (const auto it = m.variables_.find(name); it != m.variables_.end()) return it->second;
    // A variable of that name made outside this model (ctx.var would throw): find its node.
    const auto& vars = ctx.variables();
    for (std::size_t i = 0; i < vars.size(); ++i) {
      if (vars[i].name != name) continue;
      for (std::size_t t = 0; t < ctx.term_count(); ++t) {
        const solver::TermNode& n = ctx.term(static_cast<TermId>(t));
        if (n.op == Op::Var && n.n == static_cast<int>(i)) return m.variables_[name] = static_cast<TermId>(t);
      }
    }
    if (domain.is_empty()) domain = Interval(-kUnbounded, kUnbounded);
    return m.variables_[name] = ctx.var(name, domain);
  }

  // The declared range of a state variable, evaluated numerically (constant expressions over parameters
  // and pi) and rounded outward by one ulp, so that the range's own terms lie inside the domain.
  Interval state_domain(const std::string& process, const std::string& var) {
    const ResolvedProcess* p = m.info_.process(process);
    const frontend::StateDecl* s = p ? p->type->state(var) : nullptr;
    const Interval unbounded(-kUnbounded, kUnbounded);
    if (!s || !s->lower || !s->upper) return unbounded;
    ModelEvaluator numeric(m.info_, {});
    frontend::Diagnostic error;  // unused: a range that cannot be evaluated leaves the variable unbounded
    const auto lo = numeric.evaluate(*s->lower, process, &error);
    const auto hi = numeric.evaluate(*s->upper, process, &error);
    const double* l = lo ? std::get_if<double>(&*lo) : nullptr;
    const double* h = hi ? std::get_if<double>(&*hi) : nullptr;
    if (!l || !h || !std::isfinite(*l) || !std::isfinite(*h)) return unbounded;
    constexpr double inf = std::numeric_limits<double>::infinity();
    return {std::nextafter(std::min(*l, *h), -inf), std::nextafter(std::max(*l, *h), inf)};
  }

  TermId variable(const std::string& process, const std::string& var, Instant instant) {
    ++m.reads_;
    // A connected input is its source state at every moment (SEMANTICS §1): the same variable.
    if (const auto c = m.info_.connections.find({process, var}); c != m.info_.connections.end()) {
      return variable(c->second.first, c->second.second, instant);
    }
    const std::string name = process + "." + var + (instant == Instant::Start ? "@start" : "");
    if (const auto it = m.variables_.find(name); it != m.variables_.end()) return it->second;
    return find_or_make(name, state_domain(process, var));
  }

  SymFrame world_mount(const std::string& mount) {
    const std::string key = "world." + mount;
    if (const auto it = m.frame_cache_.find(key); it != m.frame_cache_.end()) return it->second;
    const auto it = m.info_.world_mounts.find(mount);
    if (it == m.info_.world_mounts.end()) fail_unplaced("the world has no mount '" + mount + "'");
    const Expr& value = *it->second->value;
    const DepthGuard guard(m.info_, m.depth_, value);
    Ctx top;
    top.root = identity();
    const SymFrame pose = as_frame(eval(value, top), value);
    m.frame_cache_[key] = pose;
    return pose;
  }

  SymFrame process_root(const std::string& process, Instant instant) {
    const ResolvedProcess* p = m.info_.process(process);
    if (!p) fail_unplaced("unknown process '" + process + "'");
    if (m.detached_.count(process)) return identity();
    if (p->parent.empty()) return p->mount.empty() ? identity() : world_mount(p->mount);
    return process_frame(p->parent, p->mount, instant);
  }

  SymFrame process_frame(const std::string& process, const std::string& frame, Instant instant) {
    if (frame == frontend::kRootFrame) return process_root(process, instant);
    const std::string key = process + "." + frame + (instant == Instant::Start ? "@start" : "");
    if (const auto it = m.frame_cache_.find(key); it != m.frame_cache_.end()) {
      ++m.reads_;  // a cached frame may read state variables; never fold a parameter through it
      return it->second;
    }
    const ResolvedProcess* p = m.info_.process(process);
    if (!p) fail_unplaced("unknown process '" + process + "'");
    const auto f = p->type->frame_by_name.find(frame);
    if (f == p->type->frame_by_name.end()) fail_unplaced("'" + process + "' has no frame '" + frame + "'");
    const DepthGuard guard(m.info_, m.depth_, *f->second->value);
    Ctx inner;
    inner.process = p;
    inner.instant = instant;
    const SymFrame pose = as_frame(eval(*f->second->value, inner), *f->second->value);
    m.frame_cache_[key] = pose;
    return pose;
  }

  // A parameter's value. Parameters are constants: when the expression reads no state variable, it is
  // evaluated numerically (as the evaluator does) and becomes one solver constant.
  TermId param(const ResolvedProcess& p, const std::string& name, Instant instant) {
    const std::string& process = p.decl->name.text;
    const std::string key = process + "." + name;
    if (const auto it = m.param_cache_.find(key); it != m.param_cache_.end()) {
      if (it->second.second) ++m.reads_;
      return it->second.first;
    }
    const Expr* value = p.param_values.at(name);
    const DepthGuard guard(m.info_, m.depth_, *value);
    Ctx inner;
    inner.process = &p;
    inner.instant = instant;
    const long before = m.reads_;
    TermId t = as_scalar(eval(*value, inner), *value);
    const bool reads_state = m.reads_ != before;
    if (!reads_state && !is_const(t)) {
      ModelEvaluator numeric(m.info_, {});
      frontend::Diagnostic error;  // unused: the failure is reported at the parameter's value below
      const auto v = numeric.evaluate(*value, process, &error);
      const double* d = v ? std::get_if<double>(&*v) : nullptr;
      if (!d || !std::isfinite(*d)) fail(m.info_, *value, "parameter '" + name + "' has no finite value");
      t = c(*d);
    }
    // A state-dependent parameter would read the instant's variables: cache only constant ones.
    if (!reads_state) m.param_cache_[key] = {t, false};
    return t;
  }

  // ------------------------------------------------------------------ expressions
  SymFrame root_of(const Ctx& cx) {
    if (!cx.root) cx.root = cx.process ? process_root(cx.process->decl->name.text, cx.instant) : identity();
    return *cx.root;
  }
  SymFrame default_of(const Ctx& cx) {
    if (cx.default_frame) return *cx.default_frame;
    return cx.default_from ? default_of(*cx.default_from) : root_of(cx);
  }

  SymValue eval(const Expr& e, const Ctx& cx) {
    switch (e.kind) {
      case ExprKind::Number:
        if (!std::isfinite(e.number)) fail(m.info_, e, "a number that is not finite");
        return SymScalar{c(e.number)};
      case ExprKind::Bool: return SymBool{e.boolean ? ctx.truth() : ctx.falsity()};
      case ExprKind::String: fail(m.info_, e, "a string has no value in a model");
      case ExprKind::Ident: return eval_name(e, e.text, cx);
      case ExprKind::Field: return eval_field(e, cx);
      case ExprKind::Unary: {
        const SymValue v = eval(*e.args[0], cx);
        if (e.unary_op == UnaryOp::Not) return SymBool{ctx.negate(as_bool(v, *e.args[0]))};
        if (const SymVector* vec = std::get_if<SymVector>(&v)) {
          return SymVector{{neg(vec->c[0]), neg(vec->c[1]), neg(vec->c[2])}};
        }
        return SymScalar{neg(as_scalar(v, *e.args[0]))};
      }
      case ExprKind::Binary: return eval_binary(e, cx);
      case ExprKind::Call: return eval_call(e, cx);
    }
    fail(m.info_, e, "unknown expression");
  }

  // `name` as written at `e` (a field `P.name` reads it in P's context).
  SymValue eval_name(const Expr& e, const std::string& name, const Ctx& cx) {
    if (const auto it = cx.macro_args.find(name); it != cx.macro_args.end()) return SymScalar{it->second};
    if (cx.bindings) {
      if (const auto it = cx.bindings->find(name); it != cx.bindings->end()) return it->second;
    }
    if (cx.process) {
      const frontend::ResolvedType& type = *cx.process->type;
      const std::string& process = cx.process->decl->name.text;
      if (type.state(name) || type.has_input(name)) return SymScalar{variable(process, name, cx.instant)};
      if (cx.process->param_values.count(name)) return SymScalar{param(*cx.process, name, cx.instant)};
      if (type.frame_by_name.count(name)) return process_frame(process, name, cx.instant);
      if (const auto it = type.macros.find(name); it != type.macros.end()) {
        const DepthGuard guard(m.info_, m.depth_, e);
        Ctx inner;
        inner.process = cx.process;
        inner.instant = cx.instant;
        inner.start = cx.start;
        return eval(*it->second->body, inner);
      }
    }
    if (name == frontend::kPi) return SymScalar{c(M_PI)};
    if (name == frontend::kRootFrame) return root_of(cx);
    if (name == frontend::kWorldFrame) return identity();
    fail(m.info_, e, "unknown name '" + name + "'");
  }

  SymValue eval_field(const Expr& e, const Ctx& cx) {
    const Expr& object = *e.args[0];
    if (object.kind != ExprKind::Ident) fail(m.info_, e, "expected a process name");
    if (object.text == frontend::kWorldFrame) return world_mount(e.text);
    const ResolvedProcess* p = m.info_.process(object.text);
    if (!p) fail(m.info_, object, "unknown process '" + object.text + "'");
    Ctx inner;
    inner.process = p;
    inner.instant = cx.instant;
    inner.start = cx.start;
    // The field expression itself is the place of an error in the member (a node of the model, with its
    // file; a copy made here would have none).
    return eval_name(e, e.text, inner);
  }

  // The constant exponent of `**`.
  TermId power(TermId base, TermId exponent, const Expr& e) {
    const solver::TermNode& n = ctx.term(exponent);
    if (n.op != Op::Const) fail(m.info_, e, "'**' needs a constant exponent to have a symbolic form");
    const double k = n.value;
    if (k == 0.5) return ctx.sqrt(base);
    if (k != std::floor(k) || std::fabs(k) > 1024) fail(m.info_, e, "'**' needs an integer exponent (or 0.5)");
    return ctx.pow(base, static_cast<int>(k));
  }

  SymValue eval_binary(const Expr& e, const Ctx& cx) {
    const Expr& le = *e.args[0];
    const Expr& re = *e.args[1];
    // A frame product: the right factor is a transform relative to the left frame.
    if (e.binary_op == BinaryOp::Mul && re.kind == ExprKind::Call && frontend::transform_kind(re.text)) {
      const SymValue left = eval(le, cx);
      if (const SymFrame* f = std::get_if<SymFrame>(&left)) {
        Ctx relative = cx;
        if (!cx.default_frame) relative.default_from = &cx;
        relative.root = identity();
        return compose(*f, as_frame(eval(re, relative), re));
      }
    }
    const SymValue l = eval(le, cx);
    const SymValue r = eval(re, cx);
    const auto* ls = std::get_if<SymScalar>(&l);
    const auto* rs = std::get_if<SymScalar>(&r);
    const auto* lp = std::get_if<SymPoint>(&l);
    const auto* rp = std::get_if<SymPoint>(&r);
    const auto* lv = std::get_if<SymVector>(&l);
    const auto* rv = std::get_if<SymVector>(&r);
    auto each = [](const std::array<TermId, 3>& a, const std::array<TermId, 3>& b, auto op) {
      return std::array<TermId, 3>{op(a[0], b[0]), op(a[1], b[1]), op(a[2], b[2])};
    };
    auto plus = [this](TermId a, TermId b) { return add(a, b); };
    auto minus = [this](TermId a, TermId b) { return sub(a, b); };
    auto scale = [this](TermId s, const std::array<TermId, 3>& v) {
      return std::array<TermId, 3>{mul(s, v[0]), mul(s, v[1]), mul(s, v[2])};
    };
    switch (e.binary_op) {
      case BinaryOp::Add:
        if (ls && rs) return SymScalar{add(ls->t, rs->t)};
        if (lp && rv) return SymPoint{each(lp->c, rv->c, plus)};
        if (lv && rp) return SymPoint{each(lv->c, rp->c, plus)};
        if (lv && rv) return SymVector{each(lv->c, rv->c, plus)};
        break;
      case BinaryOp::Sub:
        if (ls && rs) return SymScalar{sub(ls->t, rs->t)};
        if (lp && rp) return SymVector{each(lp->c, rp->c, minus)};
        if (lp && rv) return SymPoint{each(lp->c, rv->c, minus)};
        if (lv && rv) return SymVector{each(lv->c, rv->c, minus)};
        break;
      case BinaryOp::Mul:
        if (ls && rs) return SymScalar{mul(ls->t, rs->t)};
        if (ls && rv) return SymVector{scale(ls->t, rv->c)};
        if (lv && rs) return SymVector{scale(rs->t, lv->c)};
        break;
      case BinaryOp::Div:
        if (ls && rs) return SymScalar{ctx.div(ls->t, rs->t)};
        if (lv && rs) {
          return SymVector{{ctx.div(lv->c[0], rs->t), ctx.div(lv->c[1], rs->t), ctx.div(lv->c[2], rs->t)}};
        }
        break;
      case BinaryOp::Mod: fail(m.info_, e, "'%' has no symbolic form");
      case BinaryOp::Pow: return SymScalar{power(as_scalar(l, le), as_scalar(r, re), re)};
      case BinaryOp::Lt: return SymBool{ctx.lt(as_scalar(l, le), as_scalar(r, re))};
      case BinaryOp::Le: return SymBool{ctx.le(as_scalar(l, le), as_scalar(r, re))};
      case BinaryOp::Gt: return SymBool{ctx.gt(as_scalar(l, le), as_scalar(r, re))};
      case BinaryOp::Ge: return SymBool{ctx.ge(as_scalar(l, le), as_scalar(r, re))};
      // Exact: the VC generator relaxes the equalities of its goals (Context::vc).
      case BinaryOp::Eq: return SymBool{ctx.eq(as_scalar(l, le), as_scalar(r, re))};
      case BinaryOp::Ne: return SymBool{ctx.ne(as_scalar(l, le), as_scalar(r, re))};
      case BinaryOp::And: return SymBool{ctx.conj(as_bool(l, le), as_bool(r, re))};
      case BinaryOp::Or: return SymBool{ctx.disj(as_bool(l, le), as_bool(r, re))};
    }
    fail(m.info_, e, std::string("cannot apply '") + frontend::spelling(e.binary_op) + "' to these operands");
  }

  SymValue eval_call(const Expr& e, const Ctx& cx) {
    const std::string& f = e.text;
    if (cx.process) {
      if (const auto it = cx.process->type->macros.find(f); it != cx.process->type->macros.end()) {
        const frontend::MacroDecl& macro = *it->second;
        if (macro.params.size() != e.args.size()) fail(m.info_, e, "wrong number of arguments");
        const DepthGuard guard(m.info_, m.depth_, e);
        Ctx inner;
        inner.process = cx.process;
        inner.instant = cx.instant;
        inner.start = cx.start;
        for (std::size_t i = 0; i < e.args.size(); ++i) {
          inner.macro_args[macro.params[i].text] = as_scalar(eval(*e.args[i], cx), *e.args[i]);
        }
        return eval(*macro.body, inner);
      }
    }
    if (const auto kind = frontend::shape_kind(f)) return eval_shape(*kind, e, cx);
    if (f == "start") {
      if (!cx.process || e.args.size() != 1) fail(m.info_, e, "start() outside a component");
      const frontend::ResolvedType& type = *cx.process->type;
      const std::string& var = e.args[0]->text;
      if (!type.state(var) && !type.has_input(var)) {
        fail(m.info_, *e.args[0], "start() of something that is no state variable");
      }
      // In a motion's inv, post and footprints the value at the motion's start; elsewhere v itself.
      return SymScalar{variable(cx.process->decl->name.text, var, cx.start == StartReads::MotionStart ? Instant::Start : cx.instant)};
    }
    auto arg = [&](std::size_t i) -> const Expr& {
      if (i >= e.args.size()) fail(m.info_, e, "wrong number of arguments");
      return *e.args[i];
    };
    auto scalar = [&](std::size_t i) { return as_scalar(eval(arg(i), cx), arg(i)); };
    auto point = [&](std::size_t i) { return as_point(eval(arg(i), cx), arg(i)); };
    auto vector = [&](std::size_t i) { return as_vector(eval(arg(i), cx), arg(i)); };
    auto frame = [&](std::size_t i) { return as_frame(eval(arg(i), cx), arg(i)); };
    if (const auto t = frontend::transform_kind(f)) {
      SymFrame local = identity();
      switch (*t) {
        case TransformKind::Translate: {
          local.t = e.args.size() == 1 ? vector(0).c : std::array<TermId, 3>{scalar(0), scalar(1), scalar(2)};
          FrameFactor factor;
          factor.t = local.t;
          local.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{factor});
          break;
        }
        case TransformKind::RotX: local = rotation(0, scalar(0)); break;
        case TransformKind::RotY: local = rotation(1, scalar(0)); break;
        case TransformKind::RotZ: local = rotation(2, scalar(0)); break;
      }
      return compose(root_of(cx), local);
    }
    if (f == "sin") return SymScalar{ctx.sin(scalar(0))};
    if (f == "cos") return SymScalar{ctx.cos(scalar(0))};
    if (f == "tan") return SymScalar{ctx.tan(scalar(0))};
    if (f == "abs") return SymScalar{ctx.abs(scalar(0))};
    if (f == "sqrt") return SymScalar{ctx.sqrt(scalar(0))};
    if (f == "atan2") return SymScalar{ctx.atan2(scalar(0), scalar(1))};
    if (f == "min" || f == "max") {
      TermId v = scalar(0);
      for (std::size_t i = 1; i < e.args.size(); ++i) v = f == "min" ? ctx.min(v, scalar(i)) : ctx.max(v, scalar(i));
      return SymScalar{v};
    }
    if (f == "dist") {
      const SymPoint p = point(0);
      const SymPoint q = point(1);
      return SymScalar{ctx.sqrt(norm2({sub(p.c[0], q.c[0]), sub(p.c[1], q.c[1]), sub(p.c[2], q.c[2])}))};
    }
    if (f == "norm") return SymScalar{ctx.sqrt(norm2(vector(0).c))};
    if (f == "dot") return SymScalar{dot3(vector(0).c, vector(1).c)};
    if (f == "xcoord" || f == "ycoord" || f == "zcoord") {
      const SymPoint p = point(0);
      const SymFrame in = e.args.size() == 2 ? frame(1) : identity();
      return SymScalar{to_local_point(in, p.c)[f == "xcoord" ? 0 : f == "ycoord" ? 1 : 2]};
    }
    if (f == "point" || f == "vector") {
      const bool framed = e.args.size() == 4;
      const SymFrame in = framed ? frame(0) : default_of(cx);
      const std::size_t o = framed ? 1 : 0;
      const std::array<TermId, 3> local{scalar(o), scalar(o + 1), scalar(o + 2)};
      if (f == "point") return SymPoint{apply_point(in, local)};
      return SymVector{apply_linear(in, local)};
    }
    if (f == "origin") return SymPoint{frame(0).t};
    if (f == "xaxis" || f == "yaxis" || f == "zaxis") {
      const SymFrame in = frame(0);
      const std::size_t j = f == "xaxis" ? 0 : f == "yaxis" ? 1 : 2;
      return SymVector{{in.r[j], in.r[3 + j], in.r[6 + j]}};
    }
    if (f == "inside") {
      const SymPoint p = point(0);
      const SymValue shape = eval(arg(1), cx);
      const SymShape* s = std::get_if<SymShape>(&shape);
      if (!s) fail(m.info_, arg(1), "expected a shape");
      const std::optional<FormulaId> in = inside(p, *s);
      if (!in) fail(m.info_, e, "inside() of a hull has no symbolic form (it needs a convex-combination witness)");
      return SymBool{*in};
    }
    fail(m.info_, e, "unknown function '" + f + "'");
  }

  // The coordinates in `shape_frame` of a point(...) or vector(...) argument written in that same frame
  // (the default inside a shape): its arguments themselves, without the round trip R^T (R l + t - t),
  // whose terms would not cancel. nullopt when the argument is anything else.
  std::optional<std::array<TermId, 3>> direct_local(const Expr& a, const Ctx& in_shape, const SymFrame& shape_frame) {
    if (a.kind != ExprKind::Call || (a.text != "point" && a.text != "vector")) return std::nullopt;
    if (in_shape.process && in_shape.process->type->macros.count(a.text)) return std::nullopt;
    if (a.args.size() != 3 && a.args.size() != 4) return std::nullopt;
    const std::size_t o = a.args.size() == 4 ? 1 : 0;
    if (o == 1 && !same_frame(as_frame(eval(*a.args[0], in_shape), *a.args[0]), shape_frame)) return std::nullopt;
    std::array<TermId, 3> local{};
    for (std::size_t k = 0; k < 3; ++k) local[k] = as_scalar(eval(*a.args[o + k], in_shape), *a.args[o + k]);
    return local;
  }

  SymValue eval_shape(ShapeKind kind, const Expr& e, const Ctx& cx) {
    SymShape shape;
    shape.kind = kind;
    shape.frame = identity();
    if (kind == ShapeKind::Hull || kind == ShapeKind::Union) {
      for (const frontend::ExprPtr& a : e.args) {
        SymValue v = eval(*a, cx);
        if (SymShape* part = std::get_if<SymShape>(&v)) {
          shape.parts.push_back(std::move(*part));
        } else if (kind == ShapeKind::Hull) {
          shape.points.push_back(as_point(v, *a));
        } else {
          fail(m.info_, *a, "expected a shape");
        }
      }
      return shape;
    }
    if (e.args.empty()) fail(m.info_, e, "a shape needs its frame");
    shape.frame = as_frame(eval(*e.args[0], cx), *e.args[0]);
    Ctx in_shape = cx;
    in_shape.default_frame = shape.frame;
    for (std::size_t i = 1; i < e.args.size(); ++i) {
      if (const auto local = direct_local(*e.args[i], in_shape, shape.frame)) {
        shape.points.push_back(SymPoint{*local});
        continue;
      }
      const SymValue v = eval(*e.args[i], in_shape);
      if (const SymScalar* d = std::get_if<SymScalar>(&v)) {
        shape.scalars.push_back(d->t);
      } else if (const SymPoint* p = std::get_if<SymPoint>(&v)) {
        shape.points.push_back(SymPoint{to_local_point(shape.frame, p->c)});
      } else if (const SymVector* vec = std::get_if<SymVector>(&v)) {
        shape.points.push_back(SymPoint{to_local_vector(shape.frame, vec->c)});
      } else {
        fail(m.info_, *e.args[i], "expected a scalar, a point or a vector");
      }
    }
    return shape;
  }

  // ------------------------------------------------------------------ membership (shape_membership.cpp)
  TermId margin(const SymShape& s, std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : c(0); }
  static TermId at(const std::vector<TermId>& v, std::size_t i) {
    if (i >= v.size()) fail_unplaced("a shape with too few arguments");
    return v[i];
  }
  static const SymPoint& at(const std::vector<SymPoint>& v, std::size_t i) {
    if (i >= v.size()) fail_unplaced("a shape with too few arguments");
    return v[i];
  }
  // sqrt(q) <= r, without the square root: r >= 0 and q <= r^2 (q >= 0 is a sum of squares).
  FormulaId root_le(TermId q, TermId r) { return ctx.conj(ctx.le(c(0), r), ctx.le(q, sq(r))); }
  // sqrt(q) >= r: r <= 0 or r^2 <= q.
  FormulaId root_ge(TermId q, TermId r) { return ctx.disj(ctx.le(r, c(0)), ctx.le(sq(r), q)); }
  FormulaId between(TermId lo, TermId v, TermId hi) { return ctx.conj(ctx.le(lo, v), ctx.le(v, hi)); }

  // The angle of (x, y) about the z axis lies in [lo, hi] modulo 2 pi (a span below 2 pi), as half-planes:
  // a span up to pi is the intersection of the half-planes left of lo's ray and right of hi's ray; a
  // larger one is the complement of the open sector from hi to lo + 2 pi, which is such an intersection.
  FormulaId angle_within(TermId x, TermId y, TermId lo, TermId hi, bool wide) {
    const TermId cl = ctx.cos(lo), sl = ctx.sin(lo), ch = ctx.cos(hi), sh = ctx.sin(hi);
    const TermId left_of_lo = sub(mul(cl, y), mul(sl, x));   // u_lo x d
    const TermId right_of_hi = sub(mul(x, sh), mul(y, ch));  // d x u_hi
    if (!wide) return ctx.conj(ctx.le(c(0), left_of_lo), ctx.le(c(0), right_of_hi));
    return ctx.disj(ctx.le(c(0), left_of_lo), ctx.le(c(0), right_of_hi));
  }

  std::optional<FormulaId> inside(const SymPoint& p, const SymShape& s) {
    if (s.kind == ShapeKind::Hull) return std::nullopt;
    if (s.kind == ShapeKind::Union) {
      std::vector<FormulaId> parts;
      for (const SymShape& part : s.parts) {
        const std::optional<FormulaId> in = inside(p, part);
        if (!in) return std::nullopt;
        parts.push_back(*in);
      }
      return ctx.disj(std::move(parts));
    }
    const std::array<TermId, 3> v = to_local_point(s.frame, p.c);
    const TermId rho2 = add(sq(v[0]), sq(v[1]));
    switch (s.kind) {
      case ShapeKind::Box: {
        const SymPoint& ce = at(s.points, 0);
        const SymPoint& h = at(s.points, 1);
        std::vector<FormulaId> fs;
        for (std::size_t q = 0; q < 3; ++q) {
          fs.push_back(ctx.le(ctx.abs(sub(v[q], ce.c[q])), add(ctx.abs(h.c[q]), margin(s, q))));
        }
        return ctx.conj(std::move(fs));
      }
      case ShapeKind::BoxCorners: {
        const SymPoint& a = at(s.points, 0);
        const SymPoint& b = at(s.points, 1);
        std::vector<FormulaId> fs;
        const TermId half = c(2);
        for (std::size_t q = 0; q < 3; ++q) {
          const TermId centre = ctx.div(add(a.c[q], b.c[q]), half);
          const TermId extent = add(ctx.div(ctx.abs(sub(b.c[q], a.c[q])), half), margin(s, q));
          fs.push_back(ctx.le(ctx.abs(sub(v[q], centre)), extent));
        }
        return ctx.conj(std::move(fs));
      }
      case ShapeKind::Cylinder: {
        const TermId r = at(s.scalars, 0), h = at(s.scalars, 1), e = margin(s, 2);
        return ctx.conj({ctx.le(neg(e), v[2]), ctx.le(v[2], add(h, e)), root_le(rho2, add(r, e))});
      }
      case ShapeKind::Sphere: return root_le(norm2(v), at(s.scalars, 0));
      case ShapeKind::HalfSphere: return ctx.conj(root_le(norm2(v), at(s.scalars, 0)), ctx.le(c(0), v[2]));
      case ShapeKind::Capsule: {
        const TermId r = at(s.scalars, 0), h = at(s.scalars, 1);
        // std::clamp(z, min(0, h), max(0, h)) = min(max(z, lo), hi) since lo <= hi.
        const TermId z = ctx.min(ctx.max(v[2], ctx.min(c(0), h)), ctx.max(c(0), h));
        return root_le(norm2({v[0], v[1], sub(v[2], z)}), r);
      }
      case ShapeKind::HexPrism: {
        const TermId d1 = at(s.scalars, 0), d2 = at(s.scalars, 1), h = at(s.scalars, 2);
        std::vector<FormulaId> fs{ctx.le(c(0), v[2]), ctx.le(v[2], h)};
        for (int k = 0; k < 6; ++k) {
          const double angle = k * M_PI / 3;  // the membership code's own coefficients, as doubles
          const TermId lhs = add(mul(c(std::cos(angle)), v[0]), mul(c(std::sin(angle)), v[1]));
          fs.push_back(ctx.le(lhs, k % 2 == 0 ? d2 : d1));
        }
        return ctx.conj(std::move(fs));
      }
      case ShapeKind::Prism: {
        const TermId h = at(s.scalars, 0);
        // Either orientation: inside when no edge has v strictly on its other side, i.e. every cross
        // product is >= 0 or every one is <= 0 (in_polygon's sign rule).
        std::vector<FormulaId> left, right;
        const std::size_t n = s.points.size();
        for (std::size_t i = 0; i < n; ++i) {
          const auto& a = s.points[i].c;
          const auto& b = s.points[(i + 1) % n].c;
          const TermId cross = sub(mul(sub(b[0], a[0]), sub(v[1], a[1])), mul(sub(b[1], a[1]), sub(v[0], a[0])));
          left.push_back(ctx.le(c(0), cross));
          right.push_back(ctx.le(cross, c(0)));
        }
        return ctx.conj({ctx.le(c(0), v[2]), ctx.le(v[2], h), ctx.disj(ctx.conj(left), ctx.conj(right))});
      }
      case ShapeKind::Ring:
      case ShapeKind::Sector: {
        const TermId r1 = at(s.scalars, 0), r2 = at(s.scalars, 1), h = at(s.scalars, 2);
        const FormulaId ring = ctx.conj({between(c(0), v[2], h), root_ge(rho2, r1), root_le(rho2, r2)});
        if (s.kind == ShapeKind::Ring) return ring;
        const TermId a1 = at(s.scalars, 3), a2 = at(s.scalars, 4);
        const TermId lo = ctx.min(a1, a2), hi = ctx.max(a1, a2);
        const solver::TermNode& nl = ctx.term(lo);
        const solver::TermNode& nh = ctx.term(hi);
        if (nl.op == Op::Const && nh.op == Op::Const) {
          const double span = nh.value - nl.value;
          if (span >= 2 * M_PI) return ring;
          return ctx.conj(ring, angle_within(v[0], v[1], lo, hi, span > M_PI));
        }
        // Angles over the state: every case of the span, as formulas.
        const TermId span = sub(hi, lo);
        const FormulaId full = ctx.le(c(2 * M_PI), span);
        const FormulaId narrow = ctx.conj(ctx.le(span, c(M_PI)), angle_within(v[0], v[1], lo, hi, false));
        const FormulaId wide = ctx.conj({ctx.lt(c(M_PI), span), ctx.lt(span, c(2 * M_PI)),
                                         angle_within(v[0], v[1], lo, hi, true)});
        return ctx.conj(ring, ctx.disj({full, narrow, wide}));
      }
      case ShapeKind::Hull:
      case ShapeKind::Union: break;  // handled above
    }
    return std::nullopt;
  }
};

// ------------------------------------------------------------------ public API

namespace {
template <typename F>
auto guarded(frontend::Diagnostic* error, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const SymbolicError& e) {
    if (error) *error = e.diagnostic;
  } catch (const std::exception& e) {
    // The solver context's own checks (e.g. a non-finite constant) know no expression: no file, no place.
    if (error) *error = frontend::Diagnostic{frontend::Severity::Error, nullptr, {}, e.what()};
  }
  return std::nullopt;
}
}  // namespace

SymbolicModel::SymbolicModel(const frontend::ModelInfo& info, solver::Context& ctx) : info_(info), ctx_(ctx) {}

solver::TermId SymbolicModel::variable(const std::string& process, const std::string& var, Instant instant) {
  Impl impl(*this);
  return impl.variable(process, var, instant);
}

namespace {
void add_union_parts(const SymShape& s, std::vector<const SymShape*>& out) {
  if (s.kind != frontend::ShapeKind::Union) {
    out.push_back(&s);
    return;
  }
  for (const SymShape& p : s.parts) add_union_parts(p, out);
}
}  // namespace

std::vector<const SymShape*> union_parts(const SymShape& s) {
  std::vector<const SymShape*> out;
  add_union_parts(s, out);
  return out;
}

SymFrame world_frame(solver::Context& ctx) {
  SymFrame f;
  for (std::size_t i = 0; i < 9; ++i) f.r[i] = ctx.constant(i % 4 == 0 ? 1.0 : 0.0);
  for (auto& t : f.t) t = ctx.constant(0.0);
  f.chain = std::make_shared<const std::vector<FrameFactor>>();
  return f;
}

solver::TermId SymbolicModel::free_variable(const std::string& name, solver::Interval domain) {
  Impl impl(*this);
  return impl.find_or_make(name, domain);
}

std::optional<SymValue> SymbolicModel::evaluate(const Expr& expr, const std::string& process,
                                                frontend::Diagnostic* error,
                                                const std::map<std::string, SymValue>& bindings,
                                                const std::optional<SymFrame>& root_pose, StartReads start) {
  return guarded(error, [&]() -> std::optional<SymValue> {
    Impl impl(*this);
    Impl::Ctx cx;
    cx.bindings = &bindings;
    cx.start = start;
    if (!process.empty()) {
      cx.process = info_.process(process);
      if (!cx.process) fail_unplaced("unknown process '" + process + "'");
    } else {
      cx.root = root_pose ? *root_pose : impl.identity();
    }
    return impl.eval(expr, cx);
  });
}

std::optional<solver::FormulaId> SymbolicModel::invariant(const std::string& process, Instant instant,
                                                          frontend::Diagnostic* error) {
  return guarded(error, [&]() -> std::optional<solver::FormulaId> {
    Impl impl(*this);
    Impl::Ctx cx;
    cx.process = info_.process(process);
    if (!cx.process) fail_unplaced("unknown process '" + process + "'");
    cx.instant = instant;
    std::vector<solver::FormulaId> parts;
    for (const frontend::StateDecl* s : cx.process->type->states) {
      if (!s->lower || !s->upper) continue;
      const solver::TermId v = impl.variable(process, s->name.text, instant);
      const solver::TermId lo = impl.as_scalar(impl.eval(*s->lower, cx), *s->lower);
      const solver::TermId hi = impl.as_scalar(impl.eval(*s->upper, cx), *s->upper);
      parts.push_back(impl.between(lo, v, hi));
    }
    for (const Expr* inv : cx.process->type->invariants) parts.push_back(impl.as_bool(impl.eval(*inv, cx), *inv));
    return ctx_.conj(std::move(parts));
  });
}

std::optional<SymFrame> SymbolicModel::frame(const std::string& process, const std::string& frame,
                                             frontend::Diagnostic* error) {
  return guarded(error, [&]() -> std::optional<SymFrame> {
    Impl impl(*this);
    if (!info_.process(process)) fail_unplaced("unknown process '" + process + "'");
    return impl.process_frame(process, frame, Instant::Current);
  });
}

std::optional<solver::FormulaId> SymbolicModel::inside(const SymPoint& p, const SymShape& s) {
  frontend::Diagnostic ignored;  // nullopt says it all: a hull has no membership formula
  return guarded(&ignored, [&]() -> std::optional<solver::FormulaId> {
    Impl impl(*this);
    return impl.inside(p, s);
  });
}

}  // namespace pgcd::geometry
