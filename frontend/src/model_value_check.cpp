#include "model_value_check.h"

#include <cmath>
#include <optional>
#include <utility>

#include "model_constants.h"
#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/printer.h"

namespace pgcd::frontend {

namespace {

// What a shape constructor's scalar argument at `index` is, and whether it must be non-negative
// (docs/model-language.md §7: a negative radius, height or distance makes the footprint empty, so
// every VC about it would be proved for nothing). Null for arguments that are not scalars.
struct Dimension {
  const char* what = nullptr;
  bool non_negative = false;
};

Dimension dimension(ShapeKind kind, std::size_t index) {
  switch (kind) {
    case ShapeKind::Box:
    case ShapeKind::BoxCorners:
      if (index >= 3) return {"grow margin", false};
      break;
    case ShapeKind::Cylinder:
      if (index == 1) return {"radius", true};
      if (index == 2) return {"height", true};
      if (index == 3) return {"grow margin", false};
      break;
    case ShapeKind::Sphere:
    case ShapeKind::HalfSphere:
      if (index == 1) return {"radius", true};
      break;
    case ShapeKind::Capsule:
      if (index == 1) return {"radius", true};
      if (index == 2) return {"length", false};  // either direction along z
      break;
    case ShapeKind::HexPrism:
      if (index == 1 || index == 2) return {"distance", true};
      if (index == 3) return {"height", true};
      break;
    case ShapeKind::Prism:
      if (index == 1) return {"height", true};
      break;
    case ShapeKind::Ring:
    case ShapeKind::Sector:
      if (index == 1) return {"inner radius", true};
      if (index == 2) return {"outer radius", true};
      if (index == 3) return {"height", true};
      if (index == 4 || index == 5) return {"angle", false};
      break;
    case ShapeKind::Hull:
    case ShapeKind::Union: break;
  }
  return {};
}

// A number for a diagnostic; NaN is the value of an undefined term (sqrt(-1), 0 / 0).
std::string value_text(double v) { return std::isnan(v) ? "undefined (NaN)" : format_number(v); }

// Appended piece by piece: GCC 12 reports a false -Wrestrict for "'" + s + "'" at -O3.
std::string quoted(const Expr& e) {
  std::string out(1, '\'');
  out += print_expr(e);
  out += '\'';
  return out;
}

class ValueChecker {
 public:
  ValueChecker(const Model& model, const ModelInfo& info, Diagnostics& diags) : model_(model), info_(info), diags_(diags) {
    for (const auto& file : model.files) {
      for (const TypeDecl& t : file->types) file_of_[&t] = file->file;
    }
  }

  bool run() {
    for (const auto& [name, type] : info_.types) {
      (void)name;
      const std::map<std::string, const Expr*> params = type_params(type);
      check_type(type, params, "");
    }
    const ModelFile& main = *model_.files.back();
    for (const ResolvedProcess& p : info_.processes) {
      if (!p.decl->overrides.empty()) {
        check_overrides(p, main.file);
        check_type(*p.type, p.param_values, " (with the parameters of process '" + p.decl->name.text + "')");
      }
      check_initial(p, main.file);
      if (p.annotations) {
        for (const Annotation& a : p.annotations->annotations) {
          ConstantEvaluator ev(&info_, p.type, &p.param_values);
          walk(*a.formula, ev, main.file, "");
        }
      }
    }
    for (const ObstacleDecl* o : info_.obstacles) {
      ConstantEvaluator ev(&info_, nullptr, nullptr);
      walk(*o->shape, ev, main.file, "");
    }
    for (const auto& [name, mount] : info_.world_mounts) {
      (void)name;
      ConstantEvaluator ev(&info_, nullptr, nullptr);
      walk(*mount->value, ev, main.file, "");
    }
    return !failed_;
  }

