// The symbolic model (geometry/symbolic.h) against the numeric evaluator: at the degenerate box of a state,
// every symbolic term encloses the evaluator's value and every decided formula has the evaluator's truth.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <set>

#include "model_test_support.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/shape_membership.h"
#include "pgcd/geometry/symbolic.h"
#include "pgcd/solver/solver.h"

namespace pgcd::frontend::testing {
namespace {

using geometry::Instant;
using geometry::ModelEvaluator;
using geometry::PlacedShape;
using geometry::StateValues;
using geometry::SymbolicModel;
using geometry::SymFrame;
using geometry::SymPoint;
using geometry::SymShape;
using geometry::SymValue;
using geometry::SymVector;
using solver::Interval;
using solver::Truth;

constexpr double kMaxAB = 13 * M_PI / 18;
constexpr int kPointsPerShape = 6;

std::string model_path(const std::string& relative) { return (source_root() / "models" / relative).string(); }

const std::vector<std::string>& experiments() {
  static const std::vector<std::string> all = {
      "fetch/as-published.pgcdm",      "fetch/as-intended.pgcdm",      "handover/as-published.pgcdm",
      "handover/as-intended.pgcdm",    "twist-and-turn/as-published.pgcdm", "twist-and-turn/as-intended.pgcdm",
      "underpass/as-published.pgcdm",  "underpass/as-intended.pgcdm"};
  return all;
}

// Three-valued truth of a formula from precomputed term values (a degenerate box: an empty interval is an
// undefined term, whose atom is false). Cross-checked against solver::evaluate below.
Truth truth_of(const solver::Context& ctx, solver::FormulaId f, const std::vector<Interval>& v) {
  const solver::FormulaNode& n = ctx.formula(f);
  switch (n.kind) {
    case solver::FKind::True: return Truth::True;
    case solver::FKind::False: return Truth::False;
    case solver::FKind::Atom: {
      const Interval& x = v[static_cast<std::size_t>(n.term)];
      if (x.is_empty()) return Truth::False;
      switch (n.rel) {
        case solver::Rel::Lt: return x.hi < 0 ? Truth::True : x.lo >= 0 ? Truth::False : Truth::Unknown;
        case solver::Rel::Le: return x.hi <= 0 ? Truth::True : x.lo > 0 ? Truth::False : Truth::Unknown;
        case solver::Rel::Eq:
          return x.lo == 0 && x.hi == 0 ? Truth::True : !x.contains(0) ? Truth::False : Truth::Unknown;
        case solver::Rel::Ne:
          return x.lo == 0 && x.hi == 0 ? Truth::False : !x.contains(0) ? Truth::True : Truth::Unknown;
      }
      return Truth::Unknown;
    }
    case solver::FKind::And:
    case solver::FKind::Or: {
      const bool conj = n.kind == solver::FKind::And;
      Truth r = conj ? Truth::True : Truth::False;
      for (solver::FormulaId c : n.children) {
        const Truth t = truth_of(ctx, c, v);
        if (t == (conj ? Truth::False : Truth::True)) return t;
        if (t == Truth::Unknown) r = Truth::Unknown;
      }
      return r;
    }
  }
  return Truth::Unknown;
}

// One symbolic value and what it is checked against; the numeric side is recomputed per sample.
struct Check {
  std::string what;
  SymValue value;
  std::function<std::optional<geometry::Value>(ModelEvaluator&)> numeric;
  bool membership = false;  // a shape whose inside() formulas are in `inside`
  std::vector<std::pair<std::size_t, solver::FormulaId>> inside;  // (point index, formula)
};

struct Counts {
  long enclosed = 0;      // scalar enclosures checked
  long decided = 0;       // formulas decided and agreeing
  long undecided = 0;
  long decided_true = 0;
  long inside_true = 0;   // membership: decided inside
  long inside_false = 0;  // decided outside
  long inside_unknown = 0;
};

class Harness {
 public:
  explicit Harness(const ModelInfo& info) : info_(info), sym_(info, ctx_) {}

  solver::Context& ctx() { return ctx_; }
  SymbolicModel& sym() { return sym_; }

  // Points of the membership checks: kPointsPerShape free points.
  SymPoint point_var(std::size_t k) {
    SymPoint p;
    for (int i = 0; i < 3; ++i) {
      p.c[static_cast<std::size_t>(i)] =
          sym_.free_variable("pt" + std::to_string(k) + "." + "xyz"[i], Interval(-100, 100));
    }
    return p;
  }

  void add(Check c) { checks_.push_back(std::move(c)); }

  // Values of every variable ("P.v", "P.v@start", free names) at one sample; every one must be given.
  solver::Box box(const std::map<std::string, double>& values) {
    solver::Box b;
    for (const solver::Variable& v : ctx_.variables()) {
      const auto it = values.find(v.name);
      EXPECT_NE(it, values.end()) << "no sample value for " << v.name;
      const double x = it == values.end() ? 0.0 : it->second;
      EXPECT_TRUE(v.domain.contains(x)) << v.name << " = " << x << " outside " << v.domain.str();
      b.push_back(Interval::point(x));
    }
    return b;
  }

