// ModelEvaluator::violation(): 0 exactly when evaluate() is true (checked on many random states of many
// formulas, at several tolerances), positive and shrinking otherwise, and errors as evaluate()'s.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "model_test_support.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {
namespace {

using frontend::Diagnostic;
using frontend::Expr;
using frontend::testing::all_diagnostics;
using frontend::testing::check_text;
using frontend::testing::load_and_check;
using frontend::testing::source_root;

constexpr const char* kModel = R"(
type V {
  state x between -1 and 1;
  state y between -1 and 1;
  state t between -pi and pi;
  input w;
  frame f = root * translate(0.1, 0.1, -0.2) * rotz(0.3) * rotx(0.3);
  def q = point(x, y, t / 4);
  def near(px, py, d) = dist(q, point(px, py, 0)) <= d;
  def cmp = x < 0.5 && y <= 0.25 && t > -1 && x >= -0.75;
  def eqs = x == 0.5 || y != 0 && t == start(t);
  def neg = !(x < 0 || !(y == 0.25)) && !near(0, 0, 0.5);
  def mixed = near(0.2, 0.1, 0.3) && (x > y || !(t <= 0));
  def viaDef = mixed || !cmp;
  def lit = true && !false && (x < 0 || false);
  def inBox = inside(q, box(f, point(0.1, 0, 0), vector(0.2, -0.3, 0.4), 0.01, 0.02, 0.03));
  def outBox = !inside(q, box(f, point(0.1, 0, 0), vector(0.2, -0.3, 0.4)));
  def inCorners = inside(q, box_corners(f, point(0.3, -0.2, 0), point(-0.1, 0.2, 0.4 + x / 4)));
  def outCorners = !inside(q, box_corners(f, point(0.3, -0.2, 0), point(-0.1, 0.2, 0.4)));
  def inCyl = inside(q, cylinder(f, 0.3, 0.5, 0.05));
  def outCyl = !inside(q, cylinder(f, 0.3, 0.5, 0.05));
  def inSphere = inside(q, sphere(f, 0.4));
  def outSphere = !inside(q, sphere(f, 0.4));
  def inHalf = inside(q, halfsphere(f, 0.4)) && !inside(q, halfsphere(root, 0.1));
  def inCapsule = inside(q, capsule(f, 0.2, -0.5));
  def inHex = inside(q, hexprism(f, 0.15, 0.25, 0.3));
  def inRing = inside(q, ring(f, 0.2, 0.4, 0.3)) || !inside(q, sector(f, 0.1, 0.5, 0.3, -0.5, 1));
  def inUnion = inside(q, union(sphere(world * translate(0.5, 0, 0), 0.2), box(root, point(x, 0, 0), vector(0.1, 0.1, 0.1))));
  def outUnion = !inside(q, union(sphere(world * translate(0.5, 0, 0), 0.2), cylinder(f, 0.3, 0.5)));
  def undefined = sqrt(x) < 0.5 || !(sqrt(y) >= 0.3) && t != t;
  def inputs = w <= x && !(w > y);
  def inHull = inside(q, hull(point(0, 0, 0), point(1, 0, 0), point(0, 1, 0)));
  footprint own = sphere(root, 1);
  motion Go() { modifies x; }
}
process P : V on world program { L0: Go(); }
annotate P { L0: P.cmp || P.mixed && !P.eqs; }
)";

// Random states that often hit the formulas' boundaries: a value is one of a few special ones (the
// constants of the formulas, shifted by 0 or by about the tolerances) or uniform in its range.
double pick(std::mt19937& gen, double lo, double hi) {
  static const double special[] = {0.0, 0.5, 0.25, -0.75, -1.0, 1.0, 0.1, 0.2, 0.3};
  static const double shifts[] = {0.0, 0.0, 1e-9, -1e-9, 1e-3, -1e-3, 1e-12};
  std::uniform_int_distribution<int> coin(0, 2);
  if (coin(gen) == 0) {
    std::uniform_int_distribution<std::size_t> s(0, std::size(special) - 1);
    std::uniform_int_distribution<std::size_t> d(0, std::size(shifts) - 1);
    return special[s(gen)] + shifts[d(gen)];
  }
  return std::uniform_real_distribution<double>(lo, hi)(gen);
}

