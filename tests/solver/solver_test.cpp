// Branch-and-prune verdicts (issue 6): known unsat and sat formulas with trig, boundary cases, equalities
// in hypotheses and goals, the budget, and a sampling cross-check of every unsat answer.
#include <gtest/gtest.h>

#include <cfenv>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "pgcd/solver/solver.h"

#ifndef PGCD_SOLVER_SAMPLE_DIVISOR
#define PGCD_SOLVER_SAMPLE_DIVISOR 1
#endif

namespace {

using namespace pgcd::solver;

constexpr double kPi = 3.141592653589793;

struct Case {
  std::string name;
  std::function<FormulaId(Context&)> build;
  Verdict expected;
  Options options{};
};

// Tip of a planar two-link arm (links 0.5 and 0.3) at angles t1, t2: (px, py).
std::pair<TermId, TermId> arm_tip(Context& c) {
  const TermId t1 = c.var("t1", {-kPi, kPi});
  const TermId t2 = c.var("t2", {-kPi, kPi});
  const TermId t12 = c.add(t1, t2);
  const TermId l1 = c.constant(0.5);
  const TermId l2 = c.constant(0.3);
  const TermId px = c.add(c.mul(l1, c.cos(t1)), c.mul(l2, c.cos(t12)));
  const TermId py = c.add(c.mul(l1, c.sin(t1)), c.mul(l2, c.sin(t12)));
  return {px, py};
}

TermId dist2(Context& c, TermId px, TermId py, double x0, double y0) {
  return c.add(c.pow(c.sub(px, c.constant(x0)), 2), c.pow(c.sub(py, c.constant(y0)), 2));
}

// Point (x, y) inside the square of half side h centred at the origin and rotated by angle th.
FormulaId in_rotated_square(Context& c, TermId x, TermId y, TermId th, double h) {
  const TermId u = c.add(c.mul(c.cos(th), x), c.mul(c.sin(th), y));
  const TermId v = c.sub(c.mul(c.cos(th), y), c.mul(c.sin(th), x));
  const TermId hh = c.constant(h);
  return c.conj({c.le(c.abs(u), hh), c.le(c.abs(v), hh)});
}

FormulaId in_box(Context& c, TermId x, TermId y, double x0, double x1, double y0, double y1) {
  return c.conj({c.ge(x, c.constant(x0)), c.le(x, c.constant(x1)), c.ge(y, c.constant(y0)),
                 c.le(y, c.constant(y1))});
}

std::vector<Case> corpus() {
  std::vector<Case> cs;
  cs.push_back({"arm never reaches beyond 0.81",
                [](Context& c) {
                  auto [px, py] = arm_tip(c);
                  return c.gt(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.81 * 0.81));
                },
                Verdict::Unsat});
  cs.push_back({"arm never comes closer than 0.19 to its base",
                [](Context& c) {
                  auto [px, py] = arm_tip(c);
                  return c.lt(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.19 * 0.19));
                },
                Verdict::Unsat});
  cs.push_back({"arm reaches within 0.01 of (0.6, 0.4)",
                [](Context& c) {
                  auto [px, py] = arm_tip(c);
                  return c.le(dist2(c, px, py, 0.6, 0.4), c.constant(1e-4));
                },
                Verdict::Sat});
  cs.push_back({"arm tip exactly at distance 0.8 (equality hypothesis, sat within eps)",
                [](Context& c) {
                  auto [px, py] = arm_tip(c);
                  return c.eq(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.64));
                },
                Verdict::Sat});
  cs.push_back({"rotated square (45 deg) misses the box x >= 0.75",
                [](Context& c) {
                  const TermId x = c.var("x", {-2, 2});
                  const TermId y = c.var("y", {-2, 2});
                  const TermId th = c.var("th", {kPi / 4 - 0.01, kPi / 4 + 0.01});
                  return c.conj(in_rotated_square(c, x, y, th, 0.5), in_box(c, x, y, 0.75, 1.5, -0.2, 0.2));
                },
                Verdict::Unsat});
  cs.push_back({"rotated square (45 deg) meets the box x >= 0.65",
                [](Context& c) {
                  const TermId x = c.var("x", {-2, 2});
                  const TermId y = c.var("y", {-2, 2});
                  const TermId th = c.var("th", {kPi / 4 - 0.01, kPi / 4 + 0.01});
                  return c.conj(in_rotated_square(c, x, y, th, 0.5), in_box(c, x, y, 0.65, 1.5, -0.2, 0.2));
                },
                Verdict::Sat});
  cs.push_back({"touching closed boxes share x = 1",
                [](Context& c) {
                  const TermId x = c.var("x", {-5, 5});
                  const TermId y = c.var("y", {-5, 5});
                  return c.conj(in_box(c, x, y, 0, 1, 0, 1), in_box(c, x, y, 1, 2, 0, 1));
                },
                Verdict::Sat});
  cs.push_back({"touching open boxes are disjoint",
                [](Context& c) {
                  const TermId x = c.var("x", {-5, 5});
                  const TermId y = c.var("y", {-5, 5});
                  const TermId zero = c.constant(0);
                  const TermId one = c.constant(1);
                  const TermId two = c.constant(2);
                  return c.conj({c.lt(zero, x), c.lt(x, one), c.lt(zero, y), c.lt(y, one), c.lt(one, x),
                                 c.lt(x, two), c.lt(zero, y), c.lt(y, one)});
                },
                Verdict::Unsat});
  cs.push_back({"strict against non-strict: x < 1 and x >= 1",
                [](Context& c) {
                  const TermId x = c.var("x", {-5, 5});
                  return c.conj(c.lt(x, c.constant(1)), c.ge(x, c.constant(1)));
                },
                Verdict::Unsat});
  cs.push_back({"x = 0.3 implies x = 0.3 (proved)",
                [](Context& c) {
                  const TermId x = c.var("x", {-10, 10});
                  return c.vc(c.eq(x, c.constant(0.3)), c.eq(x, c.constant(0.3)), 1e-9);
                },
                Verdict::Unsat});
  cs.push_back({"x = 0.3 does not imply x = 0.3000001 (eps 1e-9)",
                [](Context& c) {
                  const TermId x = c.var("x", {-10, 10});
                  return c.vc(c.eq(x, c.constant(0.3)), c.eq(x, c.constant(0.3000001)), 1e-9);
                },
                Verdict::Sat});
  cs.push_back({"x = 0.3 implies x = 0.3 + 1e-10 within eps 1e-9",
                [](Context& c) {
                  const TermId x = c.var("x", {-10, 10});
                  return c.vc(c.eq(x, c.constant(0.3)), c.eq(x, c.constant(0.3 + 1e-10)), 1e-9);
                },
                Verdict::Unsat});
  cs.push_back({"unit circle with x > 0.99 has y <= 0.15",
                [](Context& c) {
                  const TermId x = c.var("x", {-2, 2});
                  const TermId y = c.var("y", {-2, 2});
                  const TermId circle = c.add(c.pow(x, 2), c.pow(y, 2));
                  const FormulaId hyp = c.conj(c.eq(circle, c.constant(1)), c.gt(x, c.constant(0.99)));
                  return c.vc(hyp, c.le(y, c.constant(0.15)));
                },
                Verdict::Unsat});
  cs.push_back({"angle of a point on the circle: atan2 and sqrt",
                [](Context& c) {
                  const TermId x = c.var("x", {0.1, 2});
                  const TermId y = c.var("y", {0.1, 2});
                  const FormulaId hyp = c.le(c.sqrt(c.add(c.pow(x, 2), c.pow(y, 2))), c.constant(1));
                  // In the first quadrant, atan2(y, x) is below pi/2 and tan(atan2) = y/x is positive.
                  return c.vc(hyp, c.conj(c.lt(c.atan2(y, x), c.constant(1.5707963)),
                                          c.gt(c.div(y, x), c.constant(0))));
                },
                Verdict::Unsat});
  cs.push_back({"disjunction: x <= -1 or x >= 1, with x^2 < 1",
                [](Context& c) {
                  const TermId x = c.var("x", {-3, 3});
                  return c.conj(c.disj(c.le(x, c.constant(-1)), c.ge(x, c.constant(1))),
                                c.lt(c.pow(x, 2), c.constant(1)));
                },
                Verdict::Unsat});
  cs.push_back({"min/max/abs/tan",
                [](Context& c) {
                  const TermId x = c.var("x", {-1, 1});
                  const TermId y = c.var("y", {-1, 1});
                  return c.conj({c.gt(c.min(x, y), c.constant(0.5)), c.lt(c.max(x, y), c.constant(0.9)),
                                 c.gt(c.tan(x), c.constant(1.2)), c.le(c.abs(c.sub(x, y)), c.constant(0.1))});
                },
                Verdict::Sat});
  cs.push_back({"tan(x) > 1.6 with x in [0.5, 1] is impossible (tan 1 < 1.56)",
                [](Context& c) {
                  const TermId x = c.var("x", {0.5, 1});
                  return c.gt(c.tan(x), c.constant(1.6));
                },
                Verdict::Unsat});
  cs.push_back({"sqrt of a negative is undefined: sqrt(x) >= 0 with x <= -1 has no point",
                [](Context& c) {
                  const TermId x = c.var("x", {-3, 3});
                  return c.conj(c.ge(c.sqrt(x), c.constant(0)), c.le(x, c.constant(-1)));
                },
                Verdict::Unsat});
  return cs;
}