  void expect_encloses(solver::TermId t, double expected, const std::string& what) {
    const Interval& x = values_.at(static_cast<std::size_t>(t));
    const double tol = 1e-9 * (1 + std::fabs(expected));
    ASSERT_FALSE(x.is_empty()) << what << ": undefined, expected " << expected;
    EXPECT_TRUE(x.lo - tol <= expected && expected <= x.hi + tol)
        << what << ": " << x.str() << " does not enclose " << expected << "\n  term " << ctx_.show(t);
    EXPECT_LE(x.width(), 1e-9) << what << ": " << x.str() << " is too wide";
    ++counts.enclosed;
  }

  void expect_frame(const SymFrame& f, const Eigen::Isometry3d& g, const std::string& what) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        expect_encloses(f.r[static_cast<std::size_t>(3 * i + j)], g.linear()(i, j),
                        what + " r" + std::to_string(i) + std::to_string(j));
      }
      expect_encloses(f.t[static_cast<std::size_t>(i)], g.translation()(i), what + " t" + std::to_string(i));
    }
  }

  void expect_shape(const SymShape& s, const PlacedShape& n, const std::string& what) {
    ASSERT_EQ(s.kind, n.kind) << what;
    ASSERT_EQ(s.scalars.size(), n.scalars.size()) << what;
    ASSERT_EQ(s.points.size(), n.points.size()) << what;
    ASSERT_EQ(s.parts.size(), n.parts.size()) << what;
    const bool placed = s.kind != ShapeKind::Hull && s.kind != ShapeKind::Union;
    if (placed) expect_frame(s.frame, n.frame, what + " frame");
    for (std::size_t i = 0; i < s.scalars.size(); ++i) {
      expect_encloses(s.scalars[i], n.scalars[i], what + " scalar " + std::to_string(i));
    }
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      for (std::size_t q = 0; q < 3; ++q) {
        expect_encloses(s.points[i].c[q], n.points[i][static_cast<int>(q)],
                        what + " point " + std::to_string(i) + "." + "xyz"[q]);
      }
    }
    for (std::size_t i = 0; i < s.parts.size(); ++i) expect_shape(s.parts[i], n.parts[i], what + " part " + std::to_string(i));
  }

  void expect_truth(solver::FormulaId f, bool numeric, const std::string& what) {
    const Truth t = truth_of(ctx_, f, values_);
    if (cross_check_) {
      const Truth reference = solver::evaluate(ctx_, f, box_, 0.0);
      if (reference != Truth::Unknown) {
        EXPECT_EQ(t, reference) << what << ": the test's evaluator disagrees";
      }
    }
    if (t == Truth::Unknown) {
      ++counts.undecided;
      return;
    }
    EXPECT_EQ(t == Truth::True, numeric) << what << ": symbolic " << (t == Truth::True ? "true" : "false")
                                         << ", numeric " << numeric << "\n  " << ctx_.show_formula(f);
    ++counts.decided;
    if (t == Truth::True) ++counts.decided_true;
  }

  void expect_value(const SymValue& s, const geometry::Value& n, const std::string& what) {
    if (const auto* b = std::get_if<geometry::SymBool>(&s)) {
      ASSERT_TRUE(std::holds_alternative<bool>(n)) << what;
      expect_truth(b->f, std::get<bool>(n), what);
    } else if (const auto* x = std::get_if<geometry::SymScalar>(&s)) {
      ASSERT_TRUE(std::holds_alternative<double>(n)) << what;
      expect_encloses(x->t, std::get<double>(n), what);
    } else if (const auto* p = std::get_if<SymPoint>(&s)) {
      ASSERT_TRUE(std::holds_alternative<geometry::PointValue>(n)) << what;
      for (std::size_t q = 0; q < 3; ++q) expect_encloses(p->c[q], std::get<geometry::PointValue>(n).p[static_cast<int>(q)], what);
    } else if (const auto* v = std::get_if<SymVector>(&s)) {
      ASSERT_TRUE(std::holds_alternative<geometry::VectorValue>(n)) << what;
      for (std::size_t q = 0; q < 3; ++q) expect_encloses(v->c[q], std::get<geometry::VectorValue>(n).v[static_cast<int>(q)], what);
    } else if (const auto* f = std::get_if<SymFrame>(&s)) {
      ASSERT_TRUE(std::holds_alternative<Eigen::Isometry3d>(n)) << what;
      expect_frame(*f, std::get<Eigen::Isometry3d>(n), what);
    } else if (const auto* sh = std::get_if<SymShape>(&s)) {
      ASSERT_TRUE(std::holds_alternative<PlacedShape>(n)) << what;
      expect_shape(*sh, std::get<PlacedShape>(n), what);
    }
  }

  // Runs every check at one sample: `values` gives every variable; `points` the membership points.
  void run(const StateValues& state, const StateValues& start, const std::map<std::string, double>& extra,
           const std::map<std::string, geometry::Value>& bindings_unused, const std::vector<Eigen::Vector3d>& points,
           bool cross_check) {
    (void)bindings_unused;
    std::map<std::string, double> all = extra;
    for (const auto& [k, v] : state) all[k] = v;
    for (const auto& [k, v] : start) all[k + "@start"] = v;
    for (std::size_t k = 0; k < points.size(); ++k) {
      for (int i = 0; i < 3; ++i) all["pt" + std::to_string(k) + "." + "xyz"[i]] = points[k][i];
    }
    box_ = box(all);
    ctx_.evaluate(box_, values_);
    cross_check_ = cross_check;
    ModelEvaluator numeric(info_, state);
    numeric.set_start_state(start);
    for (const Check& c : checks_) {
      const std::optional<geometry::Value> n = c.numeric(numeric);
      ASSERT_TRUE(n.has_value()) << c.what;
      expect_value(c.value, *n, c.what);
      if (!c.membership) continue;
      const PlacedShape& placed = std::get<PlacedShape>(*n);
      for (const auto& [k, f] : c.inside) {
        const std::optional<bool> in = geometry::contains(placed, points[k]);
        ASSERT_TRUE(in.has_value()) << c.what;
        const Truth t = truth_of(ctx_, f, values_);
        if (cross_check) {
          const Truth reference = solver::evaluate(ctx_, f, box_, 0.0);
          if (reference != Truth::Unknown) {
            EXPECT_EQ(t, reference) << c.what << ": the test's evaluator disagrees";
          }
        }
        if (t == Truth::Unknown) {
          ++counts.inside_unknown;
          continue;
        }
        EXPECT_EQ(t == Truth::True, *in) << c.what << " at (" << points[k].transpose() << ")";
        ++(t == Truth::True ? counts.inside_true : counts.inside_false);
      }
    }
  }

  Counts counts;

 private:
  const ModelInfo& info_;
  solver::Context ctx_;
  SymbolicModel sym_;
  std::vector<Check> checks_;
  solver::Box box_;
  std::vector<Interval> values_;
  bool cross_check_ = false;
};

