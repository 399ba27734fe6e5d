#include "pgcd/geometry/witness_recheck.h"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "pgcd/checker/motion_paths.h"
#include "pgcd/frontend/program_names.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/hull_membership.h"

namespace pgcd::geometry {

using frontend::Expr;
using frontend::FootprintRole;
using frontend::MotionDecl;
using frontend::ResolvedProcess;

namespace {

enum class Phase { Pre, Inv, Post, Initial, Abstraction };

Phase phase_of(VcKind kind) {
  switch (kind) {
    case VcKind::Abstraction: return Phase::Abstraction;
    case VcKind::Initial: return Phase::Initial;
    case VcKind::Precondition:
    case VcKind::PreContainment:
    case VcKind::PreCollision: return Phase::Pre;
    case VcKind::InvSat:
    case VcKind::InvContainment:
    case VcKind::InvCollision: return Phase::Inv;
    case VcKind::PostSat:
    case VcKind::PostImpliesNext:
    case VcKind::PostContainment:
    case VcKind::PostCollision: return Phase::Post;
  }
  return Phase::Pre;
}

// A witness judged by the numeric evaluator. `fail` is set by the first check that does not hold.
class Recheck {
 public:
  Recheck(const frontend::ModelInfo& info, const VcSet& set, const Vc& vc, const VcWitness& w, double eps)
      : info_(info), set_(set), vc_(vc), eps_(eps), phase_(phase_of(vc.kind)) {
    const auto& vars = set.ctx->variables();
    for (std::size_t i = 0; i < vars.size() && i < w.values.size(); ++i) values_[vars[i].name] = w.values[i];
    if (phase_ == Phase::Pre || phase_ == Phase::Inv || phase_ == Phase::Post) combination_ = &set.combinations.at(vc.combination);
    build_states();
  }

  // The first check that fails ("" when all hold); `skipped` collects what could not be judged.
  std::string run(const std::optional<Point3>& point, std::set<std::string>& skipped) {
    skipped_ = &skipped;
    hypotheses();
    if (!failure_.empty()) return failure_;
    switch (vc_shape(vc_.kind)) {
      case VcShape::Implication: goal(); break;
      case VcShape::Disjoint:
      case VcShape::Contained:
        if (!point) skipped.insert("the witness has no point");
        else footprints(*point);
        break;
      case VcShape::Satisfiable: break;
    }
    return failure_;
  }

 private:
  double value(const std::string& name) const {
    const auto it = values_.find(name);
    return it == values_.end() ? 0.0 : it->second;
  }

  // The state the VC speaks of and the round's start state, from the witness's variables: in the inv
  // and post phases what the round's motions do not modify is its start value (vc.h).
  void build_states() {
    std::set<std::string> modified;
    if (combination_ && phase_ != Phase::Pre) {
      for (const checker::ComboEntry& e : *combination_) {
        const ResolvedProcess* p = info_.process(e.process);
        if (!p || !e.motion) continue;
        const auto m = p->type->motions.find(*e.motion);
        if (m == p->type->motions.end()) continue;
        for (const std::string& v : frontend::modified_states(*p->type, *m->second)) modified.insert(e.process + "." + v);
      }
    }
    for (const ResolvedProcess& p : info_.processes) {
      const std::string& name = p.decl->name.text;
      auto add = [&](const std::string& var, bool free_in_round) {
        const std::string key = name + "." + var;
        const bool own_value = phase_ == Phase::Pre || phase_ == Phase::Initial || phase_ == Phase::Abstraction ||
                               free_in_round || modified.count(key);
        current_[key] = value(own_value ? key : key + "@start");
        start_[key] = value(key + "@start");
      };
      for (const frontend::StateDecl* s : p.type->states) add(s->name.text, false);
      for (const frontend::Name* in : p.type->inputs) add(in->text, true);
    }
    if (phase_ == Phase::Pre) start_ = current_;  // the round starts at the pre state
    // SEMANTICS §3 "Durations": a motion that started in an earlier step reads start(v) at its own
    // start, the copies "P.v@mstart(P)" of the VC generator.
    if (combination_) {
      for (const checker::ComboEntry& e : *combination_) {
        const ResolvedProcess* p = info_.process(e.process);
        if (!p || !e.motion || e.starts) continue;
        StateValues& ms = motion_start_[e.process];
        ms = start_;
        for (const frontend::StateDecl* st : p->type->states) {
          const std::string key = e.process + "." + st->name.text;
          ms[key] = value(key + "@mstart(" + e.process + ")");
        }
      }
    }
  }