 private:
  // One problem is reported once, although a base type's members are checked in every derived type
  // and again with each process's parameters (`suffix` says which, and is not part of the identity).
  bool error(const SourceFilePtr& file, SourcePos pos, const std::string& message, const std::string& suffix) {
    failed_ = true;
    const std::string key = (file ? file->path : std::string()) + ":" + std::to_string(pos.line) + ":" +
                            std::to_string(pos.col) + ":" + message;
    if (!reported_.insert(key).second) return false;
    diags_.error(file, pos, message + suffix);
    return true;
  }

  // ------------------------------------------------------------ types

  void check_type(const ResolvedType& type, const std::map<std::string, const Expr*>& params, const std::string& suffix) {
    for (const TypeDecl* decl : type.chain) {
      const SourceFilePtr& file = file_of_.at(decl);
      for (const ParamDecl& p : decl->params) {
        const auto it = type.params.find(p.name.text);
        if (it == type.params.end() || it->second != &p) continue;  // redefined: checked where it wins
        if (params.at(p.name.text) != p.value.get()) continue;      // a process's override: checked there
        check_param(type, params, p.name, *p.value, file, suffix);
      }
      for (const StateDecl& s : decl->states) {
        if (s.lower) range(type, params, s, file, suffix);
      }
      ConstantEvaluator ev(&info_, &type, &params);
      for (const ExprPtr& inv : decl->invariants) walk(*inv, ev, file, suffix);
      for (const FrameDecl& f : decl->frames) walk(*f.value, ev, file, suffix);
      for (const FootprintDecl& fp : decl->footprints) walk(*fp.shape, ev, file, suffix);
      for (const MacroDecl& m : decl->macros) {
        const auto it = type.macros.find(m.name.text);
        if (it == type.macros.end() || it->second != &m) continue;
        ConstantEvaluator in_macro(&info_, &type, &params);
        for (const Name& a : m.params) in_macro.bind(a.text, ConstValue{});
        walk(*m.body, in_macro, file, suffix);
      }
      for (const MotionDecl& m : decl->motions) check_motion(type, params, m, file, suffix);
    }
  }

  void check_param(const ResolvedType& type, const std::map<std::string, const Expr*>& params, const Name& name,
                   const Expr& value, const SourceFilePtr& file, const std::string& suffix) {
    ConstantEvaluator ev(&info_, &type, &params);
    const ConstValue v = ev.param(name.text);
    if (ev.cyclic_params().count(name.text)) {
      error(file, name.range.begin, "parameter '" + name.text + "' depends on itself", suffix);
    } else if (v.is_number() && !std::isfinite(v.number)) {
      error(file, value.range.begin, "parameter '" + name.text + "' is not a finite number: " + quoted(value) + " is " +
                                         value_text(v.number), suffix);
    }
  }

  void check_overrides(const ResolvedProcess& p, const SourceFilePtr& file) {
    for (const ParamDecl& o : p.decl->overrides) {
      check_param(*p.type, p.param_values, o.name, *o.value, file, "");
    }
  }

  // A bound of a state's range as a finite number, or nullopt (reported).
  std::optional<double> bound(const ResolvedType& type, const std::map<std::string, const Expr*>& params,
                              const StateDecl& s, const Expr& e, const char* which, const SourceFilePtr& file,
                              const std::string& suffix) {
    ConstantEvaluator ev(&info_, &type, &params);
    const ConstValue v = ev.eval(e);
    const std::string of = "the range of '" + s.name.text + "'";
    if (!v.is_number()) {
      error(file, e.range.begin,
            of + (v.reads.empty() ? " is not a number" : " reads " + v.reads) +
                "; a range is an expression of constants and parameters",
            suffix);
      return std::nullopt;
    }
    if (!std::isfinite(v.number)) {
      error(file, e.range.begin,
            std::string("the ") + which + " bound of " + of + " is not a finite number: " + quoted(e) + " is " +
                value_text(v.number),
            suffix);
      return std::nullopt;
    }
    return v.number;
  }