std::pair<double, double> numeric_range(const ModelInfo& info, const ResolvedProcess& p, const StateDecl& s) {
  if (!s.lower || !s.upper) return {-1, 1};  // unbounded (dummy): any value
  ModelEvaluator numeric(info, {});
  Diagnostic error;
  const double lo = std::get<double>(*numeric.evaluate(*s.lower, p.decl->name.text, &error));
  const double hi = std::get<double>(*numeric.evaluate(*s.upper, p.decl->name.text, &error));
  return {lo, hi};
}

// Sets the state from the `v == number` conjuncts of an annotation (so that annotations are also true).
void satisfy(const Expr& e, const std::string& process, StateValues& state) {
  if (e.kind == ExprKind::Binary && e.binary_op == BinaryOp::And) {
    satisfy(*e.args[0], process, state);
    satisfy(*e.args[1], process, state);
    return;
  }
  if (e.kind != ExprKind::Binary || e.binary_op != BinaryOp::Eq || e.args[1]->kind != ExprKind::Number) return;
  const Expr& l = *e.args[0];
  if (l.kind == ExprKind::Ident) state[process + "." + l.text] = e.args[1]->number;
  if (l.kind == ExprKind::Field && l.args[0]->kind == ExprKind::Ident) {
    state[l.args[0]->text + "." + l.text] = e.args[1]->number;
  }
}

using Rng = std::mt19937_64;
double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

StateValues random_state(const ModelInfo& info, Rng& rng) {
  StateValues state;
  for (const ResolvedProcess& p : info.processes) {
    for (const StateDecl* s : p.type->states) {
      const auto [lo, hi] = numeric_range(info, p, *s);
      state[p.decl->name.text + "." + s->name.text] = uniform(rng, lo, hi);
    }
    for (const Name* i : p.type->inputs) state[p.decl->name.text + "." + i->text] = uniform(rng, -1, 1);
  }
  return state;
}