// For each formula and many random states: violation() is 0 exactly when evaluate() is true, and > 0
// otherwise; both see the same errors. Returns how many states were true and how many false.
std::pair<int, int> compare_on_random_states(const frontend::ModelInfo& info, const std::string& process,
                                             const Expr& formula, const std::map<std::string, Value>& bindings,
                                             const std::vector<std::pair<std::string, std::pair<double, double>>>& vars,
                                             unsigned seed, const std::string& what) {
  std::mt19937 gen(seed);
  int trues = 0, falses = 0;
  for (int k = 0; k < 3000; ++k) {
    StateValues state, start;
    for (const auto& [key, range] : vars) {
      state[key] = pick(gen, range.first, range.second);
      start[key] = k % 2 == 0 ? state[key] : pick(gen, range.first, range.second);
    }
    const double eps = k % 3 == 0 ? 0.0 : k % 3 == 1 ? 1e-9 : 1e-3;
    ModelEvaluator evaluator(info, state);
    evaluator.set_equality_tolerance(eps);
    evaluator.set_start_state(start);
    Diagnostic e1, e2, e3;
    const std::optional<Value> value = evaluator.evaluate(formula, process, &e1, bindings);
    const std::optional<double> v = evaluator.violation(formula, process, &e2, bindings);
    const std::optional<std::vector<double>> terms = evaluator.violations(formula, process, &e3, bindings);
    EXPECT_EQ(value.has_value(), v.has_value()) << what;
    EXPECT_EQ(v.has_value(), terms.has_value()) << what;
    if (!value || !v || !terms) {
      EXPECT_EQ(e1.message, e2.message) << what;
      continue;
    }
    const bool* b = std::get_if<bool>(&*value);
    EXPECT_NE(b, nullptr) << what;
    if (!b) continue;
    double sum = 0;
    for (const double t : *terms) {
      EXPECT_GE(t, 0.0) << what;
      sum += t;
    }
    EXPECT_EQ(sum, *v) << what;
    if (*b) {
      ++trues;
      EXPECT_EQ(*v, 0.0) << what << " at state " << k;
    } else {
      ++falses;
      EXPECT_GT(*v, 0.0) << what << " at state " << k;
      EXPECT_TRUE(std::isfinite(*v)) << what;
    }
  }
  return {trues, falses};
}

TEST(Violation, ZeroExactlyWhenEvaluateIsTrueOnRandomStates) {
  const auto checked = check_text(kModel);
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const frontend::ResolvedProcess* p = checked->info->process("P");
  const std::vector<std::pair<std::string, std::pair<double, double>>> vars = {
      {"P.x", {-1, 1}}, {"P.y", {-1, 1}}, {"P.t", {-M_PI, M_PI}}, {"P.w", {-1, 1}}};
  unsigned seed = 1;
  for (const auto& [name, macro] : p->type->macros) {
    if (macro->is_shape || name == "q" || name == "near" || name == "inHull") continue;
    const auto [trues, falses] = compare_on_random_states(*checked->info, "P", *macro->body, {}, vars, ++seed, name);
    EXPECT_GT(trues, 0) << name;
    EXPECT_GT(falses, 0) << name;
  }
  // An annotation: fields P.cmp, P.mixed expanded in P's context.
  const auto [trues, falses] =
      compare_on_random_states(*checked->info, "P", *frontend::annotation_at(*p, "L0"), {}, vars, 99, "annotation");
  EXPECT_GT(trues, 0);
  EXPECT_GT(falses, 0);
}

