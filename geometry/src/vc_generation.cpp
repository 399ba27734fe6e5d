// Generation of the VCs of SEMANTICS §5 (see vc.h for the naming of states and the frame rule).
#include <algorithm>
#include <cmath>
#include <set>

#include "pgcd/checker/motion_paths.h"
#include "pgcd/frontend/model_builtins.h"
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

std::string where(const checker::StmtLocation& loc) {
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col);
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
};

class Generator {
 public:
  Generator(const frontend::ModelInfo& info, const checker::CheckResult& comm, VcSet& out)
      : info_(info), comm_(comm), out_(out) {
    out_.ctx = std::make_unique<solver::Context>();
    out_.model = std::make_unique<SymbolicModel>(info, *out_.ctx);
    ctx_ = out_.ctx.get();
    model_ = out_.model.get();
    // Unbounded: the discharge derives the point's domain from the footprints' enclosures.
    const solver::Interval space = solver::Interval::entire();
    point_.c = {model_->free_variable("p.x", space), model_->free_variable("p.y", space),
                model_->free_variable("p.z", space)};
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

  void error(const std::string& message) {
    if (std::find(out_.errors.begin(), out_.errors.end(), message) == out_.errors.end()) out_.errors.push_back(message);
  }

  std::optional<SymValue> eval(const Expr& e, const std::string& process, const std::map<std::string, SymValue>& b = {}) {
    std::string err;
    auto v = model_->evaluate(e, process, &err, b);
    if (!v) error(process + ": " + err);
    return v;
  }

  std::optional<FormulaId> formula(const Expr* e, const std::string& process, const std::map<std::string, SymValue>& b = {}) {
    if (!e) return ctx_->truth();
    auto v = eval(*e, process, b);
    if (!v) return std::nullopt;
    if (const SymBool* f = std::get_if<SymBool>(&*v)) return f->f;
    error(process + ": " + std::to_string(e->range.begin.line) + ":" + std::to_string(e->range.begin.col) + ": expected a formula");
    return std::nullopt;
  }

  std::optional<SymShape> shape(const Expr* e, const std::string& process, const std::map<std::string, SymValue>& b = {}) {
    if (!e) return std::nullopt;
    auto v = eval(*e, process, b);
    if (!v) return std::nullopt;
    if (SymShape* s = std::get_if<SymShape>(&*v)) return std::move(*s);
    error(process + ": " + std::to_string(e->range.begin.line) + ":" + std::to_string(e->range.begin.col) + ": expected a shape");
    return std::nullopt;
  }

  // The annotation at `label` of `process` (true when the label has none).
  std::optional<FormulaId> annotation(const ResolvedProcess& p, const std::optional<std::string>& label) {
    if (!label || !p.annotations) return ctx_->truth();
    for (const frontend::Annotation& a : p.annotations->annotations) {
      for (const frontend::Name& l : a.labels) {
        if (l.text == *label) return formula(a.formula.get(), p.decl->name.text);
      }
    }
    return ctx_->truth();
  }
  bool has_annotation(const ResolvedProcess& p, const std::optional<std::string>& label) const {
    if (!label || !p.annotations) return false;
    for (const frontend::Annotation& a : p.annotations->annotations) {
      for (const frontend::Name& l : a.labels) {
        if (l.text == *label) return true;
      }
    }
    return false;
  }

  FormulaId invariant(const std::string& process, Instant instant) {
    std::string err;
    const auto f = model_->invariant(process, instant, &err);
    if (!f) {
      error(process + ": " + err);
      return ctx_->truth();
    }
    return *f;
  }

  int var_index(TermId t) const { return ctx_->term(t).n; }

  // Every state variable of every process: current -> start.
  std::map<int, TermId> to_start() {
    std::map<int, TermId> map;
    for (const ResolvedProcess& p : info_.processes) {
      for (const frontend::StateDecl* s : p.type->states) {
        const std::string& name = p.decl->name.text;
        map[var_index(model_->variable(name, s->name.text))] = model_->variable(name, s->name.text, Instant::Start);
      }
    }
    return map;
  }

  std::set<std::string> modifies_of(const ResolvedProcess& p, const MotionDecl& m) const {
    std::set<std::string> out;
    if (m.modifies) {
      for (const frontend::Name& n : *m.modifies) out.insert(n.text);
    } else {
      for (const frontend::StateDecl* s : p.type->states) out.insert(s->name.text);
    }
    return out;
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
      std::string err;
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
        error(process + ": " + err);
        continue;
      }
      if (param.sort == frontend::Sort::Point) b[param.name.text] = apply(*frame, local);
      else b[param.name.text] = rotate(*frame, local);
    }
    return b;
  }

  // Whether `process`'s root frame is the same at every state (it reads no state variable).
  bool fixed_root(const std::string& process) {
    std::string err;
    const auto f = model_->frame(process, std::string(frontend::kRootFrame), &err);
    if (!f) return false;
    std::vector<int> vars;
    for (const TermId t : f->r) term_variables(*ctx_, t, vars);
    for (const TermId t : f->t) term_variables(*ctx_, t, vars);
    return vars.empty();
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

  // Membership formulas of `s` at the footprint point; nullopt (recorded as an error) for a hull.
  std::optional<FormulaId> inside(const SymShape& s, const SymPoint& p, const std::string& who) {
    const auto f = model_->inside(p, s);
    if (!f) error(who + ": a hull footprint has no membership formula (its VCs are decided by enclosures only)");
    return f;
  }

  // -------------------------------------------------------------- the VCs

  void add_footprint_vc(Vc vc, SymShape a, SymShape b) {
    const auto in_a = inside(a, point_, vc.first);
    const auto in_b = inside(b, point_, vc.second);
    vc.point = point_;
    vc.in_a = in_a ? *in_a : -1;
    vc.in_b = in_b ? *in_b : -1;
    vc.a = std::move(a);
    vc.b = std::move(b);
    out_.vcs.push_back(std::move(vc));
  }

  void abstraction_vcs() {
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.type->abstract || !p.type->own) continue;
      const std::string& name = p.decl->name.text;
      // Containment does not depend on where the process stands: both footprints are compared in its
      // root frame (SEMANTICS §5: under P's invariant), so the ancestors' state plays no part.
      SymbolicModel detached(info_, *ctx_);
      detached.detach(name);
      std::string err;
      auto as_shape = [&](const Expr* e) -> std::optional<SymShape> {
        auto v = detached.evaluate(*e, name, &err);
        if (v && std::holds_alternative<SymShape>(*v)) return std::get<SymShape>(*v);
        error(name + ": " + err);
        return std::nullopt;
      };
      const auto own = as_shape(own_fp(p));
      const auto abs = as_shape(p.type->abstract->shape.get());
      if (!own || !abs) continue;
      Vc vc;
      vc.kind = VcKind::Abstraction;
      vc.id = "abstraction/" + name;
      vc.title = name + "'s footprint inside its abstract footprint (in its own frame)";
      vc.hypothesis = invariant(name, Instant::Current);
      vc.first = vc.second = name;
      vc.a_role = "own footprint (in its root frame)";
      vc.b_role = "abstract footprint (in its root frame)";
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

  FormulaId path_conditions(const std::vector<checker::PathCondition>& conds) {
    std::vector<FormulaId> fs;
    for (const checker::PathCondition& c : conds) {
      if (const auto f = program_condition(*model_, *c.cond, c.value)) fs.push_back(*f);
    }
    return ctx_->conj(fs);
  }

  void initial_vcs() {
    const FormulaId init = initial_state();
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.program) continue;
      const std::string& name = p.decl->name.text;
      for (const checker::MotionTarget& t : checker::first_motion_points(*p.program)) {
        if (t.terminates || !has_annotation(p, t.label)) continue;
        const auto goal = annotation(p, t.label);
        if (!goal) continue;
        Vc vc;
        vc.kind = VcKind::Initial;
        vc.id = "initial/" + name + "/" + *t.label;
        vc.title = "the initial state satisfies the annotation of " + *t.label + " for " + name;
        vc.hypothesis = ctx_->conj(init, path_conditions(t.conditions));
        vc.goal = *goal;
        vc.first = name;
        out_.vcs.push_back(std::move(vc));
      }
    }
  }

  // A parked process's state (SEMANTICS §3): what its last motion's post left, from the annotation at
  // that motion (over the state before it, "P.v@before"), or the initial state if it never moved.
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
    // before: every variable of this process's earlier state; start(v) in the post reads it too.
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
    if (const auto a = annotation(*part.process, part.label)) {
      // Only this process's variables move to the earlier state; others' facts are not carried over.
      std::vector<int> vars;
      formula_variables(*ctx_, *a, vars);
      bool own_only = true;
      for (const int v : vars) own_only = own_only && before_of_current.count(v);
      if (own_only) fs.push_back(substitute(*ctx_, *a, before_of_current));
    }
    fs.push_back(substitute(*ctx_, invariant(name, Instant::Current), before_of_current));
    if (const auto post = formula(part.motion->post.get(), name, part.bindings)) {
      fs.push_back(substitute(*ctx_, *post, before_of_start));
    }
    return ctx_->conj(fs);
  }

  // Which footprint footprint_of() gives, in words.
  static std::string footprint_role(const Part& part, FootprintRole role) {
    if (!part.moving) {
      if (!part.motion) return "own footprint (parked, never moved)";
      return "post footprint of " + part.motion->name.text + " (parked)";
    }
    const char* phase = role == FootprintRole::Pre ? "pre" : role == FootprintRole::Inv ? "inv" : "post";
    return std::string(phase) + " footprint of " + part.motion->name.text;
  }

  std::optional<SymShape> footprint_of(const Part& part, FootprintRole role) {
    if (!part.moving) {
      if (!part.motion) return shape(own_fp(*part.process), part.name);
      return shape(motion_fp(*part.process, *part.motion, FootprintRole::Post), part.name, part.bindings);
    }
    return shape(motion_fp(*part.process, *part.motion, role), part.name,
                 role == FootprintRole::Pre ? part.bindings : part.start_bindings);
  }

  void collision_vcs(std::size_t k, const std::string& ctext, const std::vector<Part>& parts, FormulaId hyp,
                     VcKind kind, FootprintRole role, const char* phase) {
    std::vector<std::optional<SymShape>> fps;
    for (const Part& part : parts) fps.push_back(footprint_of(part, role));
    for (std::size_t i = 0; i < parts.size(); ++i) {
      for (std::size_t j = i + 1; j < parts.size(); ++j) {
        if (!fps[i] || !fps[j]) continue;
        Vc vc;
        vc.kind = kind;
        vc.combination = k;
        vc.id = combo_tag(k) + "/" + vc_kind_name(kind) + "/" + parts[i].name + "/" + parts[j].name;
        vc.title = std::string("no collision in ") + phase + ": " + parts[i].name + " vs " + parts[j].name + " at " + ctext;
        vc.hypothesis = hyp;
        vc.first = parts[i].name;
        vc.second = parts[j].name;
        vc.touching = info_.touching.count({parts[i].name, parts[j].name}) > 0;
        vc.a_role = footprint_role(parts[i], role);
        vc.b_role = footprint_role(parts[j], role);
        add_footprint_vc(std::move(vc), *fps[i], *fps[j]);
      }
      for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        if (!fps[i] || !obstacles_[o]) continue;
        const std::string& oname = info_.obstacles[o]->name.text;
        Vc vc;
        vc.kind = kind;
        vc.combination = k;
        vc.id = combo_tag(k) + "/" + vc_kind_name(kind) + "/" + parts[i].name + "/" + oname;
        vc.title = std::string("no collision in ") + phase + ": " + parts[i].name + " vs obstacle " + oname + " at " + ctext;
        vc.hypothesis = hyp;
        vc.first = parts[i].name;
        vc.second = oname;
        vc.touching = info_.touching.count({parts[i].name, oname}) > 0;
        vc.a_role = footprint_role(parts[i], role);
        vc.b_role = "obstacle";
        add_footprint_vc(std::move(vc), *fps[i], *obstacles_[o]);
      }
    }
  }

  void containment_vcs(std::size_t k, const std::string& ctext, const std::vector<Part>& parts, FormulaId hyp,
                       VcKind kind, FootprintRole role, const char* phase) {
    for (const Part& part : parts) {
      if (!part.moving) continue;
      const auto own = shape(own_fp(*part.process), part.name);
      const auto fp = footprint_of(part, role);
      if (!own || !fp) continue;
      Vc vc;
      vc.kind = kind;
      vc.combination = k;
      vc.id = combo_tag(k) + "/" + vc_kind_name(kind) + "/" + part.name;
      vc.title = part.name + "'s footprint inside its " + phase + " footprint of " + part.motion->name.text + " at " + ctext;
      vc.hypothesis = hyp;
      vc.first = vc.second = part.name;
      vc.a_role = "own footprint";
      vc.b_role = footprint_role(part, role);
      add_footprint_vc(std::move(vc), *own, *fp);
    }
  }

  void load_obstacles() {
    if (obstacles_loaded_) return;
    obstacles_loaded_ = true;
    for (const frontend::ObstacleDecl* o : info_.obstacles) {
      std::optional<SymFrame> root;
      std::string err;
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
      const auto v = model_->evaluate(*o->shape, "", &err, {}, root);
      if (v && std::holds_alternative<SymShape>(*v)) {
        s = std::get<SymShape>(*v);
        out_.obstacles.emplace_back(o->name.text, *s);
      } else {
        error("obstacle " + o->name.text + ": " + err);
      }
      obstacles_.push_back(std::move(s));
    }
  }

  void combination_vcs(std::size_t k) {
    const checker::Combination& combo = out_.combinations[k];
    const std::string ctext = describe(combo);
    const std::string tag = combo_tag(k);
    const std::map<int, TermId> start = to_start();
    std::vector<Part> parts;
    for (const checker::ComboEntry& e : combo) {
      const ResolvedProcess* p = info_.process(e.process);
      if (!p) continue;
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
          error(e.process + ": no motion '" + motion + "' in its type");
          return;
        }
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
      parts.push_back(std::move(part));
    }

    // Pre phase: the state at the start of the round.
    std::vector<FormulaId> pre_hyp;
    for (const Part& part : parts) {
      pre_hyp.push_back(invariant(part.name, Instant::Current));
      if (part.moving) {
        if (const auto a = annotation(*part.process, part.label)) pre_hyp.push_back(*a);
      } else {
        pre_hyp.push_back(parked_state(part));
      }
    }
    const FormulaId hyp_pre = ctx_->conj(pre_hyp);
    std::vector<FormulaId> pres;
    for (const Part& part : parts) {
      if (!part.moving) continue;
      const auto pre = formula(part.motion->pre.get(), part.name, part.bindings);
      if (!pre) continue;
      pres.push_back(*pre);
      Vc vc;
      vc.kind = VcKind::Precondition;
      vc.combination = k;
      vc.id = tag + "/precondition/" + part.name;
      vc.title = "precondition of " + part.motion->name.text + " for " + part.name + " at " + ctext;
      vc.hypothesis = hyp_pre;
      vc.goal = *pre;
      vc.first = part.name;
      out_.vcs.push_back(std::move(vc));
    }
    containment_vcs(k, ctext, parts, hyp_pre, VcKind::PreContainment, FootprintRole::Pre, "pre");
    collision_vcs(k, ctext, parts, hyp_pre, VcKind::PreCollision, FootprintRole::Pre, "pre");

    // The round: the start state is the pre state moved to the @start variables; what no motion
    // modifies keeps its start value (the frame rule).
    std::vector<FormulaId> round{substitute(*ctx_, ctx_->conj(hyp_pre, ctx_->conj(pres)), start)};
    for (const Part& part : parts) {
      round.push_back(invariant(part.name, Instant::Current));
      for (const frontend::StateDecl* s : part.process->type->states) {
        if (part.modifies.count(s->name.text)) continue;
        round.push_back(ctx_->eq(model_->variable(part.name, s->name.text), model_->variable(part.name, s->name.text, Instant::Start)));
      }
    }
    const FormulaId frame = ctx_->conj(round);
    std::vector<FormulaId> invs{frame}, posts{frame};
    for (const Part& part : parts) {
      if (!part.moving) continue;
      if (const auto f = formula(part.motion->inv.get(), part.name, part.start_bindings)) invs.push_back(*f);
      if (const auto f = formula(part.motion->post.get(), part.name, part.start_bindings)) posts.push_back(*f);
    }
    const FormulaId hyp_inv = ctx_->conj(invs);
    const FormulaId hyp_post = ctx_->conj(posts);

    satisfiable_vc(k, VcKind::InvSat, "the invs are satisfiable at " + ctext, hyp_inv);
    containment_vcs(k, ctext, parts, hyp_inv, VcKind::InvContainment, FootprintRole::Inv, "inv");
    collision_vcs(k, ctext, parts, hyp_inv, VcKind::InvCollision, FootprintRole::Inv, "inv");

    satisfiable_vc(k, VcKind::PostSat, "the posts are satisfiable at " + ctext, hyp_post);
    next_annotation_vcs(k, ctext, combo, parts, hyp_post);
    containment_vcs(k, ctext, parts, hyp_post, VcKind::PostContainment, FootprintRole::Post, "post");
    collision_vcs(k, ctext, parts, hyp_post, VcKind::PostCollision, FootprintRole::Post, "post");
  }

  // "The invs (posts) of combination k are satisfiable together": id cK/inv-sat (cK/post-sat).
  void satisfiable_vc(std::size_t k, VcKind kind, std::string title, FormulaId hypothesis) {
    Vc vc;
    vc.kind = kind;
    vc.combination = k;
    vc.id = combo_tag(k) + "/" + vc_kind_name(kind);
    vc.title = std::move(title);
    vc.hypothesis = hypothesis;
    out_.vcs.push_back(std::move(vc));
  }

  void next_annotation_vcs(std::size_t k, const std::string& ctext, const checker::Combination& combo,
                           const std::vector<Part>& parts, FormulaId hyp_post) {
    for (std::size_t i = 0; i < parts.size() && i < combo.size(); ++i) {
      const Part& part = parts[i];
      if (!part.moving || !part.process->program) continue;
      std::set<std::string> seen;
      for (const checker::MotionTarget& t : checker::next_motion_points(*part.process->program, combo[i].loc)) {
        if (t.terminates || !has_annotation(*part.process, t.label)) continue;
        const auto goal = annotation(*part.process, t.label);
        if (!goal) continue;
        std::string id = combo_tag(k) + "/post-implies-next/" + part.name + "/" + *t.label;
        for (int n = 2; !seen.insert(id).second; ++n) id = combo_tag(k) + "/post-implies-next/" + part.name + "/" + *t.label + "#" + std::to_string(n);
        Vc vc;
        vc.kind = VcKind::PostImpliesNext;
        vc.combination = k;
        vc.id = id;
        vc.title = "post implies the annotation of " + *t.label + " for " + part.name + " at " + ctext;
        vc.hypothesis = ctx_->conj(hyp_post, path_conditions(t.conditions));
        vc.goal = *goal;
        vc.first = part.name;
        vc.note = "path to " + where(t.loc);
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

VcSet generate_vcs(const frontend::ModelInfo& info, const checker::CheckResult& communication) {
  VcSet out;
  Generator g(info, communication, out);
  g.run();
  return out;
}

}  // namespace pgcd::geometry