// Every frame, annotation, invariant, footprint and motion formula of a model, at `samples` states.
Counts check_model_against_evaluator(const std::string& path, int samples, std::uint64_t seed) {
  const auto checked = load_and_check(model_path(path));
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
  if (!checked->info) return {};
  const ModelInfo& info = *checked->info;
  Harness h(info);
  std::vector<SymPoint> pts;
  for (std::size_t k = 0; k < kPointsPerShape; ++k) pts.push_back(h.point_var(k));

  // Motion parameters are free variables "arg.P.M.name[.x|.y|.z]": numeric bindings per sample.
  struct Arg {
    std::string key;
    Sort sort;
  };
  std::map<std::string, std::vector<Arg>> motion_args;  // "P.M" -> args
  auto sym_bindings = [&](const std::string& pm, const MotionDecl& m) {
    std::map<std::string, SymValue> b;
    for (const MotionParam& a : m.params) {
      const std::string key = "arg." + pm + "." + a.name.text;
      motion_args[pm].push_back({key, a.sort});
      if (a.sort == Sort::Scalar) {
        b[a.name.text] = geometry::SymScalar{h.sym().free_variable(key, Interval(-100, 100))};
      } else {
        std::array<solver::TermId, 3> c{};
        for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = h.sym().free_variable(key + "." + "xyz"[i], Interval(-100, 100));
        if (a.sort == Sort::Point) b[a.name.text] = SymPoint{c};
        else b[a.name.text] = SymVector{c};
      }
    }
    return b;
  };
  // The numeric bindings of the current sample, shared by the checks' numeric callbacks.
  auto numeric_args = std::make_shared<std::map<std::string, double>>();
  auto num_bindings = [numeric_args](const MotionDecl& m, const std::string& pm) {
    std::map<std::string, geometry::Value> b;
    for (const MotionParam& a : m.params) {
      const std::string key = "arg." + pm + "." + a.name.text;
      if (a.sort == Sort::Scalar) {
        b[a.name.text] = numeric_args->at(key);
      } else {
        const Eigen::Vector3d v(numeric_args->at(key + ".x"), numeric_args->at(key + ".y"), numeric_args->at(key + ".z"));
        if (a.sort == Sort::Point) b[a.name.text] = geometry::PointValue{v};
        else b[a.name.text] = geometry::VectorValue{v};
      }
    }
    return b;
  };

  Diagnostic error;
  auto add_expr = [&](const std::string& what, const Expr& e, const std::string& process,
                      const std::map<std::string, SymValue>& sb,
                      std::function<std::map<std::string, geometry::Value>()> nb, bool membership,
                      bool motion_start = false) {
    // start(v) reads the motion's start only in its inv, post and inv/post footprints (SEMANTICS §5).
    const std::optional<SymValue> v = h.sym().evaluate(e, process, &error, sb, std::nullopt,
                                                       motion_start ? geometry::StartReads::MotionStart : geometry::StartReads::Itself);
    ASSERT_TRUE(v.has_value()) << what << ": " << error;
    Check c;
    c.what = path + " " + what;
    c.value = *v;
    const Expr* ep = &e;
    c.numeric = [ep, process, nb, motion_start](ModelEvaluator& n) {
      Diagnostic err;
      ModelEvaluator itself(n.info(), n.state());  // start(v) = v
      ModelEvaluator& ev = motion_start ? n : itself;
      auto r = ev.evaluate(*ep, process, &err, nb ? nb() : std::map<std::string, geometry::Value>{});
      EXPECT_TRUE(r.has_value()) << err;
      return r;
    };
    if (membership) {
      const auto* s = std::get_if<SymShape>(&*v);
      ASSERT_NE(s, nullptr) << what;
      c.membership = true;
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const auto f = h.sym().inside(pts[k], *s);
        ASSERT_TRUE(f.has_value()) << what;
        c.inside.emplace_back(k, *f);
      }
    }
    h.add(std::move(c));
  };

  std::vector<std::string> processes;
  std::vector<const Expr*> annotations;  // for the states that satisfy them
  std::vector<std::string> annotation_process;
  for (const ResolvedProcess& p : info.processes) {
    const std::string name = p.decl->name.text;
    processes.push_back(name);
    // Frames: root and every frame and mount.
    std::vector<std::string> frames{"root"};
    for (const FrameDecl* f : p.type->frames) frames.push_back(f->name.text);
    for (const std::string& f : frames) {
      const auto sf = h.sym().frame(name, f, &error);
      EXPECT_TRUE(sf.has_value()) << name << "." << f << ": " << error;
      if (!sf) continue;
      Check c;
      c.what = path + " frame " + name + "." + f;
      c.value = *sf;
      c.numeric = [name, f](ModelEvaluator& n) -> std::optional<geometry::Value> {
        Diagnostic err;
        auto r = n.frame(name, f, &err);
        if (!r) return std::nullopt;
        return geometry::Value(*r);
      };
      h.add(std::move(c));
    }
    // Invariants at both instants.
    for (const Instant instant : {Instant::Current, Instant::Start}) {
      const auto inv = h.sym().invariant(name, instant, &error);
      EXPECT_TRUE(inv.has_value()) << error;
      if (!inv) continue;
      Check c;
      c.what = path + " invariant " + name + (instant == Instant::Start ? "@start" : "");
      c.value = geometry::SymBool{*inv};
      c.numeric = [](ModelEvaluator&) -> std::optional<geometry::Value> { return geometry::Value(true); };
      h.add(std::move(c));
    }
    if (p.annotations) {
      for (const Annotation& a : p.annotations->annotations) {
        add_expr("annotation " + name + " " + a.labels.front().text, *a.formula, name, {}, nullptr, false);
        annotations.push_back(a.formula.get());
        annotation_process.push_back(name);
      }
    }
    if (p.type->own) add_expr("own footprint " + name, *p.type->own->shape, name, {}, nullptr, true);
    if (p.type->abstract) add_expr("abstract footprint " + name, *p.type->abstract->shape, name, {}, nullptr, true);
    for (const auto& [mname, m] : p.type->motions) {
      const std::string pm = name + "." + mname;
      const auto sb = sym_bindings(pm, *m);
      const MotionDecl* md = m;
      auto nb = [num_bindings, md, pm]() { return num_bindings(*md, pm); };
      if (m->pre) add_expr(pm + " pre", *m->pre, name, sb, nb, false);
      if (m->inv) add_expr(pm + " inv", *m->inv, name, sb, nb, false, true);
      if (m->post) add_expr(pm + " post", *m->post, name, sb, nb, false, true);
      for (const FootprintRole role : {FootprintRole::Pre, FootprintRole::Inv, FootprintRole::Post}) {
        if (const Expr* fp = motion_footprint(*m, role)) {
          add_expr(pm + " footprint " + footprint_role_name(role), *fp, name, sb, nb, true, role != FootprintRole::Pre);
        }
      }
    }
  }

  Rng rng(seed);
  std::string init_error;
  const StateValues initial = geometry::initial_state(info, &init_error).value();
  for (int sample = 0; sample < samples; ++sample) {
    StateValues state = random_state(info, rng);
    StateValues start = random_state(info, rng);
    if (sample == 0) state = start = initial;
    // Every fourth sample satisfies the equalities of one annotation.
    if (sample % 4 == 1 && !annotations.empty()) {
      const std::size_t i = static_cast<std::size_t>(sample / 4) % annotations.size();
      satisfy(*annotations[i], annotation_process[i], state);
    }
    numeric_args->clear();
    for (const auto& [pm, args] : motion_args) {
      for (const Arg& a : args) {
        if (a.sort == Sort::Scalar) {
          // Often a state value, so that `c == phi1` style posts are sometimes true.
          (*numeric_args)[a.key] = sample % 3 == 0 ? state.begin()->second : uniform(rng, -3, 3);
        } else {
          for (const char* s : {".x", ".y", ".z"}) (*numeric_args)[a.key + s] = uniform(rng, -2, 2);
        }
      }
    }
    // Membership points: around the origin of a random process's root, at two scales.
    const std::string& around = processes[static_cast<std::size_t>(sample) % processes.size()];
    ModelEvaluator numeric(info, state);
    const Eigen::Vector3d centre = numeric.frame(around, "root", nullptr)->translation();
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < kPointsPerShape; ++k) {
      const double scale = k % 2 == 0 ? 0.35 : 0.8;
      points.push_back(centre + Eigen::Vector3d(uniform(rng, -scale, scale), uniform(rng, -scale, scale),
                                                uniform(rng, -0.1, 2 * scale)));
    }
    h.run(state, start, *numeric_args, {}, points, sample < 3);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return h.counts;
}

