// Generation of the VCs of SEMANTICS §5 (see vc.h for the naming of states and the frame rule).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "pgcd/checker/motion_paths.h"
#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/vc.h"
#include "program_condition.h"
#include "substitution.h"

namespace pgcd::geometry {

using frontend::Expr;
using frontend::FootprintRole;
using frontend::MotionDecl;
using frontend::ResolvedProcess;
using solver::FormulaId;
using solver::TermId;

const char* vc_kind_name(VcKind kind) {
  switch (kind) {
    case VcKind::Abstraction: return "abstraction";
    case VcKind::Precondition: return "precondition";
    case VcKind::PreContainment: return "pre-containment";
    case VcKind::PreCollision: return "pre-collision";
    case VcKind::InvSat: return "inv-sat";
    case VcKind::InvContainment: return "inv-containment";
    case VcKind::InvCollision: return "inv-collision";
    case VcKind::PostSat: return "post-sat";
    case VcKind::PostImpliesNext: return "post-implies-next";
    case VcKind::PostContainment: return "post-containment";
    case VcKind::PostCollision: return "post-collision";
    case VcKind::Initial: return "initial";
  }
  return "?";
}

VcShape vc_shape(VcKind kind) {
  switch (kind) {
    case VcKind::Precondition:
    case VcKind::PostImpliesNext:
    case VcKind::Initial: return VcShape::Implication;
    case VcKind::InvSat:
    case VcKind::PostSat: return VcShape::Satisfiable;
    case VcKind::PreCollision:
    case VcKind::InvCollision:
    case VcKind::PostCollision: return VcShape::Disjoint;
    case VcKind::Abstraction:
    case VcKind::PreContainment:
    case VcKind::InvContainment:
    case VcKind::PostContainment: return VcShape::Contained;
  }
  return VcShape::Implication;
}

namespace {

// A footprint VC's shapes and their membership formulas at the footprint point (-1 for a hull: its VCs
// are decided by enclosures only, and have no witness search).
void set_footprints(Vc& vc, const SymPoint& point, SymShape a, SymShape b, FormulaId in_a, FormulaId in_b) {
  if (in_a < 0 || in_b < 0) vc.note = "a hull footprint has no membership formula: decided by enclosures only";
  vc.point = point;
  vc.in_a = in_a;
  vc.in_b = in_b;
  vc.a = std::move(a);
  vc.b = std::move(b);
}

std::string entry_text(const checker::ComboEntry& e) {
  if (!e.motion) {
    if (e.loc.line == 0) return e.process + ": parked (never moved)";
    return e.process + ": parked after " + (e.label ? *e.label : std::to_string(e.loc.line) + ":" + std::to_string(e.loc.col));
  }
  return (e.label ? *e.label : e.process) + ": " + *e.motion;
}

// "c3" for the third combination (built by appending: GCC 12 warns falsely on "c" + std::to_string()).
std::string combo_tag(std::size_t k) {
  std::string tag = "c";
  tag += std::to_string(k + 1);
  return tag;
}

// A statement's place in its program (the paths' locations carry no file name).
std::string where(const checker::StmtLocation& loc) {
  return "line " + std::to_string(loc.line) + ":" + std::to_string(loc.col);
}

// The receives a zero-time path passed before any round of their waiting motion, as a note's tail.
std::string through_text(const checker::MotionTarget& t) {
  std::string out;
  for (const checker::StmtLocation& r : t.through)
    out += (out.empty() ? " through the receive at " : ", ") + where(r);
  return out.empty() ? out : out + " (a message taken before any round)";
}

// A combination entry's argument values (checker::ComboEntry::args and arg_frames).
struct ArgValues {
  std::vector<std::optional<double>> values;
  std::vector<checker::ArgFrame> frames;
};

// One process's part in a round: what it runs and the formulas that describe it.
struct Part {
  const ResolvedProcess* process = nullptr;
  std::string name;
  bool moving = false;           // false: parked
  const MotionDecl* motion = nullptr;  // the motion of the round (moving) or the last one (parked)
  std::map<std::string, SymValue> bindings;        // at the start of the round (pre phase)
  std::map<std::string, SymValue> start_bindings;  // the same for the inv and post phases
  std::optional<std::string> label;
  std::set<std::string> modifies;      // state variables the round's motion may change (moving only)
  // SEMANTICS §3 "Durations": the motion starts in this step (pre, annotation) and ends at its end
  // (post). A motion that started earlier reads start(v) at copies of its start ("P.v@mstart(P)"):
  // `motion_start` maps P's step-start variables to them.
  bool starts = true;
  bool ends = true;
  std::map<int, TermId> motion_start;
};

class Generator {
 public:
  Generator(const frontend::ModelInfo& info, const checker::CheckResult& comm, double eps, VcSet& out)
      : info_(info), comm_(comm), out_(out), eps_(eps) {
    out_.ctx = std::make_unique<solver::Context>();
    out_.model = std::make_unique<SymbolicModel>(info, *out_.ctx);
    ctx_ = out_.ctx.get();
    model_ = out_.model.get();
    // Unbounded: the discharge derives the point's domain from the footprints' enclosures.
    const solver::Interval space = solver::Interval::entire();
    point_.c = {model_->free_variable("p.x", space), model_->free_variable("p.y", space),
                model_->free_variable("p.z", space)};
    out_.point = point_;
  }

  void run() {
    for (const std::size_t k : comm_.discovery_order) out_.combinations.push_back(comm_.combinations[k]);
    if (out_.combinations.size() != comm_.combinations.size()) out_.combinations = comm_.combinations;
    load_obstacles();
    for (const ResolvedProcess& p : info_.processes) {
      if (auto own = shape(own_fp(p), p.decl->name.text)) out_.own_footprints.emplace_back(p.decl->name.text, std::move(*own));
    }
    abstraction_vcs();
    initial_vcs();
    for (std::size_t k = 0; k < out_.combinations.size(); ++k) combination_vcs(k);
  }

 private:
  // ------------------------------------------------------------------ helpers