  // Where start(v) reads for `process`'s motion: its own start when it started in an earlier step.
  const StateValues& start_of(const std::string& process) const {
    const auto it = motion_start_.find(process);
    return it == motion_start_.end() ? start_ : it->second;
  }

  void fail(std::string what) {
    if (failure_.empty()) failure_ = std::move(what);
  }

  std::optional<Value> evaluate(const Expr& e, const std::string& process, bool with_start,
                                const std::map<std::string, Value>& bindings, double tolerance,
                                const Eigen::Isometry3d& root = Eigen::Isometry3d::Identity()) {
    ModelEvaluator ev(info_, current_);
    ev.set_equality_tolerance(tolerance);
    if (with_start) ev.set_start_state(start_of(process));
    frontend::Diagnostic err;
    auto v = ev.evaluate(e, process, &err, bindings, root);
    if (!v) skipped_->insert("an expression the evaluator cannot compute (" + frontend::located_message(err) + ")");
    return v;
  }

  // Whether formula `e` holds; nullopt when it cannot be judged. `at_start`: evaluated at the round's
  // start state (an annotation assumed there).
  std::optional<bool> holds(const Expr& e, const std::string& process, bool at_start, bool motion_start,
                            const std::map<std::string, Value>& bindings = {}) {
    const StateValues saved = current_;
    if (at_start) current_ = start_;
    auto v = evaluate(e, process, motion_start, bindings, eps_);
    current_ = saved;
    if (!v) return std::nullopt;
    if (const bool* b = std::get_if<bool>(&*v)) return *b;
    return std::nullopt;
  }

  static const Expr* annotation(const ResolvedProcess& p, const std::optional<std::string>& label) {
    return label ? frontend::annotation_at(p, *label) : nullptr;
  }

  // The process's invariants and state ranges at the VC's state (and at the start, for inv and post).
  void invariants(const ResolvedProcess& p) {
    const std::string& name = p.decl->name.text;
    for (const bool at_start : {false, true}) {
      if (at_start && (phase_ == Phase::Pre || phase_ == Phase::Initial || phase_ == Phase::Abstraction)) continue;
      const StateValues& state = at_start ? start_ : current_;
      const char* when = at_start ? " at the round's start" : "";
      for (const frontend::StateDecl* s : p.type->states) {
        if (!s->lower || !s->upper) continue;
        const auto lo = evaluate(*s->lower, name, false, {}, 0);
        const auto hi = evaluate(*s->upper, name, false, {}, 0);
        const double* l = lo ? std::get_if<double>(&*lo) : nullptr;
        const double* h = hi ? std::get_if<double>(&*hi) : nullptr;
        const double v = state.at(name + "." + s->name.text);
        if (l && h && !(std::min(*l, *h) <= v && v <= std::max(*l, *h))) {
          fail(name + "." + s->name.text + " = " + std::to_string(v) + " is outside its range" + when);
        }
      }
      for (const Expr* inv : p.type->invariants) {
        if (holds(*inv, name, at_start, false) == false) fail("an invariant of " + name + " is false" + when);
      }
    }
  }

  // Motion parameters at the motion's start, as the VC generator binds them (vc_generation.cpp bind()).
  std::optional<std::map<std::string, Value>> bindings(const ResolvedProcess& p, const MotionDecl& m,
                                                        const checker::ComboEntry& e) {
    std::map<std::string, Value> b;
    ModelEvaluator ev(info_, start_);
    std::size_t k = 0;
    for (std::size_t i = 0; i < m.params.size(); ++i) {
      const frontend::MotionParam& param = m.params[i];
      const checker::ArgFrame f = i < e.arg_frames.size() ? e.arg_frames[i] : checker::ArgFrame{1, {}};
      const std::size_t width = param.sort == frontend::Sort::Scalar ? 1 : 3;
      if (f.width != width || k + width > e.args.size()) return std::nullopt;
      for (std::size_t c = 0; c < width; ++c) {
        if (!e.args[k + c]) return std::nullopt;
      }
      if (width == 1) {
        b[param.name.text] = *e.args[k];
        k += 1;
        continue;
      }
      const Eigen::Vector3d local(*e.args[k], *e.args[k + 1], *e.args[k + 2]);
      k += 3;
      frontend::Diagnostic err;  // unused: a point argument without a frame leaves the witness unjudged
      std::optional<Eigen::Isometry3d> frame = Eigen::Isometry3d::Identity();
      if (!f.process.empty()) frame = ev.frame(f.process, std::string(frontend::kRootFrame), &err);
      else if (!(param.frame && param.frame->text == frontend::kWorldFrame))
        frame = ev.frame(p.decl->name.text, param.frame ? param.frame->text : std::string(frontend::kRootFrame), &err);
      if (!frame) return std::nullopt;
      if (param.sort == frontend::Sort::Point) b[param.name.text] = PointValue{*frame * local};
      else b[param.name.text] = VectorValue{frame->linear() * local};
    }
    return b;
  }