TEST(SolverTest, CorpusVerdictsWitnessesAndSamplingCrossCheck) {
  std::mt19937_64 rng(42);
  const long samples = 100000 / PGCD_SOLVER_SAMPLE_DIVISOR;
  for (const Case& k : corpus()) {
    Context c;
    const FormulaId f = k.build(c);
    const Result r = solve(c, f, k.options);
    std::printf("%-72s %-7s boxes %6zu contractions %7zu %.3f s\n", k.name.c_str(), to_string(r.verdict),
                r.stats.boxes, r.stats.contractions, r.stats.seconds);
    EXPECT_EQ(r.verdict, k.expected) << k.name << ": " << c.show_formula(f);
    if (r.verdict == Verdict::Sat) {
      bool exact = false;
      EXPECT_TRUE(check_witness(c, f, r.witness.point, 1e-9, &exact)) << k.name;
      EXPECT_EQ(exact, r.witness.equalities_exact);
      const Box d = c.domain();
      for (std::size_t i = 0; i < d.size(); ++i) EXPECT_TRUE(d[i].contains(r.witness.point[i])) << k.name;
    }
    if (r.verdict == Verdict::Unsat) {
      const Box d = c.domain();
      std::vector<double> p(d.size());
      long hits = 0;
      for (long s = 0; s < samples; ++s) {
        for (std::size_t i = 0; i < d.size(); ++i) {
          p[i] = std::uniform_real_distribution<double>(d[i].lo, d[i].hi)(rng);
        }
        if (check_witness(c, f, p, 1e-9)) ++hits;
      }
      EXPECT_EQ(hits, 0) << k.name << ": a sampled point satisfies a formula proved unsat";
    }
  }
}

TEST(SolverTest, TrigArgumentsAreNarrowedByShaving) {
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