TEST(Symbolic, EnclosesTheEvaluatorOnEveryModel) {
  std::uint64_t seed = 7;
  for (const std::string& model : experiments()) {
    SCOPED_TRACE(model);
    const Counts c = check_model_against_evaluator(model, 200, seed++);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    // The checks must have looked at something: many enclosures, decided formulas of both values, and
    // membership points both inside and outside.
    EXPECT_GT(c.enclosed, 10000) << model;
    EXPECT_GT(c.decided, 1000) << model;
    EXPECT_GT(c.decided_true, 200) << model;
    EXPECT_GT(c.inside_true, 100) << model;
    EXPECT_GT(c.inside_false, 100) << model;
    EXPECT_LT(c.undecided, c.decided / 20) << model;
    EXPECT_LT(c.inside_unknown, (c.inside_true + c.inside_false) / 100 + 1) << model;
  }
}

TEST(Symbolic, FoldedArmTipAtTheFactSheetNumbers) {
  for (const char* model : {"fetch/as-published.pgcdm", "fetch/as-intended.pgcdm"}) {
    const auto checked = load_and_check(model_path(model));
    ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
    solver::Context ctx;
    SymbolicModel sym(*checked->info, ctx);
    Diagnostic error;
    const auto mount = sym.frame("A", "root", &error);
    const auto effector = sym.frame("A", "effector", &error);
    const auto lower = sym.frame("A", "lower", &error);
    ASSERT_TRUE(mount && effector && lower) << error;
    // Tip and elbow in the mount frame: R^T (p - t), built from the public terms.
    auto local = [&](const SymFrame& f) {
      std::array<solver::TermId, 3> out{};
      for (std::size_t i = 0; i < 3; ++i) {
        solver::TermId s = ctx.constant(0);
        for (std::size_t j = 0; j < 3; ++j) s = ctx.add(s, ctx.mul(mount->r[3 * j + i], ctx.sub(f.t[j], mount->t[j])));
        out[i] = s;
      }
      return out;
    };
    const auto tip = local(*effector);
    const auto elbow = local(*lower);
    const std::map<std::string, double> state{{"A.a", kMaxAB}, {"A.b", -kMaxAB}, {"A.c", 0}, {"A.dummy", 0},
                                              {"C.x", 1.5},    {"C.y", -0.5},    {"C.theta", 0.7}};
    solver::Box box;
    for (const solver::Variable& v : ctx.variables()) box.push_back(Interval::point(state.at(v.name)));
    std::vector<Interval> values;
    ctx.evaluate(box, values);
    const std::array<double, 3> tip_sheet{-0.1685, 0, 0.1886}, elbow_sheet{-0.1685, 0, 0.0886};
    const std::array<double, 3> tip_exact{0.22 * std::sin(-kMaxAB), 0, 0.23 + 0.22 * std::cos(-kMaxAB) + 0.10};
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval t = values[static_cast<std::size_t>(tip[i])];
      const Interval e = values[static_cast<std::size_t>(elbow[i])];
      EXPECT_NEAR(t.mid(), tip_sheet[i], 5e-5) << model << " tip " << i;
      EXPECT_NEAR(e.mid(), elbow_sheet[i], 5e-5) << model << " elbow " << i;
      EXPECT_LE(t.lo, tip_exact[i] + 1e-12);
      EXPECT_GE(t.hi, tip_exact[i] - 1e-12);
      EXPECT_LT(t.width(), 1e-12);
    }
    // The frames read exactly the state variables they depend on.
    std::set<std::string> names;
    for (const solver::Variable& v : ctx.variables()) names.insert(v.name);
    EXPECT_EQ(names, (std::set<std::string>{"A.a", "A.b", "A.c", "C.x", "C.y", "C.theta"}));
  }
}