  // Every failure is recorded (once in out_.errors) and counted, so that the VCs built from a failed
  // ingredient can say so: nothing is skipped (SEMANTICS §5), such a VC is unknown. `who` (a process,
  // "obstacle o") leads the message: a type's expression is one place shared by all its processes.
  void error(const std::string& who, frontend::Diagnostic d) {
    d.message = who + ": " + d.message;
    ++error_count_;
    last_error_ = frontend::located_message(d);
    const auto same = [&](const frontend::Diagnostic& e) {
      return e.file == d.file && e.pos == d.pos && e.message == d.message;
    };
    if (std::none_of(out_.errors.begin(), out_.errors.end(), same)) out_.errors.push_back(std::move(d));
  }
  // A failure at no place of the model (the model has no text for it): no file, no position.
  static frontend::Diagnostic unplaced(std::string message) {
    return {frontend::Severity::Error, nullptr, {}, std::move(message)};
  }
  // A failure at the motion or receive statement of a combination entry, in the program of its process
  // (unplaced when the entry has no statement, as a process that never moved).
  static frontend::Diagnostic at_statement(const ResolvedProcess& p, const checker::ComboEntry& e,
                                           std::string message) {
    if (!p.program || e.loc.line == 0) return unplaced(std::move(message));
    return {frontend::Severity::Error, p.program->file, {e.loc.line, e.loc.col}, std::move(message)};
  }
  // The last error recorded since `mark` (a value of error_count_), or "" when there was none.
  std::string errors_since(std::size_t mark) const { return error_count_ > mark ? last_error_ : std::string(); }
  static std::string first_of(const std::string& a, const std::string& b) { return a.empty() ? b : a; }

  std::optional<SymValue> eval(const Expr& e, const std::string& process, const std::map<std::string, SymValue>& b = {},
                               StartReads start = StartReads::Itself) {
    frontend::Diagnostic err;
    auto v = model_->evaluate(e, process, &err, b, std::nullopt, start);
    if (!v) error(process, std::move(err));
    return v;
  }

  std::optional<FormulaId> formula(const Expr* e, const std::string& process, const std::map<std::string, SymValue>& b = {},
                                   StartReads start = StartReads::Itself) {
    if (!e) return ctx_->truth();
    auto v = eval(*e, process, b, start);
    if (!v) return std::nullopt;
    if (const SymBool* f = std::get_if<SymBool>(&*v)) return f->f;
    error(process, frontend::error_at(info_, *e, "expected a formula"));
    return std::nullopt;
  }

  std::optional<SymShape> shape(const Expr* e, const std::string& process, const std::map<std::string, SymValue>& b = {},
                                StartReads start = StartReads::Itself) {
    if (!e) {
      error(process, unplaced("no footprint to compare"));
      return std::nullopt;
    }
    auto v = eval(*e, process, b, start);
    if (!v) return std::nullopt;
    if (SymShape* s = std::get_if<SymShape>(&*v)) return std::move(*s);
    error(process, frontend::error_at(info_, *e, "expected a shape"));
    return std::nullopt;
  }

  // The annotation at `label` of `process` (true when the label has none).
  std::optional<FormulaId> annotation(const ResolvedProcess& p, const std::optional<std::string>& label) {
    if (!label) return ctx_->truth();
    return formula(frontend::annotation_at(p, *label), p.decl->name.text);  // null: true
  }
  // The annotation as a hypothesis: its equalities mean |a - b| <= eps there too, as where it is proved
  // (SEMANTICS §5), so an eps-sized drift per round is not assumed away.
  std::optional<FormulaId> assumed_annotation(const ResolvedProcess& p, const std::optional<std::string>& label) {
    const auto a = annotation(p, label);
    if (!a) return std::nullopt;
    return ctx_->relax_equalities(*a, eps_);
  }
  bool has_annotation(const ResolvedProcess& p, const std::optional<std::string>& label) const {
    return label && frontend::annotation_at(p, *label);
  }

  FormulaId invariant(const std::string& process, Instant instant) {
    frontend::Diagnostic err;
    const auto f = model_->invariant(process, instant, &err);
    if (!f) {
      error(process, std::move(err));
      return ctx_->truth();
    }
    return *f;
  }

  int var_index(TermId t) const { return ctx_->term(t).n; }

  // Every state variable and input of every process: current -> start. (A connected input is its source
  // state's variable, so it maps with it; an unconnected one is not tied to its start value by the frame
  // rule: it may change during a round, SEMANTICS §5.)
  std::map<int, TermId> to_start() {
    std::map<int, TermId> map;
    for (const ResolvedProcess& p : info_.processes) {
      const std::string& name = p.decl->name.text;
      for (const frontend::StateDecl* s : p.type->states) {
        map[var_index(model_->variable(name, s->name.text))] = model_->variable(name, s->name.text, Instant::Start);
      }
      for (const frontend::Name* in : p.type->inputs) {
        map[var_index(model_->variable(name, in->text))] = model_->variable(name, in->text, Instant::Start);
      }
    }
    return map;
  }

  std::set<std::string> modifies_of(const ResolvedProcess& p, const MotionDecl& m) const {
    return frontend::modified_states(*p.type, m);
  }

  // Point `local` in frame `f`, as world coordinates.
  SymPoint apply(const SymFrame& f, const std::array<TermId, 3>& local) {
    SymPoint p;
    for (int i = 0; i < 3; ++i) {
      TermId s = f.t[static_cast<std::size_t>(i)];
      for (int j = 0; j < 3; ++j) {
        s = ctx_->add(s, ctx_->mul(f.r[static_cast<std::size_t>(3 * i + j)], local[static_cast<std::size_t>(j)]));
      }
      p.c[static_cast<std::size_t>(i)] = s;
    }
    return p;
  }
  SymVector rotate(const SymFrame& f, const std::array<TermId, 3>& local) {
    SymVector v;
    for (int i = 0; i < 3; ++i) {
      TermId s = ctx_->constant(0.0);
      for (int j = 0; j < 3; ++j) {
        s = ctx_->add(s, ctx_->mul(f.r[static_cast<std::size_t>(3 * i + j)], local[static_cast<std::size_t>(j)]));
      }
      v.c[static_cast<std::size_t>(i)] = s;
    }
    return v;
  }

  // A motion argument value the checker does not know (an untracked expression, a point whose frame has
  // moved since it was received): an unconstrained variable, recorded so that a witness which picks its
  // value is not reported as a refutation (VcSet::unknown_values).
  TermId unknown_value(const std::string& name) {
    const TermId t = model_->free_variable(name, solver::Interval::entire());
    out_.unknown_values.push_back(var_index(t));
    return t;
  }

