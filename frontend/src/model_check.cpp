// Semantic checks of models. Each check reports at the position of the offending name; one problem
// is reported once even when inheritance makes the checker see the same member several times.
#include "pgcd/frontend/model_check.h"

#include <algorithm>
#include <functional>
#include <utility>

#include "model_value_check.h"
#include "pgcd/frontend/model_builtins.h"
#include "program_binding_check.h"

namespace pgcd::frontend {

const StateDecl* ResolvedType::state(std::string_view name) const {
  for (const StateDecl* s : states) {
    if (s->name.text == name) return s;
  }
  return nullptr;
}

bool ResolvedType::has_input(std::string_view name) const {
  for (const Name* n : inputs) {
    if (n->text == name) return true;
  }
  return false;
}

const Expr* annotation_at(const ResolvedProcess& p, std::string_view label) {
  if (!p.annotations) return nullptr;
  for (const Annotation& a : p.annotations->annotations) {
    for (const Name& l : a.labels) {
      if (l.text == label) return a.formula.get();
    }
  }
  return nullptr;
}

std::set<std::string> modified_states(const ResolvedType& type, const MotionDecl& motion) {
  std::set<std::string> out;
  if (motion.modifies) {
    for (const Name& n : *motion.modifies) out.insert(n.text);
  } else {
    for (const StateDecl* s : type.states) out.insert(s->name.text);
  }
  return out;
}

const Expr* motion_footprint(const MotionDecl& motion, FootprintRole role) {
  for (std::size_t i = 0; i < motion.footprints.size(); ++i) {
    const bool shared = motion.footprint_all_roles && i == 0;
    if (!shared && motion.footprints[i].role == role) return motion.footprints[i].shape.get();
  }
  if (motion.footprint_all_roles) return motion.footprints[0].shape.get();
  return nullptr;
}

const ResolvedProcess* ModelInfo::process(std::string_view name) const {
  for (const ResolvedProcess& p : processes) {
    if (p.decl->name.text == name) return &p;
  }
  return nullptr;
}

SourceFilePtr ModelInfo::file_of(const Expr& e) const {
  const auto it = files.find(&e);
  return it == files.end() ? nullptr : it->second;
}

Diagnostic error_at(const ModelInfo& info, const Expr& e, std::string message) {
  return {Severity::Error, info.file_of(e), e.range.begin, std::move(message)};
}

namespace {

std::string a_sort(Sort sort) {
  return std::string("a ") + sort_name(sort);
}

bool is_macro_param(const MacroDecl& macro, const std::string& name) {
  for (const Name& p : macro.params) {
    if (p.text == name) return true;
  }
  return false;
}

bool is_motion_param(const MotionDecl& motion, const std::string& name) {
  for (const MotionParam& p : motion.params) {
    if (p.name.text == name) return true;
  }
  return false;
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// What a name in a type stands for; used to report two members with one name.
enum class MemberKind { Param, State, Input, Macro, Frame, Motion };

const char* member_kind_name(MemberKind kind) {
  switch (kind) {
    case MemberKind::Param: return "parameter";
    case MemberKind::State: return "state variable";
    case MemberKind::Input: return "input";
    case MemberKind::Macro: return "definition";
    case MemberKind::Frame: return "frame";
    case MemberKind::Motion: return "motion";
  }
  return "member";
}

struct Scope {
  const ResolvedType* type = nullptr;
  const MotionDecl* motion = nullptr;
  const MacroDecl* macro = nullptr;
  bool top = false;  // outside types: `P.v` and `world.m` are allowed
  const Name* trajectory_time = nullptr;  // in a trajectory: the name of its normalised time (a scalar)
};

class Checker {
 public:
  Checker(const Model& model, Diagnostics& diags) : model_(model), diags_(diags) {}

  std::optional<ModelInfo> run() {
    collect_types();
    for (const auto& [name, decl] : type_decls_) resolve_type(name);
    for (auto& [name, type] : info_.types) check_type(type);
    const ModelFile& main = *model_.files.back();
    main_ = main.file;
    check_world(main);
    check_processes(main);
    check_obstacles(main);
    check_connects(main);
    check_touchings(main);
    check_initials(main);
    check_annotations(main);
    check_programs();
    if (failed_) return std::nullopt;
    return std::move(info_);
  }

 private:
  // ------------------------------------------------------------ reporting

  void error(const SourceFilePtr& file, SourcePos pos, const std::string& message) {
    const std::string key = (file ? file->path : std::string()) + ":" + std::to_string(pos.line) + ":" +
                            std::to_string(pos.col) + ":" + message;
    failed_ = true;
    if (!reported_.insert(key).second) return;
    diags_.error(file, pos, message);
  }
  void note(const SourceFilePtr& file, SourcePos pos, const std::string& message) { diags_.note(file, pos, message); }
  void duplicate(const SourceFilePtr& file, const Name& name, const SourceFilePtr& first_file, const Name& first,
                 const std::string& what) {
    const std::size_t before = diags_.error_count();
    error(file, name.range.begin, "duplicate definition of " + what + " '" + name.text + "'");
    if (diags_.error_count() != before) note(first_file, first.range.begin, "previous definition is here");
  }

  // ------------------------------------------------------------ types

  void collect_types() {
    for (const auto& file : model_.files) {
      for (const TypeDecl& type : file->types) {
        file_of_[&type] = file->file;
        const auto [it, inserted] = type_decls_.emplace(type.name.text, &type);
        if (!inserted) duplicate(file->file, type.name, file_of_[it->second], it->second->name, "type");
      }
    }
  }

  // Flattens `name` along its bases; memoised. Returns null for an unknown type or a cycle.
  const ResolvedType* resolve_type(const std::string& name) {
    if (const auto it = info_.types.find(name); it != info_.types.end()) return &it->second;
    const auto decl_it = type_decls_.find(name);
    if (decl_it == type_decls_.end()) return nullptr;
    const TypeDecl* decl = decl_it->second;
    const SourceFilePtr& file = file_of_[decl];
    if (!resolving_.insert(name).second) {
      error(file, decl->name.range.begin, "inheritance cycle: type '" + name + "' extends itself");
      return nullptr;
    }
    ResolvedType type;
    std::map<std::string, std::pair<MemberKind, std::pair<SourceFilePtr, const Name*>>> names;
    if (decl->base) {
      const ResolvedType* base = nullptr;
      if (type_decls_.count(decl->base->text) == 0) {
        error(file, decl->base->range.begin, "unknown type '" + decl->base->text + "'");
      } else {
        base = resolve_type(decl->base->text);
      }
      if (base) {
        type = *base;
        base_names(type, names);
      }
    }
    resolving_.erase(name);
    type.decl = decl;
    type.chain.push_back(decl);
    add_members(type, *decl, file, names);
    return &info_.types.emplace(name, std::move(type)).first->second;
  }

  using NameTable = std::map<std::string, std::pair<MemberKind, std::pair<SourceFilePtr, const Name*>>>;

  void base_names(const ResolvedType& base, NameTable& names) {
    for (const TypeDecl* d : base.chain) {
      const SourceFilePtr& f = file_of_[d];
      for (const ParamDecl& p : d->params) names[p.name.text] = {MemberKind::Param, {f, &p.name}};
      for (const StateDecl& s : d->states) names[s.name.text] = {MemberKind::State, {f, &s.name}};
      for (const Name& i : d->inputs) names[i.text] = {MemberKind::Input, {f, &i}};
      for (const MacroDecl& m : d->macros) names[m.name.text] = {MemberKind::Macro, {f, &m.name}};
      for (const FrameDecl& fr : d->frames) names[fr.name.text] = {MemberKind::Frame, {f, &fr.name}};
      for (const MotionDecl& mo : d->motions) names[mo.name.text] = {MemberKind::Motion, {f, &mo.name}};
    }
  }

  // Adds the members `decl` declares itself. A derived type may redefine parameters and definitions
  // of its bases (docs §5); every other clash is a duplicate.
  void add_members(ResolvedType& type, const TypeDecl& decl, const SourceFilePtr& file, NameTable& names) {
    std::set<std::string> own;
    auto claim = [&](const Name& name, MemberKind kind) {
      const auto it = names.find(name.text);
      const bool redefinable = kind == MemberKind::Param || kind == MemberKind::Macro;
      if (it != names.end()) {
        const bool inherited = own.count(name.text) == 0;
        if (!(inherited && redefinable && it->second.first == kind)) {
          duplicate(file, name, it->second.second.first, *it->second.second.second, member_kind_name(kind));
          return false;
        }
      }
      if (name.text == kPi || name.text == kRootFrame || name.text == kWorldFrame) {
        error(file, name.range.begin, "'" + name.text + "' is predefined and cannot be redefined");
        return false;
      }
      names[name.text] = {kind, {file, &name}};
      own.insert(name.text);
      return true;
    };
    // Claims are made in source order, so that the later of two clashing members is the one reported.
    std::vector<std::pair<const Name*, MemberKind>> claims;
    for (const ParamDecl& p : decl.params) claims.push_back({&p.name, MemberKind::Param});
    for (const StateDecl& s : decl.states) claims.push_back({&s.name, MemberKind::State});
    for (const Name& i : decl.inputs) claims.push_back({&i, MemberKind::Input});
    for (const MacroDecl& m : decl.macros) claims.push_back({&m.name, MemberKind::Macro});
    for (const FrameDecl& f : decl.frames) claims.push_back({&f.name, MemberKind::Frame});
    for (const MotionDecl& m : decl.motions) claims.push_back({&m.name, MemberKind::Motion});
    std::stable_sort(claims.begin(), claims.end(), [](const auto& x, const auto& y) {
      const SourcePos a = x.first->range.begin, b = y.first->range.begin;
      return a.line < b.line || (a.line == b.line && a.col < b.col);
    });
    std::set<const Name*> accepted;
    for (const auto& [name, kind] : claims) {
      if (claim(*name, kind)) accepted.insert(name);
    }
    for (const ParamDecl& p : decl.params) {
      if (accepted.count(&p.name)) type.params[p.name.text] = &p;
    }
    for (const StateDecl& s : decl.states) {
      if (accepted.count(&s.name)) type.states.push_back(&s);
    }
    for (const Name& i : decl.inputs) {
      if (accepted.count(&i)) type.inputs.push_back(&i);
    }
    for (const ExprPtr& inv : decl.invariants) type.invariants.push_back(inv.get());
    for (const MacroDecl& m : decl.macros) {
      if (accepted.count(&m.name)) type.macros[m.name.text] = &m;
    }
    for (const FrameDecl& f : decl.frames) {
      if (accepted.count(&f.name)) {
        type.frames.push_back(&f);
        type.frame_by_name[f.name.text] = &f;
      }
    }
    bool own_seen = false, abstract_seen = false;
    for (const FootprintDecl& fp : decl.footprints) {
      bool& seen = fp.role == FootprintRole::Own ? own_seen : abstract_seen;
      if (seen) {
        error(file, fp.range.begin, std::string("duplicate definition of the ") + footprint_role_name(fp.role) +
                                        " footprint of '" + decl.name.text + "'");
        continue;
      }
      seen = true;
      (fp.role == FootprintRole::Own ? type.own : type.abstract) = &fp;
    }
    for (const MotionDecl& m : decl.motions) {
      if (accepted.count(&m.name)) type.motions[m.name.text] = &m;
    }
  }

  void check_type(const ResolvedType& type) {
    for (const TypeDecl* decl : type.chain) {
      const SourceFilePtr& file = file_of_[decl];
      Scope scope{&type, nullptr, nullptr, false};
      for (const ParamDecl& p : decl->params) expect(*p.value, Sort::Scalar, scope, file);
      for (const StateDecl& s : decl->states) {
        if (s.lower) expect(*s.lower, Sort::Scalar, scope, file);
        if (s.upper) expect(*s.upper, Sort::Scalar, scope, file);
      }
      for (const ExprPtr& inv : decl->invariants) expect(*inv, Sort::Bool, scope, file);
      for (const MacroDecl& m : decl->macros) {
        const auto it = type.macros.find(m.name.text);
        if (it == type.macros.end() || it->second != &m) continue;  // overridden: checked where it wins
        macro_sort(type, m, file);
      }
      for (const FrameDecl& f : decl->frames) {
        expect(*f.value, Sort::Frame, scope, file);
        check_frame_cycle(type, f, file);
      }
      for (const FootprintDecl& fp : decl->footprints) expect(*fp.shape, Sort::Shape, scope, file);
      for (const MotionDecl& m : decl->motions) check_motion(type, m, file);
    }
  }

  void check_frame_cycle(const ResolvedType& type, const FrameDecl& frame, const SourceFilePtr& file) {
    std::set<std::string> seen{frame.name.text};
    const FrameDecl* current = &frame;
    while (current) {
      const Expr* e = current->value.get();
      while (e->kind == ExprKind::Binary && e->binary_op == BinaryOp::Mul) e = e->args[0].get();
      if (e->kind != ExprKind::Ident) return;
      const auto it = type.frame_by_name.find(e->text);
      if (it == type.frame_by_name.end()) return;
      if (!seen.insert(e->text).second) {
        error(file, frame.name.range.begin, "frame '" + frame.name.text + "' depends on itself");
        return;
      }
      current = it->second;
    }
  }

  void check_motion(const ResolvedType& type, const MotionDecl& motion, const SourceFilePtr& file) {
    std::map<std::string, const Name*> params;
    for (const MotionParam& p : motion.params) {
      if (!params.emplace(p.name.text, &p.name).second) {
        duplicate(file, p.name, file, *params[p.name.text], "parameter");
      }
      if (p.frame && p.frame->text != kRootFrame && p.frame->text != kWorldFrame &&
          type.frame_by_name.count(p.frame->text) == 0) {
        error(file, p.frame->range.begin, "unknown frame '" + p.frame->text + "'");
      }
    }
    if (motion.modifies) {
      for (const Name& n : *motion.modifies) check_modified(type, n, file);
    }
    Scope scope{&type, &motion, nullptr, false};
    for (const ExprPtr* f : {&motion.pre, &motion.inv, &motion.post}) {
      if (*f) expect(**f, Sort::Bool, scope, file);
    }
    for (const FootprintDecl& fp : motion.footprints) expect(*fp.shape, Sort::Shape, scope, file);
    if (motion.duration_min) expect(*motion.duration_min, Sort::Scalar, scope, file);
    if (motion.duration_max) expect(*motion.duration_max, Sort::Scalar, scope, file);
    check_trajectories(type, motion, file);
  }

  // `trajectory x(s) = e`: x is a state variable the motion modifies; e a scalar of s, the parameters and
  // the state at the motion's start.
  void check_trajectories(const ResolvedType& type, const MotionDecl& motion, const SourceFilePtr& file) {
    const std::set<std::string> modified = modified_states(type, motion);
    for (const TrajectoryDecl& t : motion.trajectories) {
      if (!type.state(t.var.text)) {
        error(file, t.var.range.begin, "'" + t.var.text + "' is not a state variable of '" + type.decl->name.text + "'");
      } else if (!modified.count(t.var.text)) {
        error(file, t.var.range.begin, "motion '" + motion.name.text + "' does not modify '" + t.var.text +
                                           "'; a trajectory moves only what the motion modifies");
      }
      const std::string& time = t.time.text;
      if (is_motion_param(motion, time) || type.state(time) || type.has_input(time) || type.params.count(time) ||
          type.macros.count(time) || type.frame_by_name.count(time)) {
        error(file, t.time.range.begin, "the trajectory's time '" + time + "' hides a name of '" + type.decl->name.text +
                                            "' or of the motion; choose another name");
        continue;
      }
      Scope scope{&type, &motion, nullptr, false, &t.time};
      expect(*t.value, Sort::Scalar, scope, file);
    }
  }

  void check_modified(const ResolvedType& type, const Name& name, const SourceFilePtr& file) {
    const std::string& owner = type.decl->name.text;
    if (name.text.find('.') != std::string::npos) {
      error(file, name.range.begin, "'" + name.text + "' is a variable of another component; a motion of '" + owner +
                                        "' may modify only its own state variables");
    } else if (type.has_input(name.text)) {
      error(file, name.range.begin, "'" + name.text + "' is an input of '" + owner +
                                        "', not a state variable; a motion cannot modify it");
    } else if (!type.state(name.text)) {
      error(file, name.range.begin, "'" + name.text + "' is not a state variable of '" + owner + "'");
    }
  }

  // ------------------------------------------------------------ sorts

  // The sort of a definition's body in `type` (late binding); memoised, with cycle detection.
  std::optional<Sort> macro_sort(const ResolvedType& type, const MacroDecl& macro, const SourceFilePtr& file) {
    const auto key = std::make_pair(&type, &macro);
    if (const auto it = macro_sorts_.find(key); it != macro_sorts_.end()) return it->second;
    if (!macros_in_progress_.insert(key).second) {
      error(file, macro.name.range.begin, "definition '" + macro.name.text + "' depends on itself");
      return std::nullopt;
    }
    const SourceFilePtr& macro_file = file_of_member(type, macro);
    Scope scope{&type, nullptr, &macro, false};
    std::optional<Sort> sort = infer(*macro.body, scope, macro_file);
    if (sort && macro.is_shape && *sort != Sort::Shape) {
      error(macro_file, macro.body->range.begin, "expected a shape, found " + a_sort(*sort));
      sort.reset();
    }
    if (sort && !macro.is_shape && *sort == Sort::Shape) {
      error(macro_file, macro.name.range.begin, "'" + macro.name.text + "' is a shape; declare it with 'shape'");
      sort.reset();
    }
    macros_in_progress_.erase(key);
    macro_sorts_[key] = sort;
    return sort;
  }

  const SourceFilePtr& file_of_member(const ResolvedType& type, const MacroDecl& macro) {
    for (const TypeDecl* d : type.chain) {
      for (const MacroDecl& m : d->macros) {
        if (&m == &macro) return file_of_[d];
      }
    }
    return main_;
  }

  void expect(const Expr& e, Sort wanted, const Scope& scope, const SourceFilePtr& file) {
    const std::optional<Sort> sort = infer(e, scope, file);
    if (sort && *sort != wanted) {
      error(file, e.range.begin, "expected " + a_sort(wanted) + ", found " + a_sort(*sort));
    }
  }

  std::optional<Sort> record(const Expr& e, std::optional<Sort> sort) {
    if (sort) info_.sorts[&e] = *sort;
    return sort;
  }

  std::optional<Sort> infer(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    record_file(e, file);
    return record(e, infer_uncached(e, scope, file));
  }

  // Gives `e` and every node below it `file`, also the nodes whose sort is never inferred (the process
  // name of `P.v`, the argument of start()), so that an error found later at any of them has its file.
  // A node that has its file already heads a subtree done before: the expressions are walked once.
  void record_file(const Expr& e, const SourceFilePtr& file) {
    if (!info_.files.emplace(&e, file).second) return;
    for (const ExprPtr& arg : e.args) record_file(*arg, file);
  }

  std::optional<Sort> infer_uncached(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    switch (e.kind) {
      case ExprKind::Number: return Sort::Scalar;
      case ExprKind::Bool: return Sort::Bool;
      case ExprKind::String:
        error(file, e.range.begin, "a string has no meaning in a model");
        return std::nullopt;
      case ExprKind::Ident: return infer_name(e, scope, file);
      case ExprKind::Field: return infer_field(e, scope, file);
      case ExprKind::Unary: {
        const std::optional<Sort> operand = infer(*e.args[0], scope, file);
        if (!operand) return std::nullopt;
        if (e.unary_op == UnaryOp::Not) return require(*e.args[0], *operand, {Sort::Bool}, file);
        return require(*e.args[0], *operand, {Sort::Scalar, Sort::Vector}, file);
      }
      case ExprKind::Binary: return infer_binary(e, scope, file);
      case ExprKind::Call: return infer_call(e, scope, file);
    }
    return std::nullopt;
  }

  // Reports unless `sort` is one of `allowed`; returns `sort` when it is.
  std::optional<Sort> require(const Expr& e, Sort sort, std::initializer_list<Sort> allowed, const SourceFilePtr& file) {
    for (Sort s : allowed) {
      if (s == sort) return sort;
    }
    std::string wanted;
    std::size_t i = 0;
    for (Sort s : allowed) {
      wanted += (i == 0 ? "" : (i + 1 == allowed.size() ? " or " : ", ")) + a_sort(s);
      ++i;
    }
    error(file, e.range.begin, "expected " + wanted + ", found " + a_sort(sort));
    return std::nullopt;
  }

  std::optional<Sort> infer_name(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    const std::string& name = e.text;
    if (scope.macro) {
      for (const Name& p : scope.macro->params) {
        if (p.text == name) return Sort::Scalar;
      }
    }
    if (scope.trajectory_time && scope.trajectory_time->text == name) return Sort::Scalar;
    if (scope.motion) {
      for (const MotionParam& p : scope.motion->params) {
        if (p.name.text == name) return p.sort;
      }
    }
    if (scope.type) {
      if (const std::optional<Sort> sort = member_sort(*scope.type, name, e, file)) return *sort;
      if (scope.type->params.count(name) || scope.type->macros.count(name) || scope.type->state(name) ||
          scope.type->has_input(name) || scope.type->frame_by_name.count(name)) {
        return std::nullopt;  // a member whose error is reported already
      }
    }
    if (name == kPi) return Sort::Scalar;
    if (name == kRootFrame || name == kWorldFrame) return Sort::Frame;
    if (scope.top && info_.world_mounts.count(name) == 0 && process_decls_.count(name) != 0) {
      error(file, e.range.begin, "'" + name + "' is a process; name one of its variables or frames as '" + name + ".v'");
      return std::nullopt;
    }
    error(file, e.range.begin, "unknown name '" + name + "'");
    return std::nullopt;
  }

  // The sort of member `name` of `type` (nullopt if it is none, or on an error already reported).
  std::optional<Sort> member_sort(const ResolvedType& type, const std::string& name, const Expr& use,
                                  const SourceFilePtr& file) {
    if (type.params.count(name) || type.state(name) || type.has_input(name)) return Sort::Scalar;
    if (type.frame_by_name.count(name)) return Sort::Frame;
    if (const auto it = type.macros.find(name); it != type.macros.end()) {
      if (!it->second->params.empty() && use.kind != ExprKind::Call) {
        error(file, use.range.begin, "'" + name + "' takes " + plural(it->second->params.size(), "argument") +
                                         "; call it as " + name + "(...)");
        return std::nullopt;
      }
      return macro_sort(type, *it->second, file);
    }
    return std::nullopt;
  }

  std::optional<Sort> infer_field(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    const Expr& object = *e.args[0];
    if (!scope.top) {
      error(file, e.range.begin, "a type cannot refer to other components ('" + (object.kind == ExprKind::Ident ? object.text : std::string("...")) + "." + e.text + "')");
      return std::nullopt;
    }
    if (object.kind != ExprKind::Ident) {
      error(file, object.range.begin, "expected a process name or 'world' before '." + e.text + "'");
      return std::nullopt;
    }
    if (object.text == kWorldFrame) {
      if (info_.world_mounts.count(e.text)) return Sort::Frame;
      error(file, e.range.begin, "the world has no mount '" + e.text + "'");
      return std::nullopt;
    }
    const auto it = process_decls_.find(object.text);
    if (it == process_decls_.end()) {
      error(file, object.range.begin, "unknown process '" + object.text + "'");
      return std::nullopt;
    }
    const ResolvedType* type = resolved_type_of(*it->second);
    if (!type) return std::nullopt;
    if (const std::optional<Sort> sort = member_sort(*type, e.text, e, file)) return *sort;
    error(file, e.range.begin, "process '" + object.text + "' has no variable, parameter, definition or frame '" +
                                   e.text + "'");
    return std::nullopt;
  }

  std::optional<Sort> infer_binary(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    const std::optional<Sort> l = infer(*e.args[0], scope, file);
    const std::optional<Sort> r = infer(*e.args[1], scope, file);
    if (!l || !r) return std::nullopt;
    const Expr& le = *e.args[0];
    const Expr& re = *e.args[1];
    auto mismatch = [&]() -> std::optional<Sort> {
      error(file, re.range.begin, std::string("cannot apply '") + spelling(e.binary_op) + "' to " + a_sort(*l) +
                                      " and " + a_sort(*r));
      return std::nullopt;
    };
    const Sort S = Sort::Scalar, P = Sort::Point, V = Sort::Vector, F = Sort::Frame, B = Sort::Bool;
    switch (e.binary_op) {
      case BinaryOp::Add:
        if (*l == S && *r == S) return S;
        if ((*l == P && *r == V) || (*l == V && *r == P)) return P;
        if (*l == V && *r == V) return V;
        return mismatch();
      case BinaryOp::Sub:
        if (*l == S && *r == S) return S;
        if (*l == P && *r == P) return V;
        if (*l == P && *r == V) return P;
        if (*l == V && *r == V) return V;
        return mismatch();
      case BinaryOp::Mul:
        if (*l == S && *r == S) return S;
        if ((*l == S && *r == V) || (*l == V && *r == S)) return V;
        if (*l == F && *r == F) {
          if (re.kind != ExprKind::Call || !transform_kind(re.text)) {
            error(file, re.range.begin, "only the first factor of a frame product may name a frame; the others must be "
                                        "translate, rotx, roty or rotz");
            return std::nullopt;
          }
          return F;
        }
        return mismatch();
      case BinaryOp::Div:
        if (*l == S && *r == S) return S;
        if (*l == V && *r == S) return V;
        return mismatch();
      case BinaryOp::Mod:
      case BinaryOp::Pow:
        if (*l == S && *r == S) return S;
        return mismatch();
      case BinaryOp::Lt:
      case BinaryOp::Le:
      case BinaryOp::Gt:
      case BinaryOp::Ge:
      case BinaryOp::Eq:
      case BinaryOp::Ne:
        if (!require(le, *l, {S}, file) || !require(re, *r, {S}, file)) return std::nullopt;
        return B;
      case BinaryOp::And:
      case BinaryOp::Or:
        if (!require(le, *l, {B}, file) || !require(re, *r, {B}, file)) return std::nullopt;
        return B;
    }
    return std::nullopt;
  }

  std::optional<Sort> infer_call(const Expr& e, const Scope& scope, const SourceFilePtr& file) {
    const MacroDecl* macro = nullptr;
    if (scope.type) {
      if (const auto it = scope.type->macros.find(e.text); it != scope.type->macros.end()) macro = it->second;
    }
    if (macro) {
      if (macro->params.size() != e.args.size()) {
        error(file, e.range.begin, "'" + e.text + "' takes " + plural(macro->params.size(), "argument") + ", got " +
                                       std::to_string(e.args.size()));
        for (const ExprPtr& a : e.args) infer(*a, scope, file);
        return std::nullopt;
      }
      bool ok = true;
      for (const ExprPtr& a : e.args) {
        const std::optional<Sort> s = infer(*a, scope, file);
        if (s && *s != Sort::Scalar) {
          error(file, a->range.begin, "expected a scalar, found " + a_sort(*s));
          ok = false;
        }
      }
      const std::optional<Sort> result = macro_sort(*scope.type, *macro, file);
      return ok ? result : std::nullopt;
    }
    if (e.text == "start") {
      const bool state_arg = e.args.size() == 1 && e.args[0]->kind == ExprKind::Ident && scope.type &&
                             scope.type->state(e.args[0]->text) && !(scope.macro && is_macro_param(*scope.macro, e.args[0]->text)) &&
                             !(scope.motion && is_motion_param(*scope.motion, e.args[0]->text));
      if (!state_arg) {
        error(file, e.range.begin, "the argument of 'start' must be one of the component's state variables");
        return std::nullopt;
      }
      record(*e.args[0], Sort::Scalar);
      return Sort::Scalar;
    }
    const std::vector<Signature>& overloads = builtin_signatures(e.text);
    if (overloads.empty()) {
      error(file, e.range.begin, "unknown function '" + e.text + "'");
      for (const ExprPtr& a : e.args) infer(*a, scope, file);
      return std::nullopt;
    }
    const Signature* match = nullptr;
    for (const Signature& s : overloads) {
      if (e.args.size() == s.params.size() || (s.repeat && e.args.size() >= s.params.size())) match = &s;
    }
    if (!match) {
      std::string counts;
      for (std::size_t i = 0; i < overloads.size(); ++i) {
        if (i > 0) counts += " or ";
        counts += (overloads[i].repeat ? "at least " : "") + std::to_string(overloads[i].params.size());
      }
      error(file, e.range.begin, "'" + e.text + "' takes " + counts + " argument" +
                                     (overloads.size() == 1 && overloads[0].params.size() == 1 && !overloads[0].repeat ? "" : "s") +
                                     ", got " + std::to_string(e.args.size()));
      for (const ExprPtr& a : e.args) infer(*a, scope, file);
      return std::nullopt;
    }
    bool ok = true;
    for (std::size_t i = 0; i < e.args.size(); ++i) {
      const Sort wanted = match->params[std::min(i, match->params.size() - 1)];
      const std::optional<Sort> s = infer(*e.args[i], scope, file);
      if (!s) {
        ok = false;
      } else if (match->points_allowed) {
        ok = require(*e.args[i], *s, {Sort::Point, Sort::Shape}, file).has_value() && ok;
      } else if (*s != wanted) {
        error(file, e.args[i]->range.begin, "expected " + a_sort(wanted) + ", found " + a_sort(*s));
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return match->result;
  }

  // ------------------------------------------------------------ the system

  const ResolvedType* resolved_type_of(const ProcessDecl& p) {
    const auto it = info_.types.find(p.type.text);
    return it == info_.types.end() ? nullptr : &it->second;
  }

  void check_world(const ModelFile& main) {
    std::map<std::string, const Name*> seen;
    for (const WorldMount& m : main.world_mounts) {
      if (!seen.emplace(m.name.text, &m.name).second) {
        duplicate(main.file, m.name, main.file, *seen[m.name.text], "world mount");
        continue;
      }
      info_.world_mounts[m.name.text] = &m;
    }
    for (const WorldMount& m : main.world_mounts) expect(*m.value, Sort::Frame, Scope{nullptr, nullptr, nullptr, true}, main.file);
  }

  // Names a place: the world, a world mount, or a mount of another process.
  bool check_place(const Place& place, const SourceFilePtr& file, std::string& parent, std::string& mount) {
    if (!place.component) {
      if (place.mount && info_.world_mounts.count(place.mount->text) == 0) {
        error(file, place.mount->range.begin, "the world has no mount '" + place.mount->text + "'");
        return false;
      }
      parent.clear();
      mount = place.mount ? place.mount->text : "";
      return true;
    }
    const auto it = process_decls_.find(place.component->text);
    if (it == process_decls_.end()) {
      error(file, place.component->range.begin, "unknown process '" + place.component->text + "'");
      return false;
    }
    const ResolvedType* type = resolved_type_of(*it->second);
    if (!type) return false;
    const auto f = type->frame_by_name.find(place.mount->text);
    if (f == type->frame_by_name.end() || !f->second->is_mount) {
      error(file, place.mount->range.begin, "'" + place.component->text + "' (type '" + type->decl->name.text +
                                                "') has no mount '" + place.mount->text + "'");
      return false;
    }
    parent = place.component->text;
    mount = place.mount->text;
    return true;
  }

  void check_processes(const ModelFile& main) {
    std::map<std::string, const Name*> names;
    for (const ProcessDecl& p : main.processes) {
      if (!names.emplace(p.name.text, &p.name).second) {
        duplicate(main.file, p.name, main.file, *names[p.name.text], "process");
        continue;
      }
      process_decls_[p.name.text] = &p;
    }
    for (const ObstacleDecl& o : main.obstacles) {
      if (!names.emplace(o.name.text, &o.name).second) {
        duplicate(main.file, o.name, main.file, *names[o.name.text], "component");
        continue;
      }
      obstacle_names_.insert(o.name.text);
    }
    std::vector<ResolvedProcess> unordered;
    for (const auto& [name, decl] : process_decls_) {
      (void)name;
      ResolvedProcess rp;
      rp.decl = decl;
      if (info_.types.count(decl->type.text) == 0) {
        error(main.file, decl->type.range.begin, "unknown type '" + decl->type.text + "'");
        continue;
      }
      rp.type = &info_.types.at(decl->type.text);
      if (!rp.type->own) {
        error(main.file, decl->type.range.begin,
              "type '" + decl->type.text + "' has no own footprint; a process needs one (footprint own = ...)");
      }
      for (const auto& [pname, param] : rp.type->params) rp.param_values[pname] = param->value.get();
      for (const ParamDecl& o : decl->overrides) {
        if (rp.type->params.count(o.name.text) == 0) {
          error(main.file, o.name.range.begin, "type '" + decl->type.text + "' has no parameter '" + o.name.text + "'");
          continue;
        }
        expect(*o.value, Sort::Scalar, Scope{rp.type, nullptr, nullptr, false}, main.file);
        rp.param_values[o.name.text] = o.value.get();
      }
      if (!check_place(decl->place, main.file, rp.parent, rp.mount)) continue;
      rp.program = model_.program(*decl);
      unordered.push_back(rp);
    }
    order_processes(main, unordered);
  }

  // Parents before children; a cycle is reported once, at the process where it is found.
  void order_processes(const ModelFile& main, std::vector<ResolvedProcess>& unordered) {
    std::map<std::string, ResolvedProcess*> by_name;
    for (ResolvedProcess& p : unordered) by_name[p.decl->name.text] = &p;
    std::set<std::string> placed, cyclic;
    std::function<bool(ResolvedProcess&, std::vector<std::string>&)> visit = [&](ResolvedProcess& p,
                                                                                std::vector<std::string>& path) {
      const std::string& name = p.decl->name.text;
      if (placed.count(name)) return true;
      for (const std::string& q : path) {
        if (q == name) {
          std::vector<std::string> items;
          bool in = false;
          for (const std::string& r : path) {
            if (r == name) in = true;
            if (in) items.push_back(r);
          }
          items.push_back(name);
          std::string cycle = "'" + items[0] + "' is on '" + items[1] + "'";
          for (std::size_t i = 2; i < items.size(); ++i) cycle += ", which is on '" + items[i] + "'";
          error(main.file, p.decl->place.range.begin, "attachment cycle: " + cycle);
          for (const std::string& r : path) cyclic.insert(r);
          return false;
        }
      }
      if (cyclic.count(name)) return false;
      if (!p.parent.empty()) {
        const auto it = by_name.find(p.parent);
        if (it == by_name.end()) return false;  // its parent has an error already
        path.push_back(name);
        const bool ok = visit(*it->second, path);
        path.pop_back();
        if (!ok) return false;
      }
      placed.insert(name);
      info_.processes.push_back(p);
      return true;
    };
    for (const ProcessDecl& decl : main.processes) {
      const auto it = by_name.find(decl.name.text);
      if (it == by_name.end()) continue;
      std::vector<std::string> path;
      visit(*it->second, path);
    }
  }

  void check_obstacles(const ModelFile& main) {
    for (const ObstacleDecl& o : main.obstacles) {
      std::string parent, mount;
      if (!check_place(o.place, main.file, parent, mount)) continue;
      expect(*o.shape, Sort::Shape, Scope{nullptr, nullptr, nullptr, true}, main.file);
      info_.obstacles.push_back(&o);
    }
  }

  const ResolvedProcess* process_named(const Name& name, const SourceFilePtr& file) {
    if (const ResolvedProcess* p = info_.process(name.text)) return p;
    if (process_decls_.count(name.text) == 0) error(file, name.range.begin, "unknown process '" + name.text + "'");
    return nullptr;
  }

  void check_connects(const ModelFile& main) {
    for (const ConnectDecl& c : main.connects) {
      const ResolvedProcess* from = process_named(c.from_component, main.file);
      const ResolvedProcess* to = process_named(c.to_component, main.file);
      if (from && !from->type->state(c.from_var.text)) {
        error(main.file, c.from_var.range.begin,
              "'" + c.from_var.text + "' is not a state variable of '" + c.from_component.text + "'");
      }
      if (to && !to->type->has_input(c.to_input.text)) {
        error(main.file, c.to_input.range.begin, "'" + c.to_input.text + "' is not an input of '" + c.to_component.text + "'");
      }
      if (from && to && from == to) {
        error(main.file, c.to_component.range.begin, "a connection joins two different processes");
      }
      const std::pair<std::string, std::string> input{c.to_component.text, c.to_input.text};
      if (!info_.connections.emplace(input, std::pair{c.from_component.text, c.from_var.text}).second) {
        error(main.file, c.to_input.range.begin,
              "input '" + c.to_component.text + "." + c.to_input.text + "' is already connected");
      }
    }
  }

  void check_touchings(const ModelFile& main) {
    for (const TouchingDecl& t : main.touchings) {
      bool ok = true;
      for (const Name* n : {&t.first, &t.second}) {
        if (process_decls_.count(n->text) == 0 && obstacle_names_.count(n->text) == 0) {
          error(main.file, n->range.begin, "unknown process or obstacle '" + n->text + "'");
          ok = false;
        }
      }
      if (ok && t.first.text == t.second.text) {
        error(main.file, t.second.range.begin, "'touching' needs two different components");
        ok = false;
      }
      if (ok) {
        info_.touching.insert({t.first.text, t.second.text});
        info_.touching.insert({t.second.text, t.first.text});
      }
    }
  }

  ResolvedProcess* mutable_process(const std::string& name) {
    for (ResolvedProcess& p : info_.processes) {
      if (p.decl->name.text == name) return &p;
    }
    return nullptr;
  }

  void check_initials(const ModelFile& main) {
    std::map<std::string, const Name*> seen_process;
    for (const InitialDecl& init : main.initials) {
      if (!seen_process.emplace(init.process.text, &init.process).second) {
        duplicate(main.file, init.process, main.file, *seen_process[init.process.text], "initial state of");
        continue;
      }
      const ResolvedProcess* p = process_named(init.process, main.file);
      if (!p) continue;
      mutable_process(init.process.text)->initial = &init;
      std::map<std::string, const Name*> seen;
      for (const Assignment& a : init.values) {
        if (!p->type->state(a.var.text)) {
          error(main.file, a.var.range.begin, "'" + a.var.text + "' is not a state variable of '" + init.process.text + "'");
        } else if (!seen.emplace(a.var.text, &a.var).second) {
          duplicate(main.file, a.var, main.file, *seen[a.var.text], "initial value of");
        }
        expect(*a.value, Sort::Scalar, Scope{p->type, nullptr, nullptr, true}, main.file);
      }
    }
  }

  void check_annotations(const ModelFile& main) {
    std::map<std::string, const Name*> seen_process;
    for (const AnnotateDecl& decl : main.annotates) {
      if (!seen_process.emplace(decl.process.text, &decl.process).second) {
        duplicate(main.file, decl.process, main.file, *seen_process[decl.process.text], "annotations of");
        continue;
      }
      const ResolvedProcess* p = process_named(decl.process, main.file);
      if (!p) continue;
      mutable_process(decl.process.text)->annotations = &decl;
      std::set<std::string> labels, motion_points;
      if (p->program) collect_labels(p->program->body, labels, motion_points);
      std::map<std::string, const Name*> seen;
      for (const Annotation& a : decl.annotations) {
        for (const Name& label : a.labels) {
          if (p->program && labels.count(label.text) == 0) {
            error(main.file, label.range.begin, "the program of '" + decl.process.text + "' has no label '" + label.text + "'");
          } else if (p->program && motion_points.count(label.text) == 0) {
            // Annotations hold where a motion starts (SEMANTICS §5): elsewhere nothing would check one.
            error(main.file, label.range.begin,
                  "the label '" + label.text + "' of '" + decl.process.text +
                      "' is not at a motion or a receive: an annotation there would never be checked");
          } else if (!seen.emplace(label.text, &label).second) {
            duplicate(main.file, label, main.file, *seen[label.text], "annotation at");
          }
        }
        expect(*a.formula, Sort::Bool, Scope{p->type, nullptr, nullptr, true}, main.file);
      }
    }
  }

  // Every label of the program, and those of motion points (a motion or a receive statement).
  static void collect_labels(const std::vector<StmtPtr>& stmts, std::set<std::string>& labels,
                             std::set<std::string>& motion_points) {
    for (const StmtPtr& s : stmts) collect_labels(*s, labels, motion_points);
  }
  static void collect_labels(const Stmt& s, std::set<std::string>& labels, std::set<std::string>& motion_points) {
    if (s.label) {
      labels.insert(*s.label);
      if (s.kind == StmtKind::Motion || s.kind == StmtKind::Receive) motion_points.insert(*s.label);
    }
    if (s.body) collect_labels(*s.body, labels, motion_points);
    if (s.else_body) collect_labels(*s.else_body, labels, motion_points);
    collect_labels(s.stmts, labels, motion_points);
    for (const ReceiveCase& c : s.cases) collect_labels(*c.body, labels, motion_points);
  }

  // Every motion and waiting motion of a program is a primitive of its process's type, with the
  // right number of arguments. A `checkpoint(...)` statement in the program of a type that declares a
  // motion primitive `checkpoint` is ambiguous: an error, so that the program means the same with and
  // without the model (`m_checkpoint(...)` runs the motion).
  void check_programs() {
    for (const ResolvedProcess& p : info_.processes) {
      if (p.program) check_motions(p, p.program->body);
    }
  }
  void check_motions(const ResolvedProcess& p, const std::vector<StmtPtr>& stmts) {
    for (const StmtPtr& s : stmts) check_motions(p, *s);
  }
  void check_motions(const ResolvedProcess& p, const Stmt& s) {
    if (s.kind == StmtKind::Motion || s.kind == StmtKind::Receive) {
      const auto it = p.type->motions.find(s.name);
      const SourceFilePtr& file = p.program->file;
      if (it == p.type->motions.end()) {
        error(file, s.range.begin, "process '" + p.decl->name.text + "' (type '" + p.type->decl->name.text +
                                       "') has no motion primitive '" + s.name + "'");
      } else if (it->second->params.size() != s.args.size()) {
        error(file, s.range.begin, "motion primitive '" + s.name + "' takes " +
                                       plural(it->second->params.size(), "argument") + ", got " +
                                       std::to_string(s.args.size()));
      }
    }
    if (s.kind == StmtKind::Checkpoint && p.type->motions.count("checkpoint") > 0) {
      error(p.program->file, s.range.begin,
            "'checkpoint(...)' is the zero-time checkpoint statement, but type '" + p.type->decl->name.text +
                "' of process '" + p.decl->name.text +
                "' also has a motion primitive 'checkpoint': write 'm_checkpoint(...)' to run the motion");
    }
    if (s.body) check_motions(p, *s.body);
    if (s.else_body) check_motions(p, *s.else_body);
    check_motions(p, s.stmts);
    for (const ReceiveCase& c : s.cases) check_motions(p, *c.body);
  }

  const Model& model_;
  Diagnostics& diags_;
  ModelInfo info_;
  SourceFilePtr main_;
  bool failed_ = false;
  std::set<std::string> reported_;
  std::map<const TypeDecl*, SourceFilePtr> file_of_;
  std::map<std::string, const TypeDecl*> type_decls_;
  std::set<std::string> resolving_;
  std::map<std::string, const ProcessDecl*> process_decls_;
  std::set<std::string> obstacle_names_;
  std::map<std::pair<const ResolvedType*, const MacroDecl*>, std::optional<Sort>> macro_sorts_;
  std::set<std::pair<const ResolvedType*, const MacroDecl*>> macros_in_progress_;
};

}  // namespace

std::optional<ModelInfo> check_model(const Model& model, Diagnostics& diags) {
  if (model.files.empty()) {
    diags.error(nullptr, {}, "empty model");
    return std::nullopt;
  }
  std::optional<ModelInfo> info = Checker(model, diags).run();
  if (!info) return std::nullopt;
  // The values and the programs' writes are checked on a model whose names all resolve.
  const bool values_ok = check_model_values(model, *info, diags);
  const bool bindings_ok = check_program_bindings(*info, diags);
  if (!values_ok || !bindings_ok) return std::nullopt;
  return info;
}

}  // namespace pgcd::frontend