TEST(Violation, ZeroExactlyWhenEvaluateIsTrueForTheCartAndArmMotions) {
  const auto checked = load_and_check((source_root() / "models/fetch/as-intended.pgcdm").string());
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const frontend::ModelInfo& info = *checked->info;
  const double ab = 13 * M_PI / 18;
  const std::vector<std::pair<std::string, std::pair<double, double>>> vars = {
      {"C.x", {-0.5, 2.5}}, {"C.y", {-0.5, 0.5}}, {"C.theta", {-M_PI, M_PI}},
      {"A.a", {-ab, ab}},   {"A.b", {-ab, ab}},   {"A.c", {-M_PI, M_PI}}};
  const std::map<std::string, Value> cart_args = {
      {"phi", 1.0}, {"src", PointValue{{0, 0, 0}}}, {"dst", PointValue{{2, 0, 0}}}, {"x0", 0.0}, {"y0", 0.0},
      {"t", 0.0},   {"delta", 2.0},                 {"r", 0.5},                    {"alpha", M_PI / 2}};
  const std::map<std::string, Value> arm_args = {{"c0", 0.0}, {"b0", -ab}, {"a0", ab}, {"c1", 0.5}, {"b1", 0.3},
                                                 {"a1", 1.0}, {"phi0", 0.0}, {"phi1", 0.3},
                                                 {"target", PointValue{{0.3, 0.1, 0.5}}},
                                                 {"bin", PointValue{{0.3, 0.1, 0.2}}}};
  unsigned seed = 100;
  int cases = 0;
  for (const auto& [process, args] : {std::pair{"C", &cart_args}, std::pair{"A", &arm_args}}) {
    for (const auto& [name, motion] : info.process(process)->type->motions) {
      for (const Expr* formula : {motion->pre.get(), motion->inv.get(), motion->post.get()}) {
        if (!formula) continue;
        compare_on_random_states(info, process, *formula, *args, vars, ++seed, std::string(process) + "." + name);
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 20);
}

class ViolationValues : public ::testing::Test {
 protected:
  void SetUp() override {
    checked_ = check_text(kModel);
    ASSERT_TRUE(checked_->info) << all_diagnostics(checked_->diags);
  }
  double at(const std::string& def, StateValues state, double eps = 0.0) {
    ModelEvaluator evaluator(*checked_->info, std::move(state));
    evaluator.set_equality_tolerance(eps);
    Diagnostic error;
    const auto v = evaluator.violation(*checked_->info->process("P")->type->macros.at(def)->body, "P", &error);
    EXPECT_TRUE(v) << error;
    return v.value_or(-1);
  }
  std::unique_ptr<frontend::testing::Checked> checked_;
};

TEST_F(ViolationValues, ComparisonsAreHingesAndStrictOnesViolateEquality) {
  // cmp = x < 0.5 && y <= 0.25 && t > -1 && x >= -0.75
  EXPECT_EQ(at("cmp", {{"P.x", 0}, {"P.y", 0}, {"P.t", 0}}), 0.0);
  EXPECT_NEAR(at("cmp", {{"P.x", 0}, {"P.y", 1}, {"P.t", 0}}), 0.75, 1e-15);
  EXPECT_NEAR(at("cmp", {{"P.x", 0}, {"P.y", 1}, {"P.t", -3}}), 0.75 + 2 + 1e-9 * 3, 1e-12);
  EXPECT_GT(at("cmp", {{"P.x", 0.5}, {"P.y", 0}, {"P.t", 0}}), 0.0);  // strict at equality
  EXPECT_LT(at("cmp", {{"P.x", 0.5}, {"P.y", 0}, {"P.t", 0}}), 1e-8);
  EXPECT_EQ(at("cmp", {{"P.x", 0}, {"P.y", 0.25}, {"P.t", 0}}), 0.0);  // non-strict at equality
  // eqs = x == 0.5 || y != 0 && t == start(t): the smaller side of the ||
  // (t == start(t) holds: no start state was set). Left: |0.62 - 0.5| - 0.1; right: y != 0 violated by
  // 0.1 - |y| plus the gap.
  EXPECT_NEAR(at("eqs", {{"P.x", 0.62}, {"P.y", 0}, {"P.t", 0}}, 0.1), 0.02, 1e-15);
  EXPECT_NEAR(at("eqs", {{"P.x", 0.75}, {"P.y", 0}, {"P.t", 0}}, 0.1), 0.1 + 1e-9, 1e-15);
  EXPECT_EQ(at("eqs", {{"P.x", 0.55}, {"P.y", 0}, {"P.t", 0}}, 0.1), 0.0);
  EXPECT_GT(at("eqs", {{"P.x", 0.75}, {"P.y", 0}, {"P.t", 0}}, 0.0), 0.0);
}

TEST_F(ViolationValues, ShrinksTowardsASatisfyingState) {
  // near(0.2, 0.1, 0.3) && (x > y || !(t <= 0)); the distance to (0.2, 0.1, 0) shrinks along the way there.
  double last = std::numeric_limits<double>::infinity();
  for (double s = 0; s <= 1.0; s += 0.125) {
    const double v = at("mixed", {{"P.x", 1 - 0.8 * s}, {"P.y", -1 + 1.1 * s}, {"P.t", 0}});
    EXPECT_LE(v, last);
    last = v;
  }
  EXPECT_EQ(last, 0.0);
}

TEST_F(ViolationValues, InsideIsTheDistanceToTheShape) {
  // The sphere of radius 0.4 about f's origin (0.1, 0.1, -0.2): q = (x, y, t / 4).
  const double d = std::sqrt(0.9 * 0.9 + 0.2 * 0.2);
  EXPECT_NEAR(at("inSphere", {{"P.x", 1.0}, {"P.y", 0.1}, {"P.t", 0}}), d - 0.4, 1e-12);
  EXPECT_EQ(at("inSphere", {{"P.x", 0.1}, {"P.y", 0.1}, {"P.t", -0.8}}), 0.0);
  // Leaving it: the depth, plus the small gap.
  EXPECT_NEAR(at("outSphere", {{"P.x", 0.1}, {"P.y", 0.1}, {"P.t", -0.8}}), 0.4, 1e-8);
  EXPECT_GT(at("outSphere", {{"P.x", 0.1}, {"P.y", 0.1}, {"P.t", -0.8}}), 0.4);
  // The hexprism has no distance here: 1 when violated.
  EXPECT_EQ(at("inHex", {{"P.x", 1.0}, {"P.y", 1.0}, {"P.t", 0}}), 1.0);
}

TEST_F(ViolationValues, ConjunctsThroughDefsAndNegations) {
  ModelEvaluator evaluator(*checked_->info, {{"P.x", 0.9}, {"P.y", 0.9}, {"P.t", 0}});
  const auto& macros = checked_->info->process("P")->type->macros;
  // cmp: four conjuncts; neg = !(x < 0 || !(y == 0.25)) && !near(..): three (x >= 0, y == 0.25, !near).
  EXPECT_EQ(evaluator.violations(*macros.at("cmp")->body, "P", nullptr)->size(), 4u);
  EXPECT_EQ(evaluator.violations(*macros.at("neg")->body, "P", nullptr)->size(), 3u);
  EXPECT_EQ(evaluator.violations(*macros.at("mixed")->body, "P", nullptr)->size(), 2u);
  EXPECT_EQ(evaluator.violations(*macros.at("viaDef")->body, "P", nullptr)->size(), 1u);
}

TEST_F(ViolationValues, ErrorsAsEvaluate) {
  ModelEvaluator evaluator(*checked_->info, {});
  const Expr& cmp = *checked_->info->process("P")->type->macros.at("cmp")->body;
  Diagnostic e1, e2;
  EXPECT_FALSE(evaluator.evaluate(cmp, "Nobody", &e1));
  EXPECT_FALSE(evaluator.violation(cmp, "Nobody", &e2));
  EXPECT_EQ(e1.message, e2.message);
  EXPECT_EQ(e2.message, "unknown process 'Nobody'");
  const Expr& hull = *checked_->info->process("P")->type->macros.at("inHull")->body;
  Diagnostic e3, e4;
  EXPECT_FALSE(evaluator.evaluate(hull, "P", &e3));
  EXPECT_FALSE(evaluator.violation(hull, "P", &e4));
  EXPECT_EQ(e3.message, e4.message);
  EXPECT_EQ(e3.pos, e4.pos);
}

}  // namespace
}  // namespace pgcd::geometry