  // The range [lo, hi] of `s`, nullopt if it has none or an error (reported).
  std::optional<std::pair<double, double>> range(const ResolvedType& type, const std::map<std::string, const Expr*>& params,
                                                 const StateDecl& s, const SourceFilePtr& file, const std::string& suffix) {
    const std::optional<double> lo = bound(type, params, s, *s.lower, "lower", file, suffix);
    const std::optional<double> hi = bound(type, params, s, *s.upper, "upper", file, suffix);
    if (!lo || !hi) return std::nullopt;
    if (*lo > *hi) {
      error(file, s.name.range.begin,
            "the range of '" + s.name.text + "' is empty: its lower bound " + format_number(*lo) +
                " is above its upper bound " + format_number(*hi),
            suffix);
      return std::nullopt;
    }
    return std::pair{*lo, *hi};
  }

  void check_motion(const ResolvedType& type, const std::map<std::string, const Expr*>& params, const MotionDecl& m,
                    const SourceFilePtr& file, const std::string& suffix) {
    ConstantEvaluator ev(&info_, &type, &params);
    for (const MotionParam& p : m.params) {
      ConstValue unknown;
      unknown.reads = "the motion parameter '" + p.name.text + "'";
      ev.bind(p.name.text, unknown);
    }
    for (const ExprPtr* f : {&m.pre, &m.inv, &m.post}) {
      if (*f) walk(**f, ev, file, suffix);
    }
    for (const FootprintDecl& fp : m.footprints) walk(*fp.shape, ev, file, suffix);
    // Durations (SEMANTICS §3): a positive number, or an expression over the motion's parameters and
    // constants, evaluated per call by the commands. `duration between` needs zones: rejected until
    // they exist, never read as a constant.
    if (m.duration_max) {
      error(file, m.duration_range.begin,
            "'duration between " + print_expr(*m.duration_min) + " and " + print_expr(*m.duration_max) +
                "' is not supported yet (a duration interval needs zones over the motions' clocks); write one "
                "duration",
            suffix);
    } else if (m.duration_min) {
      const ConstValue v = ev.eval(*m.duration_min);
      // With every parameter at 1, what is still unknown is read from elsewhere (a state, an input).
      ConstantEvaluator probe(&info_, &type, &params);
      for (const MotionParam& p : m.params) {
        ConstValue one;
        one.kind = ConstValue::Kind::Number;
        one.number = 1;
        probe.bind(p.name.text, one);
      }
      const ConstValue w = probe.eval(*m.duration_min);
      if (!w.is_number()) {
        error(file, m.duration_range.begin,
              "the duration of motion '" + m.name.text + "' reads " +
                  (w.reads.empty() ? std::string("something that is not a number") : w.reads) +
                  ": a duration is an expression of the motion's parameters and constants",
              suffix);
      } else if (v.is_number()) {
        if (!(std::isfinite(v.number) && v.number > 0)) {
          error(file, m.duration_range.begin,
                "the duration of motion '" + m.name.text + "' must be a positive number, but '" +
                    print_expr(*m.duration_min) + "' is " + format_number(v.number),
                suffix);
        }
      }
    }
  }

  // Every constant scalar argument of a function, shape, frame factor or definition is finite; the
  // dimensions of shapes are checked by name. An argument reported is not searched further, so one
  // mistake gives one error.
  void walk(const Expr& e, ConstantEvaluator& ev, const SourceFilePtr& file, const std::string& suffix) {
    const std::optional<ShapeKind> kind = e.kind == ExprKind::Call ? shape_kind(e.text) : std::nullopt;
    for (std::size_t i = 0; i < e.args.size(); ++i) {
      const Expr& arg = *e.args[i];
      if (e.kind == ExprKind::Call && check_argument(e, kind, i, arg, ev, file, suffix)) continue;
      walk(arg, ev, file, suffix);
    }
  }