  void hypotheses() {
    if (phase_ == Phase::Abstraction || phase_ == Phase::Initial) {
      for (const ResolvedProcess& p : info_.processes) {
        if (phase_ == Phase::Initial || p.decl->name.text == vc_.first) invariants(p);
      }
      if (phase_ == Phase::Initial) initial_values();
      return;
    }
    for (const checker::ComboEntry& e : *combination_) {
      const ResolvedProcess* p = info_.process(e.process);
      if (!p) continue;
      invariants(*p);
      if (!e.motion) {
        parked(*p, e);
        continue;
      }
      if (!e.starts) {
        in_progress(*p, e);
      } else if (const Expr* a = annotation(*p, e.label)) {
        if (holds(*a, e.process, true, false) == false) fail("the annotation of " + *e.label + " is false at the round's start");
      }
      if (phase_ == Phase::Pre) continue;
      const MotionDecl& m = *p->type->motions.at(*e.motion);
      // A motion that goes on after the step is under its inv at the step's end.
      const Expr* f = phase_ == Phase::Inv || !e.ends ? m.inv.get() : m.post.get();
      if (!f) continue;
      const auto b = bindings(*p, m, e);
      if (!b) {
        skipped_->insert("the " + std::string(phase_ == Phase::Inv ? "inv" : "post") + " of " + *e.motion + " (arguments not known)");
        continue;
      }
      if (holds(*f, e.process, false, true, *b) == false) {
        fail(std::string("the ") + (phase_ == Phase::Inv ? "inv" : "post") + " of " + *e.motion + " for " + e.process + " is false");
      }
    }
  }

  // A motion in progress at the step's start (vc_generation.cpp in_progress_state): what it does not
  // modify kept its value from the motion's start, the process's invariants held at that start, and
  // the motion's inv holds at the step's start with start(v) read at the motion's start.
  void in_progress(const ResolvedProcess& p, const checker::ComboEntry& e) {
    const std::string& name = p.decl->name.text;
    const StateValues& ms = start_of(name);
    const MotionDecl& m = *p.type->motions.at(*e.motion);
    std::set<std::string> modifies;
    for (const std::string& v : frontend::modified_states(*p.type, m)) modifies.insert(v);
    for (const frontend::StateDecl* st : p.type->states) {
      if (modifies.count(st->name.text)) continue;
      const std::string key = name + "." + st->name.text;
      const double a = start_.at(key), b = ms.at(key);
      if (!(std::fabs(a - b) <= eps_ + 1e-9 * (1 + std::fabs(a))))
        fail(key + " changed while " + *e.motion + ", which does not modify it, was in progress");
    }
    const StateValues saved = start_;
    start_ = ms;  // the invariants at the motion's own start
    for (const Expr* inv : p.type->invariants)
      if (holds(*inv, name, true, false) == false) fail("an invariant of " + name + " is false at the start of " + *e.motion);
    start_ = saved;
    if (m.inv) {
      const auto b = bindings(p, m, e);
      if (!b) skipped_->insert("the inv of " + *e.motion + " in progress (arguments not known)");
      else if (holds(*m.inv, name, true, true, *b) == false)
        fail("the inv of " + *e.motion + " in progress is false at the step's start");
    }
    // The annotation at the motion's start, with the other processes' values then.
    if (const Expr* a = annotation(p, e.label)) {
      start_ = elsewhere(ms, name, "mstart(" + name + ")");
      const auto h = holds(*a, name, true, false);
      start_ = saved;
      if (h == false) fail("the annotation of " + *e.label + " was false when " + name + "'s motion started");
    }
  }