TEST(Symbolic, CartBedIsConstantInZAndRotatesWithTheta) {
  const auto checked = load_and_check(model_path("handover/as-published.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  solver::Context ctx;
  SymbolicModel sym(*checked->info, ctx);
  Diagnostic error;
  const auto bed = sym.frame("Cart", "bed", &error);
  ASSERT_TRUE(bed) << error;
  // The mount m0 is the identity and the bed is 0.09 up: its z row folds to constants.
  EXPECT_EQ(ctx.term(bed->t[2]).op, solver::Op::Const);
  EXPECT_EQ(ctx.term(bed->t[2]).value, 0.09);
  EXPECT_EQ(ctx.term(bed->r[8]).value, 1.0);
  EXPECT_EQ(ctx.term(bed->r[2]).value, 0.0);
  EXPECT_EQ(ctx.term(bed->r[6]).value, 0.0);
  // The Carrier's root is the mount m1 = translate(1, 0, 0) * rotz(pi): a state-free frame.
  const auto carrier = sym.frame("Carrier", "root", &error);
  ASSERT_TRUE(carrier) << error;
  for (solver::TermId t : carrier->t) EXPECT_EQ(ctx.term(t).op, solver::Op::Const);
  EXPECT_EQ(ctx.term(carrier->t[0]).value, 1.0);
  // Variables have the declared ranges, rounded outward.
  const solver::TermId theta = sym.variable("Cart", "theta");
  const solver::Variable& v = ctx.variables().at(static_cast<std::size_t>(ctx.term(theta).n));
  EXPECT_EQ(v.name, "Cart.theta");
  EXPECT_LT(v.domain.lo, -M_PI);
  EXPECT_GT(v.domain.lo, -M_PI - 1e-12);
  EXPECT_GT(v.domain.hi, M_PI);
  EXPECT_EQ(sym.variable("Cart", "theta"), theta);  // one variable per name
  const solver::TermId start = sym.variable("Cart", "theta", Instant::Start);
  EXPECT_NE(start, theta);
  EXPECT_EQ(ctx.variables().at(static_cast<std::size_t>(ctx.term(start).n)).name, "Cart.theta@start");
  const solver::TermId dummy = sym.variable("Arm", "dummy");
  // A state without a range is unbounded (SEMANTICS §5: no invented bounds).
  EXPECT_EQ(ctx.variables().at(static_cast<std::size_t>(ctx.term(dummy).n)).domain, Interval::entire());
}

// The Arm's forearm frame in Twist and Turn: rotz(theta) (the Cart) * rotz(c) * roty(b) * roty(a), with
// translations between. Its rotation part is rotz(theta + c) * roty(b + a), and the frame's terms say so
// (symbolic.cpp, from_chain): over a box of the four angles their intervals are the exact ranges, up to
// rounding. The plain product of the four matrices counts each angle's range several times (its r[0]
// spans [-0.463, 0.568] on this box, against [-0.158, 0.376] fused, the product of the exact ranges of
// cos(theta + c) and cos(b + a)), and every state box the footprint search splits pays for that.
TEST(Symbolic, RotationsAboutOneAxisAreFusedIntoOne) {
  const auto checked = load_and_check(model_path("twist-and-turn/as-intended.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  solver::Context ctx;
  SymbolicModel sym(*checked->info, ctx);
  Diagnostic error;
  const auto lower = sym.frame("Arm", "lower", &error);
  ASSERT_TRUE(lower) << error;
  std::vector<Interval> box = ctx.domain();
  auto set = [&](const std::string& process, const std::string& var, double lo, double hi) {
    const solver::TermId t = sym.variable(process, var);
    box.resize(ctx.variables().size());
    box[static_cast<std::size_t>(ctx.term(t).n)] = Interval(lo, hi);
  };
  set("Cart", "theta", 0.6, 1.0);
  set("Arm", "c", 0.4, 0.8);
  set("Arm", "b", 0.5, 0.9);
  set("Arm", "a", 0.3, 0.7);
  std::vector<Interval> values;
  ctx.evaluate(box, values);
  // The exact range of each rotation entry, with psi = theta + c in [1.0, 1.8] and phi = b + a in [0.8, 1.6]
  // (each entry is a product of a cos or sin of psi and one of phi, or one of them alone).
  auto range = [](double (*f)(double), double lo, double hi) {
    double mn = 1e9, mx = -1e9;
    for (int k = 0; k <= 4000; ++k) {
      const double v = f(lo + (hi - lo) * k / 4000.0);
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    return std::pair{mn, mx};
  };
  const auto [cpsi_lo, cpsi_hi] = range(std::cos, 1.0, 1.8);
  const auto [cphi_lo, cphi_hi] = range(std::cos, 0.8, 1.6);
  const Interval r0 = values[static_cast<std::size_t>(lower->r[0])];  // cos(psi) cos(phi)
  const Interval exact = Interval(cpsi_lo, cpsi_hi) * Interval(cphi_lo, cphi_hi);
  EXPECT_LE(r0.lo, std::cos(1.0) * std::cos(0.8));  // encloses (a sample of the true range)
  EXPECT_GE(r0.hi, std::cos(1.0) * std::cos(0.8));
  EXPECT_LE(r0.width(), exact.width() + 1e-3) << "r[0] = [" << r0.lo << ", " << r0.hi << "]";
  // r[8] = cos(phi): the Cart and the turntable do not enter it at all.
  const Interval r8 = values[static_cast<std::size_t>(lower->r[8])];
  EXPECT_LE(r8.width(), (cphi_hi - cphi_lo) + 1e-9) << "r[8] = [" << r8.lo << ", " << r8.hi << "]";
}

TEST(Symbolic, InvariantIsTheStateRanges) {
  const auto checked = load_and_check(model_path("fetch/as-intended.pgcdm"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  solver::Context ctx;
  SymbolicModel sym(*checked->info, ctx);
  Diagnostic error;
  const auto inv = sym.invariant("A", Instant::Start, &error);
  ASSERT_TRUE(inv) << error;
  std::set<std::string> names;
  for (const solver::Variable& v : ctx.variables()) names.insert(v.name);
  EXPECT_EQ(names, (std::set<std::string>{"A.a@start", "A.b@start", "A.c@start"}));
  auto at = [&](double a, double b, double c) {
    solver::Box box;
    for (const solver::Variable& v : ctx.variables()) {
      box.push_back(Interval::point(v.name == "A.a@start" ? a : v.name == "A.b@start" ? b : c));
    }
    return solver::evaluate(ctx, *inv, box, 0);
  };
  EXPECT_EQ(at(kMaxAB, -kMaxAB, 0), Truth::True);  // the bounds themselves (closed)
  EXPECT_EQ(at(0, 0, M_PI), Truth::True);
  EXPECT_EQ(at(kMaxAB + 1e-9, 0, 0), Truth::False);
  EXPECT_EQ(at(0, 0, -3.2), Truth::False);
}

// Every shape kind, including those the experiments do not use, against shape_membership.cpp.
TEST(Symbolic, MembershipOfEveryShapeKind) {
  const auto checked = check_text(R"(
type S {
  state x between -1 and 1;
  state t between -pi and pi;
  frame f = root * translate(x, 0.1, -0.2) * rotz(t) * rotx(0.3) * roty(-0.4);
  shape s0 = box(f, point(0.1, 0, 0), vector(0.2, -0.3, 0.4), 0.01, 0.02, 0.03);
  shape s1 = box_corners(f, point(0.3, -0.2, 0), point(-0.1, 0.2, 0.4 + x / 4));
  shape s2 = cylinder(f, 0.3, 0.5, 0.05);
  shape s3 = sphere(f, 0.4);
  shape s4 = halfsphere(f, 0.4);
  shape s5 = capsule(f, 0.2, -0.5);
  shape s6 = capsule(f, 0.2, 0.3 + x / 4);
  shape s7 = hexprism(f, 0.15, 0.25, 0.3);
  shape s8 = prism(f, 0.3, point(0, 0, 0), point(0.5, 0, 0), point(0, 0.5, 0));
  shape s9 = prism(f, 0.3, point(0, 0, 1), point(-0.1, 0.5, 0), point(0.5, 0.1, 0), point(0.4, -0.3, 0));
  shape s10 = ring(f, 0.2, 0.4, 0.3);
  shape s11 = sector(f, 0.1, 0.5, 0.3, -0.5, 1);
  shape s12 = sector(f, 0.1, 0.5, 0.3, 2.5, -1.5);
  shape s13 = sector(f, 0, 0.5, 0.3, 0, 7);
  shape s14 = sector(f, 0.1, 0.5, 0.3, t, t + 3 * x + 3.5);
  shape s15 = union(sphere(world * translate(0.5, 0, 0), 0.2), box(root, point(x, 0, 0), vector(0.1, 0.1, 0.1)));
  shape s16 = box(root * rotz(t), point(root, 0.1, 0, 0), vector(world, 0.1, 0.2, 0.3));
  footprint own = sphere(root, 1);
}
process P : S on world program { skip; }
)");
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const ModelInfo& info = *checked->info;
  const ResolvedProcess* p = info.process("P");
  solver::Context ctx;
  SymbolicModel sym(info, ctx);
  std::array<solver::TermId, 3> pv{};
  for (std::size_t i = 0; i < 3; ++i) pv[i] = sym.free_variable(std::string("q.") + "xyz"[i], Interval(-10, 10));
  struct Entry {
    std::string name;
    SymShape shape;
    solver::FormulaId in;
  };
  std::vector<Entry> entries;
  for (int i = 0; i <= 16; ++i) {
    std::string name = std::to_string(i);
    name.insert(name.begin(), 's');  // (not "s" + ...: GCC 12's -Wrestrict false positive at -O3)
    Diagnostic error;
    const auto v = sym.evaluate(*p->type->macros.at(name)->body, "P", &error);
    ASSERT_TRUE(v) << name << ": " << error;
    const SymShape& s = std::get<SymShape>(*v);
    const auto in = sym.inside(SymPoint{pv}, s);
    ASSERT_TRUE(in) << name;
    entries.push_back({name, s, *in});
  }
  Rng rng(42);
  std::map<std::string, std::array<long, 3>> counts;  // true, false, unknown
  for (int sample = 0; sample < 400; ++sample) {
    const StateValues state{{"P.x", uniform(rng, -1, 1)}, {"P.t", uniform(rng, -M_PI, M_PI)}};
    ModelEvaluator numeric(info, state);
    Diagnostic error;
    const Eigen::Isometry3d f = *numeric.frame("P", "f", &error);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d q = f * Eigen::Vector3d(uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6), uniform(rng, -0.3, 0.7));
      std::map<std::string, double> at = {{"P.x", state.at("P.x")}, {"P.t", state.at("P.t")},
                                          {"q.x", q.x()}, {"q.y", q.y()}, {"q.z", q.z()}};
      solver::Box box;
      for (const solver::Variable& v : ctx.variables()) box.push_back(Interval::point(at.at(v.name)));
      std::vector<Interval> values;
      ctx.evaluate(box, values);
      for (const Entry& e : entries) {
        const auto placed = numeric.evaluate(*p->type->macros.at(e.name)->body, "P", &error);
        ASSERT_TRUE(placed) << error;
        const std::optional<bool> expected = geometry::contains(std::get<PlacedShape>(*placed), q);
        ASSERT_TRUE(expected.has_value());
        const Truth t = truth_of(ctx, e.in, values);
        if (k == 0) {
          const Truth reference = solver::evaluate(ctx, e.in, box, 0);
          if (reference != Truth::Unknown) {
            EXPECT_EQ(t, reference) << e.name;
          }
        }
        ++counts[e.name][t == Truth::True ? 0 : t == Truth::False ? 1 : 2];
        if (t == Truth::Unknown) continue;
        EXPECT_EQ(t == Truth::True, *expected) << e.name << " at " << q.transpose() << " x=" << state.at("P.x")
                                               << " t=" << state.at("P.t");
      }
    }
  }
  for (const auto& [name, c] : counts) {
    EXPECT_GT(c[0], 20) << name << " never inside";
    EXPECT_GT(c[1], 20) << name << " never outside";
    EXPECT_LT(c[2], 10) << name << " undecided too often";
  }
}

TEST(Symbolic, ExpressionsWithoutASymbolicFormAreErrors) {
  const auto checked = check_text(R"(
type T {
  state x between -1 and 1;
  param k = 2 * pi / 3;
  def md = x % 2 > 0;
  def pw = x ** x;
  def p2 = x ** 2;
  def ph = abs(x) ** 0.5;
  def p3 = x ** 1.5;
  def mm = min(x, 0.5, k) + max(x, -0.5, 0.1, 0.2);
  def inh = inside(point(0, 0, 0), hull(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0)));
  def tr = true || x > 0;
  def fa = false;
  footprint own = sphere(root, 1);
}
process P : T on world program { skip; }
)");
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const ResolvedProcess* p = checked->info->process("P");
  solver::Context ctx;
  SymbolicModel sym(*checked->info, ctx);
  auto eval = [&](const std::string& name, Diagnostic* error) {
    return sym.evaluate(*p->type->macros.at(name)->body, "P", error);
  };
  Diagnostic error;
  EXPECT_FALSE(eval("md", &error));
  // At the `%` expression (from its left operand), in the model's file.
  EXPECT_EQ(error.message, "'%' has no symbolic form") << error;
  ASSERT_NE(error.file, nullptr) << error;
  EXPECT_EQ(error.file->path, "test.pgcdm");
  EXPECT_EQ(error.pos, (SourcePos{5, 12})) << error;
  EXPECT_EQ(format_diagnostic(error),
            "test.pgcdm:5:12: error: '%' has no symbolic form\n"
            "  def md = x % 2 > 0;\n"
            "           ^\n");
  EXPECT_FALSE(eval("pw", &error));
  EXPECT_NE(error.message.find("constant exponent"), std::string::npos) << error;
  EXPECT_FALSE(eval("p3", &error));
  EXPECT_FALSE(eval("inh", &error));
  EXPECT_NE(error.message.find("hull"), std::string::npos) << error;
  const auto p2 = eval("p2", &error);
  ASSERT_TRUE(p2) << error;
  EXPECT_EQ(ctx.term(std::get<geometry::SymScalar>(*p2).t).op, solver::Op::Pow);
  const auto ph = eval("ph", &error);
  ASSERT_TRUE(ph) << error;
  EXPECT_EQ(ctx.term(std::get<geometry::SymScalar>(*ph).t).op, solver::Op::Sqrt);
  const auto tr = eval("tr", &error);
  ASSERT_TRUE(tr) << error;
  EXPECT_EQ(ctx.formula(std::get<geometry::SymBool>(*tr).f).kind, solver::FKind::True);
  const auto fa = eval("fa", &error);
  ASSERT_TRUE(fa) << error;
  EXPECT_EQ(ctx.formula(std::get<geometry::SymBool>(*fa).f).kind, solver::FKind::False);
  // Parameters fold to one constant: the evaluator's double.
  const auto mm = eval("mm", &error);
  ASSERT_TRUE(mm) << error;
  solver::Box box{Interval::point(0.25)};
  ASSERT_EQ(ctx.variables().size(), 1u);
  std::vector<Interval> values;
  ctx.evaluate(box, values);
  EXPECT_TRUE(values[static_cast<std::size_t>(std::get<geometry::SymScalar>(*mm).t)].contains(0.25 + 0.25));
  geometry::ModelEvaluator numeric(*checked->info, {});
  EXPECT_TRUE(std::isfinite(std::get<double>(*numeric.evaluate(*p->type->params.at("k")->value, "P", &error))));
  // A hull has no membership formula; unknown names and processes are errors, not exceptions.
  SymShape hull;
  hull.kind = ShapeKind::Hull;
  EXPECT_FALSE(sym.inside(SymPoint{}, hull));
  EXPECT_FALSE(sym.frame("Nobody", "root", &error));
  EXPECT_EQ(error.message, "unknown process 'Nobody'");
  EXPECT_EQ(error.file, nullptr);  // a name the caller gave: no place in the model
  EXPECT_EQ(error.pos.line, 0u);
  EXPECT_FALSE(sym.frame("P", "nowhere", &error));
  EXPECT_FALSE(sym.invariant("Nobody", Instant::Current, &error));
}

}  // namespace
}  // namespace pgcd::frontend::testing