  // Binds a motion's parameters to the argument values of a combination entry, as world terms at the
  // round's start state (the "current" state of the pre phase). A scalar is its value. A point or
  // vector is read in the frame its ArgFrame names: a `Pnt` written in the call in the parameter's frame
  // (`in world`, default the process's root); a point the process holds in its root frame; a point
  // received this round from a process attached elsewhere in the sender's root frame, which is that
  // point shifted into the receiver's frame and back out to the world (SEMANTICS §3) without the
  // round trip (after a round, only if neither frame moves). Unknown values become unconstrained
  // variables.
  std::map<std::string, SymValue> bind(const ResolvedProcess& p, const MotionDecl& m, const ArgValues& args,
                                       const std::string& tag) {
    std::map<std::string, SymValue> b;
    const std::string& process = p.decl->name.text;
    std::size_t k = 0;  // the argument's first entry in args.values
    for (std::size_t i = 0; i < m.params.size(); ++i) {
      const frontend::MotionParam& param = m.params[i];
      const checker::ArgFrame f = i < args.frames.size() ? args.frames[i] : checker::ArgFrame{1, {}};
      const std::string name = tag + "." + process + ".arg" + std::to_string(i);
      const std::size_t width = param.sort == frontend::Sort::Scalar ? 1 : 3;
      // A point received before an earlier round is where the sender's frame was at the send, moved with
      // the receiver's frame since: known only when neither frame depends on the state.
      const bool usable = f.width == width && (!f.after_round || (fixed_root(f.process) && fixed_root(process)));
      auto entry = [&](std::size_t c) {
        if (usable && k + c < args.values.size() && args.values[k + c]) return ctx_->constant(*args.values[k + c]);
        return unknown_value(width == 1 ? name : name + "." + "xyz"[c]);
      };
      if (param.sort == frontend::Sort::Scalar) {
        b[param.name.text] = SymScalar{entry(0)};
        k += f.width;
        continue;
      }
      const std::array<TermId, 3> local{entry(0), entry(1), entry(2)};
      frontend::Diagnostic err;
      std::optional<SymFrame> frame;
      if (!usable) {
        frame = geometry::world_frame(*ctx_);  // three free coordinates: any point, in any frame
      } else if (!f.process.empty()) {
        frame = model_->frame(f.process, std::string(frontend::kRootFrame), &err);
      } else if (param.frame && param.frame->text == frontend::kWorldFrame) {
        frame = geometry::world_frame(*ctx_);
      } else {
        frame = model_->frame(process, param.frame ? param.frame->text : std::string(frontend::kRootFrame), &err);
      }
      k += f.width;
      if (!frame) {
        error(process, std::move(err));
        continue;
      }
      if (param.sort == frontend::Sort::Point) b[param.name.text] = apply(*frame, local);
      else b[param.name.text] = rotate(*frame, local);
    }
    return b;
  }

  // Whether `process`'s root frame is the same at every state (it reads no state variable).
  bool fixed_root(const std::string& process) {
    frontend::Diagnostic err;  // unused: a root frame without a symbolic form is simply not fixed
    const auto f = model_->frame(process, std::string(frontend::kRootFrame), &err);
    if (!f) return false;
    std::vector<int> vars;
    for (const TermId t : f->r) term_variables(*ctx_, t, vars);
    for (const TermId t : f->t) term_variables(*ctx_, t, vars);
    return vars.empty();
  }

  // `shape` with `map` applied to every term.
  SymShape substituted(SymShape shape, const std::map<int, TermId>& map) {
    for (TermId& t : shape.frame.r) t = substitute_term(*ctx_, t, map);
    for (TermId& t : shape.frame.t) t = substitute_term(*ctx_, t, map);
    if (shape.frame.chain) {  // the same substitution in the factors r and t were composed of
      auto chain = std::make_shared<std::vector<FrameFactor>>(*shape.frame.chain);
      for (FrameFactor& f : *chain) {
        if (f.angle >= 0) f.angle = substitute_term(*ctx_, f.angle, map);
        for (TermId& t : f.t)
          if (t >= 0) t = substitute_term(*ctx_, t, map);
      }
      shape.frame.chain = std::move(chain);
    }
    for (TermId& t : shape.scalars) t = substitute_term(*ctx_, t, map);
    for (SymPoint& p : shape.points) {
      for (TermId& t : p.c) t = substitute_term(*ctx_, t, map);
    }
    for (SymShape& part : shape.parts) part = substituted(std::move(part), map);
    return shape;
  }

  // Calls f(term, suffix) on each term of every binding (bind() gives scalars, points and vectors): suffix
  // is "" for a scalar, ".x", ".y", ".z" for a coordinate.
  template <class F>
  static void each_term(std::map<std::string, SymValue>& bindings, F f) {
    for (auto& [name, v] : bindings) {
      if (SymScalar* s = std::get_if<SymScalar>(&v)) f(name, s->t, "");
      std::array<TermId, 3>* c = nullptr;
      if (SymPoint* pt = std::get_if<SymPoint>(&v)) c = &pt->c;
      if (SymVector* vec = std::get_if<SymVector>(&v)) c = &vec->c;
      if (c) {
        for (std::size_t i = 0; i < 3; ++i) f(name, (*c)[i], i == 0 ? ".x" : i == 1 ? ".y" : ".z");
      }
    }
  }

  // The bindings with every state variable read at the round's start: an argument is fixed when its
  // motion starts, so a point given in a frame that moves during the round stays where it was.
  std::map<std::string, SymValue> at_start(std::map<std::string, SymValue> bindings, const std::map<int, TermId>& start) {
    each_term(bindings, [&](const std::string&, TermId& t, const char*) { t = substitute_term(*ctx_, t, start); });
    return bindings;
  }

  // A parked process's last motion was bound at a state that is gone: an argument whose world term
  // reads the state (a point given in a frame that may have moved since) is not known any more.
  void forget_moved_arguments(std::map<std::string, SymValue>& bindings, const std::string& tag) {
    each_term(bindings, [&](const std::string& name, TermId& t, const char* suffix) {
      std::vector<int> vars;
      term_variables(*ctx_, t, vars);
      if (!vars.empty()) t = unknown_value(tag + ".parked." + name + suffix);
    });
  }

  // Argument values of a motion statement written with literals (a parked process's last motion: the
  // combination does not carry its arguments). Non-literal arguments stay unknown.
  static void literal_args(const Expr& e, ArgValues& out) {
    checker::ArgFrame f;
    if (e.kind == frontend::ExprKind::Number) {
      out.values.push_back(e.number);
    } else if (e.kind == frontend::ExprKind::Unary && e.unary_op == frontend::UnaryOp::Neg &&
               e.args[0]->kind == frontend::ExprKind::Number) {
      out.values.push_back(-e.args[0]->number);
    } else if (frontend::is_point_literal(e) && e.args.size() == 3) {
      for (const auto& a : e.args) {
        ArgValues c;
        literal_args(*a, c);
        out.values.push_back(c.frames.size() == 1 && c.frames[0].width == 1 ? c.values[0] : std::nullopt);
      }
      f.width = 3;
    } else {
      out.values.push_back(std::nullopt);
    }
    out.frames.push_back(f);
  }