  // `base` with the other processes' variables at another moment (vc_generation.cpp elsewhere_then): the
  // witness's copies "Q.v@TAG" where the VC has them (only those that its formula reads; the others play
  // no part). The copies satisfied their processes' invariants then.
  StateValues elsewhere(const StateValues& base, const std::string& own, const std::string& tag) {
    StateValues then = base;
    std::set<std::string> copied;
    for (auto& [key, v] : then) {
      if (key.rfind(own + ".", 0) == 0) continue;
      const auto it = values_.find(key + "@" + tag);
      if (it == values_.end()) continue;
      v = it->second;
      copied.insert(key.substr(0, key.find('.')));
    }
    const StateValues saved = start_;
    start_ = then;
    for (const std::string& q : copied) {
      const ResolvedProcess* qp = info_.process(q);
      if (!qp) continue;
      for (const Expr* inv : qp->type->invariants)
        if (holds(*inv, q, true, false) == false) fail("an invariant of " + q + " is false at " + tag);
    }
    start_ = saved;
    return then;
  }

  // A parked process (vc_generation.cpp parked_state), at the step's start: never moved, it is at its
  // initial values; otherwise what its last motion does not modify kept its value from that motion's
  // start ("P.v@before"), its invariants held then, and the motion's post holds now with start(v) read
  // then. The annotation then and the post read other processes at copies the witness does not give:
  // judged when they hold with those processes' step-start values, else named as skipped.
  void parked(const ResolvedProcess& p, const checker::ComboEntry& e) {
    const std::string& name = p.decl->name.text;
    auto close = [&](double a, double b) { return std::fabs(a - b) <= eps_ + 1e-9 * (1 + std::fabs(a)); };
    if (e.loc.line == 0) {
      if (!p.initial) return;
      for (const frontend::Assignment& a : p.initial->values) {
        const auto v = evaluate(*a.value, name, false, {}, 0);
        const double* d = v ? std::get_if<double>(&*v) : nullptr;
        const std::string key = name + "." + a.var.text;
        if (d && start_.count(key) && !close(start_.at(key), *d))
          fail(key + " of parked " + name + " (never moved) is not its initial value");
      }
      return;
    }
    const auto st = p.program ? checker::motion_statement(*p.program, e.loc) : std::nullopt;
    const auto it = st ? p.type->motions.find(st->motion) : p.type->motions.end();
    if (it == p.type->motions.end()) {
      skipped_->insert("the last motion of parked " + name);
      return;
    }
    const MotionDecl& m = *it->second;
    StateValues before = start_;
    for (const frontend::StateDecl* s : p.type->states) {
      const std::string key = name + "." + s->name.text;
      before[key] = value(key + "@before");
    }
    std::set<std::string> modifies;
    for (const std::string& v : frontend::modified_states(*p.type, m)) modifies.insert(v);
    for (const frontend::StateDecl* s : p.type->states) {
      const std::string key = name + "." + s->name.text;
      if (!modifies.count(s->name.text) && !close(start_.at(key), before.at(key)))
        fail(key + " of parked " + name + " is not where its last motion " + m.name.text + " left it");
    }
    const StateValues saved = start_;
    start_ = before;
    for (const Expr* inv : p.type->invariants)
      if (holds(*inv, name, true, false) == false) fail("an invariant of parked " + name + " is false at its last motion's start");
    if (const Expr* a = annotation(p, e.label)) {
      start_ = elsewhere(before, name, "before(" + name + ")");
      if (holds(*a, name, true, false) == false)
        fail("the annotation of " + *e.label + " was false when parked " + name + "'s last motion started");
    }
    start_ = saved;
    if (!m.post) return;
    // The post's arguments: literal numbers only, as the VC generator binds them (literal_args).
    std::map<std::string, Value> b;
    for (std::size_t i = 0; i < m.params.size(); ++i) {
      const Expr* arg = i < st->args.size() ? st->args[i] : nullptr;
      double sign = 1;
      if (arg && arg->kind == frontend::ExprKind::Unary && arg->unary_op == frontend::UnaryOp::Neg) {
        sign = -1;
        arg = arg->args[0].get();
      }
      if (!arg || arg->kind != frontend::ExprKind::Number || m.params[i].sort != frontend::Sort::Scalar) {
        skipped_->insert("the post of parked " + name + "'s last motion (arguments not known)");
        return;
      }
      b[m.params[i].name.text] = sign * arg->number;
    }
    const StateValues saved_ms = motion_start_.count(name) ? motion_start_.at(name) : StateValues{};
    const bool had_ms = motion_start_.count(name) > 0;
    // start(v) in the post reads the last motion's start; the other processes are as they were when it ended.
    motion_start_[name] = before;
    const StateValues saved_start = start_;
    start_ = elsewhere(start_, name, "end(" + name + ")");
    const auto h = holds(*m.post, name, true, true, b);
    start_ = saved_start;
    if (had_ms) motion_start_[name] = saved_ms;
    else motion_start_.erase(name);
    if (h == false) fail("the post of parked " + name + "'s last motion is false");
  }

