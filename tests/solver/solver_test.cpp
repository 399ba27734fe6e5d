// Branch-and-prune verdicts: known unsat and sat formulas with trig, boundary cases, equalities
// in hypotheses and goals, the budget (the sampling cross-check of the unsat answers: sampling_test.cpp).
#include <gtest/gtest.h>

#include <cfenv>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "corpus.h"
#include "pgcd/solver/solver.h"


namespace {

using namespace pgcd::solver;
namespace corpus = pgcd::solver::corpus;
using corpus::arm_tip;
using corpus::Case;

TEST(SolverTest, CorpusVerdictsAndWitnesses) {
  std::size_t ceres_runs = 0;
  std::size_t ceres_witnesses = 0;
  std::size_t sat = 0;
  for (const Case& k : corpus::solver_corpus()) {
    Context c;
    const FormulaId f = k.build(c);
    const Result r = solve(c, f, k.options);
    std::printf("%-78s %-7s boxes %6zu contractions %7zu ceres %3zu/%zu %.3f s\n", k.name.c_str(),
                to_string(r.verdict), r.stats.boxes, r.stats.contractions, r.stats.ceres_witnesses,
                r.stats.ceres_runs, r.stats.seconds);
    ceres_runs += r.stats.ceres_runs;
    ceres_witnesses += r.stats.ceres_witnesses;
    EXPECT_EQ(r.verdict, k.expected) << k.name << ": " << c.show_formula(f);
    if (r.verdict == Verdict::Sat) {
      ++sat;
      bool exact = false;
      EXPECT_TRUE(check_witness(c, f, r.witness.point, 1e-9, &exact)) << k.name;
      EXPECT_EQ(exact, r.witness.equalities_exact);
      const Box d = c.domain();
      for (std::size_t i = 0; i < d.size(); ++i) EXPECT_TRUE(d[i].contains(r.witness.point[i])) << k.name;
    }
  }
  std::printf("corpus: %zu sat, Ceres runs %zu, witnesses from Ceres %zu\n", sat, ceres_runs,
              ceres_witnesses);
}

TEST(SolverTest, CorpusVerdictsWithPlainWidestVariableBisection) {
  // The gap-guided bisection changes only the search order, never a verdict: the same corpus without it.
  for (const Case& k : corpus::solver_corpus()) {
    Context c;
    const FormulaId f = k.build(c);
    Options o = k.options;
    o.gap_guided_split = false;
    const Result r = solve(c, f, o);
    EXPECT_EQ(r.verdict, k.expected) << k.name;
    if (r.verdict == Verdict::Sat) {
      EXPECT_TRUE(check_witness(c, f, r.witness.point, 1e-9)) << k.name;
    }
  }
}

TEST(SolverTest, CertifiedGapGuidesSplitsAwayFromIrrelevantVariables) {
  // The arm's reach with an unrelated wide variable z: bisecting the widest (relative) variable wastes
  // splits on z and runs out of budget; the certified gap points at the reach conjunct (t1, t2 only).
  auto build = [](Context& c) {
    auto [px, py] = arm_tip(c);
    const TermId z = c.var("z", {-1000, 1000});
    return c.conj(c.gt(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.81 * 0.81)),
                  c.le(c.abs(z), c.constant(1000)));
  };
  std::size_t boxes[2] = {0, 0};
  for (int guided = 0; guided < 2; ++guided) {
    Context c;
    const FormulaId f = build(c);
    Options o;
    o.gap_guided_split = guided == 1;
    const Result r = solve(c, f, o);
    EXPECT_NE(r.verdict, Verdict::Sat);
    if (guided == 1) {
      EXPECT_EQ(r.verdict, Verdict::Unsat);
    }
    boxes[guided] = r.stats.boxes;
    std::printf("gap-guided %d: %s after %zu boxes, %zu guided splits, %zu Ceres runs\n", guided,
                to_string(r.verdict), r.stats.boxes, r.stats.guided_splits, r.stats.ceres_runs);
  }
  EXPECT_LT(boxes[1], boxes[0] / 10);
}