  const Expr* motion_fp(const ResolvedProcess& p, const MotionDecl& m, FootprintRole role) const {
    if (const Expr* e = frontend::motion_footprint(m, role)) return e;
    if (p.type->abstract) return p.type->abstract->shape.get();
    return p.type->own ? p.type->own->shape.get() : nullptr;
  }
  const Expr* own_fp(const ResolvedProcess& p) const { return p.type->own ? p.type->own->shape.get() : nullptr; }

  // -------------------------------------------------------------- the VCs

  void add_footprint_vc(Vc vc, SymShape a, SymShape b) {
    const auto in_a = model_->inside(point_, a);
    const auto in_b = model_->inside(point_, b);
    set_footprints(vc, point_, std::move(a), std::move(b), in_a ? *in_a : -1, in_b ? *in_b : -1);
    out_.vcs.push_back(std::move(vc));
  }

  // What an abstraction VC depends on: the type (its footprints, invariants and ranges) and the values of
  // its parameters. A process with inputs reads other processes' state: no key, never shared.
  static std::optional<std::string> abstraction_key(const ResolvedProcess& p) {
    if (!p.type->inputs.empty()) return std::nullopt;
    std::string key = p.type->decl->name.text;
    for (const auto& [param, value] : p.param_values) key += "|" + param + "=" + (value ? frontend::print_expr(*value) : "?");
    return key;
  }

  void abstraction_vcs() {
    std::map<std::string, std::size_t> first_of_key;  // the first abstraction VC of each key
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.type->abstract || !p.type->own) continue;
      const std::string& name = p.decl->name.text;
      const std::optional<std::string> key = abstraction_key(p);
      // Containment does not depend on where the process stands: both footprints are compared in its
      // root frame (SEMANTICS §5: under P's invariant), so the ancestors' state plays no part.
      SymbolicModel detached(info_, *ctx_);
      detached.detach(name);
      auto as_shape = [&](const Expr* e) -> std::optional<SymShape> {
        frontend::Diagnostic err;
        auto v = detached.evaluate(*e, name, &err);
        if (v && std::holds_alternative<SymShape>(*v)) return std::get<SymShape>(*v);
        error(name, v ? frontend::error_at(info_, *e, "expected a shape") : std::move(err));
        return std::nullopt;
      };
      const std::size_t mark = error_count_;
      const auto own = as_shape(own_fp(p));
      const auto abs = as_shape(p.type->abstract->shape.get());
      Vc vc;
      vc.kind = VcKind::Abstraction;
      vc.id = "abstraction/" + name;
      vc.title = name + "'s footprint inside its abstract footprint (in its own frame)";
      vc.hypothesis = invariant(name, Instant::Current);
      vc.first = vc.second = name;
      vc.a_role = "own footprint (in its root frame)";
      vc.b_role = "abstract footprint (in its root frame)";
      const std::string why = errors_since(mark);
      if (!own || !abs || !why.empty()) {
        add_failed_vc(std::move(vc), why.empty() ? "a footprint has no symbolic form" : why);
        continue;
      }
      if (key) {
        if (const auto it = first_of_key.find(*key); it != first_of_key.end()) vc.same_as = it->second;
        else first_of_key[*key] = out_.vcs.size();
      }
      add_footprint_vc(std::move(vc), *own, *abs);
    }
  }

  // The model's initial state: each `initial` value as an equality; variables left out are free.
  FormulaId initial_state() {
    std::vector<FormulaId> fs;
    for (const ResolvedProcess& p : info_.processes) {
      const std::string& name = p.decl->name.text;
      fs.push_back(invariant(name, Instant::Current));
      if (!p.initial) continue;
      for (const frontend::Assignment& a : p.initial->values) {
        const auto v = eval(*a.value, name);
        if (!v) continue;
        if (const SymScalar* s = std::get_if<SymScalar>(&*v)) fs.push_back(ctx_->eq(model_->variable(name, a.var.text), s->t));
      }
    }
    return ctx_->conj(fs);
  }

  // Whether the communication check took every branch of the path from a reachable state: a path
  // that tracked data rules out gives no VC (SEMANTICS §5).
  bool reachable(const std::string& process, const checker::MotionTarget& t) const {
    for (const checker::PathCondition& c : t.conditions) {
      if (!comm_.branches_taken.count({process, c.cond, c.value})) return false;
    }
    return true;
  }

  FormulaId path_conditions(const std::vector<checker::PathCondition>& conds) {
    std::vector<FormulaId> fs;
    for (const checker::PathCondition& c : conds) {
      if (const auto f = program_condition(*model_, *c.cond, c.value)) fs.push_back(*f);
    }
    return ctx_->conj(fs);
  }