  void initial_values() {
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.initial) continue;
      for (const frontend::Assignment& a : p.initial->values) {
        const auto v = evaluate(*a.value, p.decl->name.text, false, {}, 0);
        const double* d = v ? std::get_if<double>(&*v) : nullptr;
        const std::string key = p.decl->name.text + "." + a.var.text;
        if (d && *d != current_[key]) fail(key + " is not its initial value");
      }
    }
  }

  // The label a post-implies-next or initial VC proves: its id's last part ("c3/post-implies-next/C/C2#2").
  std::string target_label() const {
    std::string label = vc_.id.substr(vc_.id.rfind('/') + 1);
    return label.substr(0, label.find('#'));
  }

  // The branches the path to the VC's target takes (SEMANTICS §2 and §3): each condition, evaluated at
  // the state after the round (or the initial state), has the value the path needs. A condition that
  // reads program data (a local, a payload) is not in the witness and is named as skipped.
  void branches() {
    for (const checker::PathCondition& c : vc_.path) {
      const auto v = program_value(*c.cond);
      if (!v) {
        skipped_->insert("a branch condition on program data (line " + std::to_string(c.cond->range.begin.line) + ")");
        continue;
      }
      const bool truth = std::isnan(*v) || *v != 0;  // a number is true when nonzero (NaN is nonzero)
      if (truth != c.value) {
        fail("the branch at line " + std::to_string(c.cond->range.begin.line) + " is " + (truth ? "true" : "false") +
             " there, not " + (c.value ? "true" : "false"));
      }
    }
  }

  // `name` as a program reads it (SEMANTICS §2): a physical variable's value at the VC's state.
  std::optional<double> physical(const std::string& name) const {
    const auto p = frontend::physical_name(info_, name);
    if (!p) return std::nullopt;
    return current_.at(p->process + "." + p->var);
  }

  // A program expression of numbers, booleans (1 and 0) and physical state at the VC's state, in
  // doubles as the program computes it; equalities within eps as the VCs read them. nullopt when it
  // reads anything the witness does not give.
  std::optional<double> program_value(const Expr& e) const {
    using frontend::BinaryOp;
    using frontend::ExprKind;
    switch (e.kind) {
      case ExprKind::Number: return e.number;
      case ExprKind::Bool: return e.boolean ? 1.0 : 0.0;
      case ExprKind::Ident: return physical(e.text);
      case ExprKind::Unary: {
        const auto a = program_value(*e.args[0]);
        if (!a) return std::nullopt;
        if (e.unary_op == frontend::UnaryOp::Neg) return -*a;
        return (std::isnan(*a) || *a != 0) ? 0.0 : 1.0;
      }
      case ExprKind::Binary: {
        const auto a = program_value(*e.args[0]);
        const auto b = program_value(*e.args[1]);
        if (!a || !b) return std::nullopt;
        const auto truth = [](double x) { return std::isnan(x) || x != 0; };
        switch (e.binary_op) {
          case BinaryOp::Add: return *a + *b;
          case BinaryOp::Sub: return *a - *b;
          case BinaryOp::Mul: return *a * *b;
          case BinaryOp::Div: return *a / *b;
          case BinaryOp::Pow: return std::pow(*a, *b);
          case BinaryOp::Mod: return std::nullopt;
          case BinaryOp::Lt: return *a < *b ? 1.0 : 0.0;
          case BinaryOp::Le: return *a <= *b ? 1.0 : 0.0;
          case BinaryOp::Gt: return *a > *b ? 1.0 : 0.0;
          case BinaryOp::Ge: return *a >= *b ? 1.0 : 0.0;
          case BinaryOp::Eq: return std::fabs(*a - *b) <= eps_ ? 1.0 : 0.0;
          case BinaryOp::Ne: return std::fabs(*a - *b) > eps_ ? 1.0 : 0.0;
          case BinaryOp::And: return truth(*a) && truth(*b) ? 1.0 : 0.0;
          case BinaryOp::Or: return truth(*a) || truth(*b) ? 1.0 : 0.0;
        }
        return std::nullopt;
      }
      case ExprKind::Call: {
        std::vector<double> xs;
        for (const frontend::ExprPtr& a : e.args) {
          const auto v = program_value(*a);
          if (!v) return std::nullopt;
          xs.push_back(*v);
        }
        if (xs.size() == 1) {
          if (e.text == "sqrt") return std::sqrt(xs[0]);
          if (e.text == "sin") return std::sin(xs[0]);
          if (e.text == "cos") return std::cos(xs[0]);
          if (e.text == "tan") return std::tan(xs[0]);
          if (e.text == "abs") return std::fabs(xs[0]);
        }
        if (xs.size() == 2 && e.text == "atan2") return std::atan2(xs[0], xs[1]);
        return std::nullopt;
      }
      default: return std::nullopt;
    }
  }