  // Returns whether `arg` was reported.
  bool check_argument(const Expr& call, std::optional<ShapeKind> kind, std::size_t index, const Expr& arg,
                      ConstantEvaluator& ev, const SourceFilePtr& file, const std::string& suffix) {
    if (call.text == "start") return false;
    const ConstValue v = ev.eval(arg);
    if (!v.is_number()) return false;
    const Dimension dim = kind ? dimension(*kind, index) : Dimension{};
    const std::string what = dim.what ? std::string("the ") + dim.what + " of the " + shape_name(*kind)
                                      : "the argument of '" + call.text + "'";
    if (!std::isfinite(v.number)) {
      error(file, arg.range.begin, what + " is not a finite number: " + quoted(arg) + " is " + value_text(v.number), suffix);
      return true;
    }
    if (dim.non_negative && v.number < 0) {
      error(file, arg.range.begin, what + " is negative: " + quoted(arg) + " is " + value_text(v.number), suffix);
      return true;
    }
    return false;
  }

  // ------------------------------------------------------------ the initial state

  void check_initial(const ResolvedProcess& p, const SourceFilePtr& file) {
    if (!p.initial) return;
    const std::string suffix = p.decl->overrides.empty() ? "" : " (with the parameters of process '" + p.decl->name.text + "')";
    std::map<std::string, double> state;
    for (const Assignment& a : p.initial->values) {
      ConstantEvaluator ev(&info_, p.type, &p.param_values);
      const ConstValue v = ev.eval(*a.value);
      const std::string of = "the initial value of '" + p.decl->name.text + "." + a.var.text + "'";
      if (!v.is_number()) {
        error(file, a.value->range.begin,
              of + (v.reads.empty() ? " is not a number" : " reads " + v.reads) +
                  "; an initial value is an expression of constants and parameters",
              "");
        continue;
      }
      if (!std::isfinite(v.number)) {
        error(file, a.value->range.begin, of + " is not a finite number: " + quoted(*a.value) + " is " + value_text(v.number), "");
        continue;
      }
      state[a.var.text] = v.number;
      const StateDecl* s = p.type->state(a.var.text);
      if (!s || !s->lower) continue;
      const std::optional<std::pair<double, double>> r = range(*p.type, p.param_values, *s, file_of_state(*p.type, *s), suffix);
      if (r && (v.number < r->first || v.number > r->second)) {
        error(file, a.value->range.begin,
              of + " is outside its range: " + quoted(*a.value) + " is " + value_text(v.number) + ", the range is [" +
                  format_number(r->first) + ", " + format_number(r->second) + "]",
              "");
      }
    }
    // The invariant at the initial state, where the values decide it (variables left out and inputs
    // are free, and an equality that does not hold exactly may hold within ε: both leave it undecided).
    for (const TypeDecl* decl : p.type->chain) {
      for (const ExprPtr& inv : decl->invariants) {
        ConstantEvaluator ev(&info_, p.type, &p.param_values, &state);
        const ConstValue v = ev.eval(*inv);
        if (v.kind == ConstValue::Kind::Bool && !v.boolean) {
          if (error(file, p.initial->process.range.begin,
                    "the initial state of '" + p.decl->name.text + "' violates its invariant " + quoted(*inv), "")) {
            diags_.note(file_of_.at(decl), inv->range.begin, "the invariant is here");
          }
        }
      }
    }
  }

  const SourceFilePtr& file_of_state(const ResolvedType& type, const StateDecl& s) {
    for (const TypeDecl* d : type.chain) {
      for (const StateDecl& t : d->states) {
        if (&t == &s) return file_of_.at(d);
      }
    }
    return model_.files.back()->file;
  }

  const Model& model_;
  const ModelInfo& info_;
  Diagnostics& diags_;
  std::map<const TypeDecl*, SourceFilePtr> file_of_;
  std::set<std::string> reported_;
  bool failed_ = false;
};

}  // namespace

bool check_model_values(const Model& model, const ModelInfo& info, Diagnostics& diags) {
  return ValueChecker(model, info, diags).run();
}

}  // namespace pgcd::frontend