  void initial_vcs() {
    const std::size_t init_mark = error_count_;
    const FormulaId init = initial_state();
    const std::string init_error = errors_since(init_mark);
    if (init_error.empty()) out_.initial_hypothesis = init;
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.program) continue;
      const std::string& name = p.decl->name.text;
      std::set<std::string> seen;
      for (const checker::MotionTarget& t :
           checker::first_motion_points(*p.program, checker::receives_before_round(comm_, name))) {
        if (t.terminates || !has_annotation(p, t.label) || !reachable(name, t)) continue;
        const std::size_t mark = error_count_;
        const auto goal = annotation(p, t.label);
        Vc vc;
        vc.error = first_of(init_error, errors_since(mark));
        vc.kind = VcKind::Initial;
        vc.id = "initial/" + name + "/" + *t.label;
        for (int n = 2; !seen.insert(vc.id).second; ++n) vc.id = "initial/" + name + "/" + *t.label + "#" + std::to_string(n);
        vc.title = "the initial state satisfies the annotation of " + *t.label + " for " + name;
        vc.hypothesis = ctx_->conj(init, path_conditions(t.conditions));
        vc.path = t.conditions;
        if (!t.through.empty()) vc.note = "path to " + where(t.loc) + through_text(t);
        vc.goal = goal ? *goal : ctx_->truth();
        vc.first = name;
        out_.vcs.push_back(std::move(vc));
      }
    }
  }

  // Copies of the variables of every process but `own` read by `f`: what `f` said about them held at
  // another moment than now (SEMANTICS §3, terminated processes). `tag` names the moment in the copies'
  // names ("Q.v@end(P)"). The copies satisfy their processes' invariants, which held then too.
  FormulaId elsewhere_then(FormulaId f, const std::string& own, const std::string& tag) {
    std::vector<int> vars;
    formula_variables(*ctx_, f, vars);
    std::map<int, TermId> copies;
    std::vector<FormulaId> fs;
    for (const ResolvedProcess& q : info_.processes) {
      const std::string& qn = q.decl->name.text;
      if (qn == own) continue;
      std::map<int, TermId> mine;
      auto copy = [&](const std::string& var) {
        const TermId cur = model_->variable(qn, var);
        const int idx = var_index(cur);
        if (!std::binary_search(vars.begin(), vars.end(), idx) || copies.count(idx)) return;
        const solver::Variable& v = ctx_->variables()[static_cast<std::size_t>(idx)];
        copies[idx] = mine[idx] = model_->free_variable(v.name + "@" + tag, v.domain);
      };
      for (const frontend::StateDecl* s : q.type->states) copy(s->name.text);
      for (const frontend::Name* in : q.type->inputs) copy(in->text);
      if (!mine.empty()) fs.push_back(substitute(*ctx_, invariant(qn, Instant::Current), mine));
    }
    if (copies.empty()) return f;
    fs.push_back(substitute(*ctx_, f, copies));
    return ctx_->conj(fs);
  }

  // A parked process's state (SEMANTICS §3 "Terminated processes"): its own variables keep the values
  // its last motion left them, so its last post holds of them, with start(v) read at that motion's
  // start ("P.v@before", which satisfied the annotation there and the invariant). What the post and the
  // annotation said about other processes held at those moments only: their variables are copies there.
  // A process that never moved has its initial values.
  FormulaId parked_state(const Part& part) {
    const std::string& name = part.name;
    if (!part.motion) {
      std::vector<FormulaId> fs;
      if (part.process->initial) {
        for (const frontend::Assignment& a : part.process->initial->values) {
          const auto v = eval(*a.value, name);
          if (!v) continue;
          if (const SymScalar* s = std::get_if<SymScalar>(&*v)) fs.push_back(ctx_->eq(model_->variable(name, a.var.text), s->t));
        }
      }
      return ctx_->conj(fs);
    }
    std::map<int, TermId> before_of_current, before_of_start;
    std::vector<FormulaId> fs;
    const std::set<std::string> mods = modifies_of(*part.process, *part.motion);
    for (const frontend::StateDecl* s : part.process->type->states) {
      const TermId cur = model_->variable(name, s->name.text);
      const solver::Variable& v = ctx_->variables()[static_cast<std::size_t>(var_index(cur))];
      const TermId before = model_->free_variable(name + "." + s->name.text + "@before", v.domain);
      before_of_current[var_index(cur)] = before;
      before_of_start[var_index(model_->variable(name, s->name.text, Instant::Start))] = before;
      if (!mods.count(s->name.text)) fs.push_back(ctx_->eq(cur, before));
    }
    if (const auto a = assumed_annotation(*part.process, part.label)) {
      fs.push_back(elsewhere_then(substitute(*ctx_, *a, before_of_current), name, "before(" + name + ")"));
    }
    fs.push_back(substitute(*ctx_, invariant(name, Instant::Current), before_of_current));
    if (const auto post = formula(part.motion->post.get(), name, part.bindings, StartReads::MotionStart)) {
      fs.push_back(elsewhere_then(substitute(*ctx_, *post, before_of_start), name, "end(" + name + ")"));
    }
    return ctx_->conj(fs);
  }

  // Which footprint footprint_of() gives, in words.
  static std::string footprint_role(const Part& part, FootprintRole role) {
    if (!part.moving) return part.motion ? "own footprint (parked)" : "own footprint (parked, never moved)";
    role = effective_role(part, role);
    const char* phase = role == FootprintRole::Pre ? "pre" : role == FootprintRole::Inv ? "inv" : "post";
    return std::string(phase) + " footprint of " + part.motion->name.text;
  }

  // A parked process occupies its own footprint at its state, wherever its parents carry it now
  // (SEMANTICS §3); a moving one its motion's footprint of the phase, with start(v) read at the
  // motion's start in the inv and post phases.
  // SEMANTICS §3 "Durations": a motion in progress at a step boundary occupies its inv footprint there.
  static FootprintRole effective_role(const Part& part, FootprintRole role) {
    if ((role == FootprintRole::Pre && !part.starts) || (role == FootprintRole::Post && !part.ends)) return FootprintRole::Inv;
    return role;
  }

  std::optional<SymShape> footprint_of(const Part& part, FootprintRole role) {
    if (!part.moving) return shape(own_fp(*part.process), part.name);
    role = effective_role(part, role);
    if (role == FootprintRole::Pre) return shape(motion_fp(*part.process, *part.motion, role), part.name, part.bindings);
    auto s = shape(motion_fp(*part.process, *part.motion, role), part.name, part.start_bindings, StartReads::MotionStart);
    if (s && !part.motion_start.empty()) s = substituted(std::move(*s), part.motion_start);
    return s;
  }

  // The copies of a process's variables at the start of a motion that started in an earlier step.
  void in_progress_copies(Part& part) {
    for (const frontend::StateDecl* st : part.process->type->states) {
      const TermId cur = model_->variable(part.name, st->name.text);
      const solver::Variable& v = ctx_->variables()[static_cast<std::size_t>(var_index(cur))];
      part.motion_start[var_index(model_->variable(part.name, st->name.text, Instant::Start))] =
          model_->free_variable(part.name + "." + st->name.text + "@mstart(" + part.name + ")", v.domain);
    }
  }

  // A process whose motion started in an earlier step, at this step's start (SEMANTICS §3
  // "Durations"): the motion's inv holds, with start(v) at the motion's start, where the process's
  // invariant and annotation held (what the annotation said of other processes held then: copies);
  // what the motion does not modify has its start value.
  FormulaId in_progress_state(const Part& part) {
    const std::string& name = part.name;
    std::map<int, TermId> current_to_copy;
    std::vector<FormulaId> fs;
    for (const frontend::StateDecl* st : part.process->type->states) {
      const TermId cur = model_->variable(name, st->name.text);
      const TermId copy = part.motion_start.at(var_index(model_->variable(name, st->name.text, Instant::Start)));
      current_to_copy[var_index(cur)] = copy;
      if (!part.modifies.count(st->name.text)) fs.push_back(ctx_->eq(cur, copy));
    }
    fs.push_back(substitute(*ctx_, invariant(name, Instant::Current), current_to_copy));
    if (const auto a = assumed_annotation(*part.process, part.label))
      fs.push_back(elsewhere_then(substitute(*ctx_, *a, current_to_copy), name, "mstart(" + name + ")"));
    if (const auto f = formula(part.motion->inv.get(), name, part.start_bindings, StartReads::MotionStart))
      fs.push_back(substitute(*ctx_, *f, part.motion_start));
    return ctx_->conj(fs);
  }

  // A footprint VC whose shapes could not be built: unknown, never skipped.
  void add_failed_vc(Vc vc, const std::string& why) {
    vc.error = why;
    out_.vcs.push_back(std::move(vc));
  }

  // `frame`: the frame rule's substitution of the phase (unmodified variables are their start values).
  // The pairs are a FootprintGroup; the broad phase makes VCs of those it does not prove apart.
  void collision_vcs(std::size_t k, const std::vector<Part>& parts, FormulaId hyp, const std::string& hyp_error,
                     VcKind kind, FootprintRole role, const std::map<int, TermId>& frame) {
    FootprintGroup g;
    g.combination = k;
    g.kind = kind;
    g.hypothesis = hyp;
    g.error = hyp_error;
    g.position = out_.vcs.size();
    for (const Part& part : parts) {
      const std::size_t mark = error_count_;
      FootprintGroup::Member m;
      m.name = part.name;
      m.role = footprint_role(part, role);
      m.shape = footprint_of(part, role);
      if (m.shape) m.shape = substituted(std::move(*m.shape), frame);
      m.error = errors_since(mark);
      // Each footprint's membership formula once: every pair it is in has the same one (-1: a hull).
      if (m.shape)
        if (const auto in = model_->inside(point_, *m.shape)) m.in = *in;
      g.members.push_back(std::move(m));
    }
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      FootprintGroup::Member m;
      m.name = info_.obstacles[o]->name.text;
      m.role = "obstacle";
      m.shape = obstacles_[o];
      m.error = obstacle_errors_[o];
      if (obstacle_members_[o]) m.in = *obstacle_members_[o];
      m.obstacle = true;
      g.members.push_back(std::move(m));
    }
    // The pairs allowed to touch, from the model's (few) declarations: not a look-up per pair.
    std::unordered_map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < g.members.size(); ++i) index.emplace(g.members[i].name, i);
    for (const auto& [x, y] : info_.touching) {
      const auto a = index.find(x), b = index.find(y);
      if (a != index.end() && b != index.end() && a->second < b->second && g.pairs(a->second, b->second))
        g.touching.emplace_back(a->second, b->second);
    }
    std::sort(g.touching.begin(), g.touching.end());
    out_.groups.push_back(std::move(g));
  }

  // Each moving process's own footprint inside its motion's footprint of the phase. (A parked process
  // is its own footprint: nothing to contain.)
  void containment_vcs(std::size_t k, const std::string& ctext, const std::vector<Part>& parts, FormulaId hyp,
                       const std::string& hyp_error, VcKind kind, FootprintRole role, const char* phase,
                       const std::map<int, TermId>& frame) {
    for (const Part& part : parts) {
      if (!part.moving) continue;
      // A motion in progress at a boundary is checked by the inv phase there.
      if ((role == FootprintRole::Pre && !part.starts) || (role == FootprintRole::Post && !part.ends)) continue;
      const std::size_t mark = error_count_;
      auto own = shape(own_fp(*part.process), part.name);
      auto fp = footprint_of(part, role);
      if (own) own = substituted(std::move(*own), frame);
      if (fp) fp = substituted(std::move(*fp), frame);
      const std::string why = first_of(hyp_error, errors_since(mark));
      Vc vc;
      vc.kind = kind;
      vc.combination = k;
      vc.id = combo_tag(k) + "/" + vc_kind_name(kind) + "/" + part.name;
      vc.title = part.name + "'s footprint inside its " + phase + " footprint of " + part.motion->name.text + " at " + ctext;
      vc.hypothesis = hyp;
      vc.first = vc.second = part.name;
      vc.a_role = "own footprint";
      vc.b_role = footprint_role(part, role);
      if (!own || !fp || !why.empty()) {
        add_failed_vc(std::move(vc), why.empty() ? "a footprint has no symbolic form" : why);
        continue;
      }
      add_footprint_vc(std::move(vc), *own, *fp);
    }
  }

  void load_obstacles() {
    if (obstacles_loaded_) return;
    obstacles_loaded_ = true;
    for (const frontend::ObstacleDecl* o : info_.obstacles) {
      std::optional<SymFrame> root;
      frontend::Diagnostic err;
      const bool placed = o->place.component || o->place.mount;
      if (o->place.component) {
        root = model_->frame(o->place.component->text, o->place.mount ? o->place.mount->text : std::string(frontend::kRootFrame), &err);
      } else if (o->place.mount) {
        const auto it = info_.world_mounts.find(o->place.mount->text);
        if (it != info_.world_mounts.end()) {
          const auto v = model_->evaluate(*it->second->value, "", &err);
          if (v && std::holds_alternative<SymFrame>(*v)) root = std::get<SymFrame>(*v);
        }
      }
      std::optional<SymShape> s;
      std::optional<SymValue> v;
      // An obstacle whose place has no symbolic form is not at the world origin: its VCs are unknown.
      if (!placed || root) v = model_->evaluate(*o->shape, "", &err, {}, root);
      if (v && std::holds_alternative<SymShape>(*v)) {
        s = std::get<SymShape>(*v);
        out_.obstacles.emplace_back(o->name.text, *s);
        obstacle_errors_.emplace_back();
      } else {
        // Without an evaluator's error: the place gave no frame, or the shape is no shape. The obstacle's
        // place and shape are written in the same file (the main one).
        if (err.message.empty()) {
          err = v ? frontend::error_at(info_, *o->shape, "expected a shape")
                  : frontend::Diagnostic{frontend::Severity::Error, info_.file_of(*o->shape), o->place.range.begin,
                                         "its place has no symbolic form"};
        }
        error("obstacle " + o->name.text, std::move(err));
        obstacle_errors_.push_back(last_error_);
      }
      obstacle_members_.push_back(s ? model_->inside(point_, *s) : std::nullopt);
      obstacles_.push_back(std::move(s));
    }
  }

  void combination_vcs(std::size_t k) {
    const checker::Combination& combo = out_.combinations[k];
    const std::string ctext = describe(combo);
    const std::string tag = combo_tag(k);
    const std::map<int, TermId> start = to_start();
    const std::size_t mark = error_count_;
    std::vector<Part> parts;
    for (const checker::ComboEntry& e : combo) {
      const ResolvedProcess* p = info_.process(e.process);
      if (!p) {
        error(e.process, unplaced("not a process of the model"));
        continue;
      }
      Part part;
      part.process = p;
      part.name = e.process;
      part.label = e.label;
      part.moving = e.motion.has_value();
      ArgValues args{e.args, e.arg_frames};
      std::string motion;
      if (part.moving) {
        motion = *e.motion;
      } else if (e.loc.line != 0 && p->program) {
        if (const auto st = checker::motion_statement(*p->program, e.loc)) {
          motion = st->motion;
          args = {};
          for (const Expr* a : st->args) literal_args(*a, args);
        }
      }
      if (!motion.empty()) {
        const auto it = p->type->motions.find(motion);
        if (it == p->type->motions.end()) {
          error(e.process, at_statement(*p, e, "no motion '" + motion + "' in its type"));
          if (part.moving) continue;
        } else {
          part.motion = it->second;
          part.bindings = bind(*p, *part.motion, args, tag);
          if (part.moving) {
            part.modifies = modifies_of(*p, *part.motion);
            part.start_bindings = at_start(part.bindings, start);
          } else {
            forget_moved_arguments(part.bindings, tag);
            part.start_bindings = part.bindings;
          }
        }
      }
      part.starts = !part.moving || e.starts;
      part.ends = !part.moving || e.ends;
      // With durations a waiting motion runs for whatever the step lasts and may be cut short when its
      // receive fires: its post at the step's end is only sound when it moves nothing.
      if (comm_.timed && e.waiting && part.motion && !part.modifies.empty())
        error(e.process, at_statement(*p, e, "the waiting motion " + *e.motion +
                                                 " modifies the state, in a model with durations: a step may cut it "
                                                 "short or stretch it, so its post need not hold at the step's end; "
                                                 "the VCs of such steps are not built yet"));
      // An argument point in some process's frame was shifted at the motion's start: a motion that
      // started in an earlier step would need that frame then (not tracked): unknown.
      if (!part.starts)
        for (const checker::ArgFrame& f : e.arg_frames)
          if (!f.process.empty())
            error(e.process, at_statement(*p, e, "the motion " + *e.motion +
                                                     " started before this step with a point argument in " + f.process +
                                                     "'s frame: its VCs are not built for steps after the first"));
      parts.push_back(std::move(part));
    }
    for (Part& part : parts)
      if (part.moving && part.motion && !part.starts) in_progress_copies(part);
    const std::string parts_error = errors_since(mark);

    // Pre phase: the state at the start of the round, under the annotations (as hypotheses) and the
    // invariants; parked processes where their last motion left them.
    const std::size_t pre_mark = error_count_;
    std::vector<FormulaId> pre_hyp;
    for (const Part& part : parts) {
      pre_hyp.push_back(invariant(part.name, Instant::Current));
      if (part.moving && !part.starts) {
        if (part.motion) pre_hyp.push_back(in_progress_state(part));
      } else if (part.moving) {
        if (const auto a = assumed_annotation(*part.process, part.label)) pre_hyp.push_back(*a);
      } else {
        pre_hyp.push_back(parked_state(part));
      }
    }
    const FormulaId hyp_pre = ctx_->conj(pre_hyp);
    if (out_.combination_hypotheses.size() <= k) out_.combination_hypotheses.resize(k + 1, -1);
    out_.combination_hypotheses[k] = hyp_pre;
    const std::string pre_error = first_of(parts_error, errors_since(pre_mark));
    for (const Part& part : parts) {
      if (!part.moving || !part.starts) continue;  // a motion in progress had its pre checked at its start
      const std::size_t goal_mark = error_count_;
      const auto pre = formula(part.motion->pre.get(), part.name, part.bindings);
      Vc vc;
      vc.kind = VcKind::Precondition;
      vc.combination = k;
      vc.id = tag + "/precondition/" + part.name;
      vc.title = "precondition of " + part.motion->name.text + " for " + part.name + " at " + ctext;
      vc.hypothesis = hyp_pre;
      vc.goal = pre ? *pre : ctx_->truth();
      vc.first = part.name;
      vc.error = first_of(pre_error, errors_since(goal_mark));
      out_.vcs.push_back(std::move(vc));
    }
    containment_vcs(k, ctext, parts, hyp_pre, pre_error, VcKind::PreContainment, FootprintRole::Pre, "pre", {});
    collision_vcs(k, parts, hyp_pre, pre_error, VcKind::PreCollision, FootprintRole::Pre, {});

    // The round: the start state is the pre state moved to the @start variables; what no motion
    // modifies keeps its start value (the frame rule), by substitution, so that an annotation that
    // holds at the start and is proved again at the end is the same atom (no rounding gap between an
    // equality assumed within eps and proved within eps). The preconditions are goals of the pre phase,
    // not hypotheses here: a false precondition must not make its round's VCs vacuous (SEMANTICS §5).
    const std::size_t round_mark = error_count_;
    std::map<int, TermId> unmodified;
    for (const Part& part : parts) {
      for (const frontend::StateDecl* s : part.process->type->states) {
        if (part.modifies.count(s->name.text)) continue;
        unmodified[var_index(model_->variable(part.name, s->name.text))] = model_->variable(part.name, s->name.text, Instant::Start);
      }
    }
    std::vector<FormulaId> round{substitute(*ctx_, hyp_pre, start)};
    for (const Part& part : parts) round.push_back(invariant(part.name, Instant::Current));
    const FormulaId frame = ctx_->conj(round);
    const std::string frame_error = first_of(pre_error, errors_since(round_mark));
    std::vector<FormulaId> invs{frame}, posts{frame};
    const std::size_t inv_mark = error_count_;
    for (const Part& part : parts) {
      if (!part.moving) continue;
      if (const auto f = formula(part.motion->inv.get(), part.name, part.start_bindings, StartReads::MotionStart))
        invs.push_back(substitute(*ctx_, *f, part.motion_start));
    }
    const std::string inv_error = first_of(frame_error, errors_since(inv_mark));
    const std::size_t post_mark = error_count_;
    for (const Part& part : parts) {
      if (!part.moving) continue;
      // A motion that goes on after this step is under its inv at the step's end, not its post.
      const Expr* last = part.ends ? part.motion->post.get() : part.motion->inv.get();
      if (const auto f = formula(last, part.name, part.start_bindings, StartReads::MotionStart))
        posts.push_back(substitute(*ctx_, *f, part.motion_start));
    }
    const std::string post_error = first_of(frame_error, errors_since(post_mark));
    const FormulaId hyp_inv = substitute(*ctx_, ctx_->conj(invs), unmodified);
    const FormulaId hyp_post = substitute(*ctx_, ctx_->conj(posts), unmodified);

    satisfiable_vc(k, VcKind::InvSat, "the invs are satisfiable at " + ctext, hyp_inv, inv_error);
    containment_vcs(k, ctext, parts, hyp_inv, inv_error, VcKind::InvContainment, FootprintRole::Inv, "inv", unmodified);
    collision_vcs(k, parts, hyp_inv, inv_error, VcKind::InvCollision, FootprintRole::Inv, unmodified);

    satisfiable_vc(k, VcKind::PostSat, "the posts are satisfiable at " + ctext, hyp_post, post_error);
    next_annotation_vcs(k, ctext, combo, parts, hyp_post, post_error, unmodified);
    containment_vcs(k, ctext, parts, hyp_post, post_error, VcKind::PostContainment, FootprintRole::Post, "post", unmodified);
    collision_vcs(k, parts, hyp_post, post_error, VcKind::PostCollision, FootprintRole::Post, unmodified);
  }

  // "The invs (posts) of combination k are satisfiable together": id cK/inv-sat (cK/post-sat).
  void satisfiable_vc(std::size_t k, VcKind kind, std::string title, FormulaId hypothesis, const std::string& why) {
    Vc vc;
    vc.kind = kind;
    vc.combination = k;
    vc.id = combo_tag(k) + "/" + vc_kind_name(kind);
    vc.title = std::move(title);
    vc.hypothesis = hypothesis;
    vc.error = why;
    out_.vcs.push_back(std::move(vc));
  }

  void next_annotation_vcs(std::size_t k, const std::string& ctext, const checker::Combination& combo,
                           const std::vector<Part>& parts, FormulaId hyp_post, const std::string& why,
                           const std::map<int, TermId>& frame) {
    for (const Part& part : parts) {
      if (!part.moving || !part.ends || !part.process->program) continue;  // only where the motion ends
      const checker::ComboEntry* entry = nullptr;
      for (const checker::ComboEntry& e : combo) {
        if (e.process == part.name) entry = &e;
      }
      if (!entry) continue;
      std::set<std::string> seen;
      for (const checker::MotionTarget& t : checker::next_motion_points(
               *part.process->program, entry->loc, checker::receives_before_round(comm_, part.name))) {
        if (t.terminates || !has_annotation(*part.process, t.label) || !reachable(part.name, t)) continue;
        const std::size_t mark = error_count_;
        const auto goal = annotation(*part.process, t.label);
        const FormulaId conds = substitute(*ctx_, path_conditions(t.conditions), frame);
        std::string id = combo_tag(k) + "/post-implies-next/" + part.name + "/" + *t.label;
        for (int n = 2; !seen.insert(id).second; ++n) id = combo_tag(k) + "/post-implies-next/" + part.name + "/" + *t.label + "#" + std::to_string(n);
        Vc vc;
        vc.kind = VcKind::PostImpliesNext;
        vc.combination = k;
        vc.id = id;
        vc.title = "post implies the annotation of " + *t.label + " for " + part.name + " at " + ctext;
        vc.hypothesis = ctx_->conj(hyp_post, conds);
        vc.path = t.conditions;
        vc.goal = goal ? substitute(*ctx_, *goal, frame) : ctx_->truth();
        vc.first = part.name;
        vc.note = "path to " + where(t.loc) + through_text(t);
        vc.error = first_of(why, errors_since(mark));
        out_.vcs.push_back(std::move(vc));
      }
    }
  }

  const frontend::ModelInfo& info_;
  const checker::CheckResult& comm_;
  VcSet& out_;
  solver::Context* ctx_ = nullptr;
  SymbolicModel* model_ = nullptr;
  SymPoint point_;
  std::vector<std::optional<SymShape>> obstacles_;
  std::vector<std::string> obstacle_errors_;  // parallel to obstacles_: why it has no shape ("" if it has one)
  std::vector<std::optional<FormulaId>> obstacle_members_;  // parallel to obstacles_: membership at point_
  double eps_;
  std::size_t error_count_ = 0;  // errors recorded so far (duplicates too)
  std::string last_error_;
  bool obstacles_loaded_ = false;
};

}  // namespace