  void goal() {
    const ResolvedProcess* p = info_.process(vc_.first);
    if (!p) return;
    branches();
    const Expr* g = nullptr;
    std::map<std::string, Value> b;
    if (vc_.kind == VcKind::Precondition) {
      for (const checker::ComboEntry& e : *combination_) {
        if (e.process != vc_.first || !e.motion) continue;
        const MotionDecl& m = *p->type->motions.at(*e.motion);
        g = m.pre.get();
        const auto bound = bindings(*p, m, e);
        if (!bound) {
          skipped_->insert("the precondition (arguments not known)");
          return;
        }
        b = *bound;
      }
    } else {
      g = annotation(*p, target_label());
    }
    if (!g) return;
    const auto h = holds(*g, vc_.first, false, false, b);
    if (h == true) fail("the goal holds at the witness");
  }

  // The footprint of `component` in this VC at the witness state; nullopt when it cannot be placed.
  std::optional<PlacedShape> footprint(const std::string& component, bool own) {
    for (const frontend::ObstacleDecl* o : info_.obstacles) {
      if (o->name.text != component) continue;
      ModelEvaluator ev(info_, current_);
      frontend::Diagnostic err;  // unused: an obstacle that cannot be placed has no footprint here
      std::optional<Eigen::Isometry3d> root = Eigen::Isometry3d::Identity();
      if (o->place.component) {
        root = ev.frame(o->place.component->text, o->place.mount ? o->place.mount->text : std::string(frontend::kRootFrame), &err);
      } else if (o->place.mount) {
        root = ev.world_mount(o->place.mount->text, &err);
      }
      if (!root) return std::nullopt;
      const auto v = evaluate(*o->shape, "", false, {}, 0, *root);
      if (!v || !std::holds_alternative<PlacedShape>(*v)) return std::nullopt;
      return std::get<PlacedShape>(*v);
    }
    const ResolvedProcess* p = info_.process(component);
    if (!p) return std::nullopt;
    const Expr* expr = nullptr;
    std::map<std::string, Value> b;
    bool with_start = false;
    if (vc_.kind == VcKind::Abstraction) {
      expr = own ? p->type->own->shape.get() : p->type->abstract->shape.get();
    } else {
      const auto e = std::find_if(combination_->begin(), combination_->end(),
                                  [&](const checker::ComboEntry& x) { return x.process == component; });
      if (e == combination_->end()) return std::nullopt;
      if (own || !e->motion) {
        expr = p->type->own ? p->type->own->shape.get() : nullptr;  // a parked process: its own footprint
      } else {
        const MotionDecl& m = *p->type->motions.at(*e->motion);
        FootprintRole role = phase_ == Phase::Pre ? FootprintRole::Pre : phase_ == Phase::Inv ? FootprintRole::Inv : FootprintRole::Post;
        // A motion in progress at a step's boundary occupies its inv footprint there (vc_generation.cpp).
        if ((role == FootprintRole::Pre && !e->starts) || (role == FootprintRole::Post && !e->ends)) role = FootprintRole::Inv;
        expr = frontend::motion_footprint(m, role);
        if (!expr) expr = p->type->abstract ? p->type->abstract->shape.get() : p->type->own->shape.get();
        const auto bound = bindings(*p, m, *e);
        if (!bound) return std::nullopt;
        b = *bound;
        with_start = phase_ != Phase::Pre || !e->starts;
      }
    }
    if (!expr) return std::nullopt;
    const auto v = evaluate(*expr, component, with_start, b, 0);
    if (!v || !std::holds_alternative<PlacedShape>(*v)) return std::nullopt;
    return std::get<PlacedShape>(*v);
  }