TEST(SolverTest, TrigArgumentsAreNarrowedByTheirInverseImages) {
  // sin(x) >= 0.9999 on [0, 1.5] is unsat (sin 1.5 = 0.99749...); on [0, 1.6] it is sat near pi/2.
  for (double hi : {1.5, 1.6}) {
    Context c;
    const TermId x = c.var("x", {0, hi});
    const FormulaId f = c.ge(c.sin(x), c.constant(0.9999));
    const Result r = solve(c, f);
    EXPECT_EQ(r.verdict, hi < 1.55 ? Verdict::Unsat : Verdict::Sat);
    EXPECT_LT(r.stats.boxes, 50u);
  }
  // cos(x) = 0.5 on [0, 3] pins x to pi/3 within eps.
  Context c;
  const TermId x = c.var("x", {0, 3});
  const Result r = solve(c, c.eq(c.cos(x), c.constant(0.5)));
  ASSERT_EQ(r.verdict, Verdict::Sat);
  EXPECT_NEAR(r.witness.point[0], 1.0471975511965976, 1e-8);
  EXPECT_FALSE(r.witness.equalities_exact);
}

TEST(SolverTest, ExactEqualityWitness) {
  Context c;
  const TermId x = c.var("x", {-10, 10});
  const FormulaId f = c.vc(c.eq(x, c.constant(0.3)), c.eq(x, c.constant(0.3000001)), 1e-9);
  const Result r = solve(c, f);
  ASSERT_EQ(r.verdict, Verdict::Sat);
  EXPECT_EQ(r.witness.point[0], 0.3);
  EXPECT_TRUE(r.witness.equalities_exact);
}

TEST(SolverTest, BudgetGivesUnknownWithTheRemainingBoxes) {
  Context c;
  auto [px, py] = arm_tip(c);
  const FormulaId f = c.gt(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.81 * 0.81));
  Options o;
  o.max_boxes = 5;
  const Result r = solve(c, f, o);
  EXPECT_EQ(r.verdict, Verdict::Unknown);
  EXPECT_FALSE(r.boxes.empty());
  EXPECT_GT(r.undecided, 0u);
  EXPECT_EQ(r.stats.boxes, 5u);
}

TEST(SolverTest, TouchingAtTheReachIsNotProvedFalsely) {
  // |tip| <= 0.8 holds with equality at t2 = 0: "|tip|^2 > 0.64" is unsat in the reals, but intervals
  // cannot refute boxes around t2 = 0; the solver must say unsat or unknown, never sat.
  Context c;
  auto [px, py] = arm_tip(c);
  const FormulaId f = c.gt(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.64));
  Options o;
  o.max_boxes = 20000;
  const Result r = solve(c, f, o);
  EXPECT_NE(r.verdict, Verdict::Sat);
}

TEST(SolverTest, TheReachOfThe13pi18ArmIsTouchedNeverExceeded) {
  // The tip of the fact sheet's arm reaches 0.23 + 0.22 + 0.10 (reals: 0.55 - 2.8e-17) only at a = b = 0:
  // "farther than 0.55" is unsat in the reals but touched in the limit, so interval bisection cannot
  // refute the boxes around (0, 0). Unsat or unknown are honest answers; sat would be unsound.
  Context c;
  const TermId a = c.var("a", {-13 * corpus::kPi / 18, 13 * corpus::kPi / 18});
  const TermId b = c.var("b", {-13 * corpus::kPi / 18, 13 * corpus::kPi / 18});
  const TermId px = c.add(c.mul(c.constant(0.22), c.sin(b)), c.mul(c.constant(0.10), c.sin(c.add(a, b))));
  const TermId py = c.add(c.constant(0.23), c.add(c.mul(c.constant(0.22), c.cos(b)),
                                                  c.mul(c.constant(0.10), c.cos(c.add(a, b)))));
  const FormulaId f = c.gt(c.sqrt(c.add(c.pow(px, 2), c.pow(py, 2))), c.constant(0.55));
  Options o;
  o.max_boxes = 20000;
  const Result r = solve(c, f, o);
  std::printf("|tip| > 0.55: %s after %zu boxes, %zu undecided\n", to_string(r.verdict), r.stats.boxes,
              r.undecided);
  EXPECT_NE(r.verdict, Verdict::Sat);
}

TEST(SolverTest, RejectsOtherRoundingModes) {
  Context c;
  const TermId x = c.var("x", {0, 1});
  const FormulaId f = c.lt(x, c.constant(2));
  std::fesetround(FE_UPWARD);
  EXPECT_THROW(solve(c, f), std::runtime_error);
  std::fesetround(FE_TONEAREST);
  EXPECT_EQ(solve(c, f).verdict, Verdict::Sat);
}

}  // namespace