std::string describe(const checker::Combination& c) {
  std::string out = "(";
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i) out += ", ";
    out += entry_text(c[i]);
  }
  return out + ")";
}

std::size_t FootprintGroup::pair_count() const {
  std::size_t processes = 0;
  for (const Member& m : members) processes += m.obstacle ? 0 : 1;
  const std::size_t obstacles = members.size() - processes;
  return processes * (processes - (processes > 0 ? 1 : 0)) / 2 + processes * obstacles;
}

Vc pair_vc(const VcSet& set, const FootprintGroup& group, std::size_t i, std::size_t j) {
  const FootprintGroup::Member& a = group.members[i];
  const FootprintGroup::Member& b = group.members[j];
  const char* phase = group.kind == VcKind::PreCollision ? "pre" : group.kind == VcKind::InvCollision ? "inv" : "post";
  Vc vc;
  vc.kind = group.kind;
  vc.combination = group.combination;
  vc.id = combo_tag(group.combination) + "/" + vc_kind_name(group.kind) + "/" + a.name + "/" + b.name;
  vc.title = std::string("no collision in ") + phase + ": " + a.name + " vs " + (b.obstacle ? "obstacle " : "") + b.name +
             " at " + describe(set.combinations[group.combination]);
  vc.hypothesis = group.hypothesis;
  vc.first = a.name;
  vc.second = b.name;
  vc.touching = std::binary_search(group.touching.begin(), group.touching.end(), std::pair{i, j});
  vc.a_role = a.role;
  vc.b_role = b.role;
  const std::string& why = !group.error.empty() ? group.error : !a.error.empty() ? a.error : b.error;
  if (!a.shape || !b.shape || !why.empty()) {
    vc.error = why.empty() ? "a footprint has no symbolic form" : why;
    return vc;
  }
  set_footprints(vc, set.point, *a.shape, *b.shape, a.in, b.in);
  return vc;
}

VcSet generate_vcs(const frontend::ModelInfo& info, const checker::CheckResult& communication, double eps) {
  VcSet out;
  Generator g(info, communication, eps, out);
  g.run();
  return out;
}

}  // namespace pgcd::geometry