  void footprints(const Point3& witness_point) {
    Eigen::Vector3d point(witness_point[0], witness_point[1], witness_point[2]);
    if (vc_.kind == VcKind::Abstraction) {
      // Compared in the process's own frame: its ancestors' state does not matter; the evaluator places
      // both footprints in the world at the witness's values, so the point moves along.
      ModelEvaluator ev(info_, current_);
      frontend::Diagnostic err;
      const auto root = ev.frame(vc_.first, std::string(frontend::kRootFrame), &err);
      if (!root) {
        skipped_->insert("the footprints (no root frame: " + frontend::located_message(err) + ")");
        return;
      }
      point = *root * point;
    }
    const bool contained = vc_shape(vc_.kind) == VcShape::Contained;
    const auto a = footprint(vc_.first, contained);
    const auto b = footprint(vc_.second, false);
    if (!a || !b) {
      skipped_->insert("the footprints (not placed)");
      return;
    }
    // Touching footprints collide only deeper than eps: the six neighbours at eps are inside both too.
    std::vector<Eigen::Vector3d> probes{point};
    if (vc_.touching && !contained) {
      for (int axis = 0; axis < 3; ++axis) {
        for (const double d : {-eps_, eps_}) {
          Eigen::Vector3d q = point;
          q[axis] += d;
          probes.push_back(q);
        }
      }
    }
    for (const Eigen::Vector3d& q : probes) {
      // A hull is judged by hull_membership.h: certified, or undecided (near its boundary, an unreadable part).
      const auto in_a = membership(*a, q);
      const auto in_b = membership(*b, q);
      if (!in_a || !in_b) {
        skipped_->insert("the witness point (its membership in a hull is undecided there)");
        return;
      }
      if (!*in_a) fail("the witness point is not in " + vc_.first + "'s footprint");
      if (contained && *in_b) fail("the witness point is inside the outer footprint");
      if (!contained && !*in_b) fail("the witness point is not in " + vc_.second + "'s footprint");
      if (contained) break;
    }
  }

  const frontend::ModelInfo& info_;
  const VcSet& set_;
  const Vc& vc_;
  double eps_;
  Phase phase_;
  const checker::Combination* combination_ = nullptr;
  std::map<std::string, double> values_;
  StateValues current_, start_;
  std::map<std::string, StateValues> motion_start_;  // per process whose motion started in an earlier step
  std::set<std::string>* skipped_ = nullptr;
  std::string failure_;
};

}  // namespace

void recheck_witnesses(const frontend::ModelInfo& info, const VcSet& set, std::vector<VcResult>& results, double eps) {
  for (std::size_t i = 0; i < set.vcs.size(); ++i) {
    VcResult& r = results[i];
    const Vc& vc = set.vcs[i];
    if (r.verdict != VcVerdict::Refuted || !r.witness || vc_shape(vc.kind) == VcShape::Satisfiable) continue;
    std::set<std::string> skipped;
    Recheck check(info, set, vc, *r.witness, eps);
    const std::string failure = check.run(r.witness->point, skipped);
    if (!failure.empty()) {
      r.verdict = VcVerdict::Unknown;
      r.how = "the witness failed the independent re-check (" + failure + "): no refutation; it was: " + r.how;
      continue;
    }
    r.how += "; re-checked by the numeric evaluator";
    if (!skipped.empty()) {
      std::string list;
      for (const std::string& s : skipped) list += (list.empty() ? "" : ", ") + s;
      r.how += " (not re-checked there: " + list + ")";
    }
  }
}

}  // namespace pgcd::geometry
