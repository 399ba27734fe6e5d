// The contractor: inverse images of sin, cos, tan and atan2 never remove a solution (random small
// boxes, sampled points certified by check_witness must stay in the contracted box), they narrow as much
// as the inverse functions say, and the public contract() / pave() APIs; the Ceres local search finds
// witnesses of equalities that bisection alone does not hit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "pgcd/solver/solver.h"

#ifndef PGCD_SOLVER_SAMPLE_DIVISOR
#define PGCD_SOLVER_SAMPLE_DIVISOR 1
#endif

namespace {

using namespace pgcd::solver;

constexpr double kPi = 3.141592653589793;

bool inside(const Box& b, const std::vector<double>& p) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b[i].contains(p[i])) return false;
  }
  return true;
}

// Random atoms over x, y: band constraints on sin, cos, tan, atan2 of simple arguments.
FormulaId random_formula(Context& c, TermId x, TermId y, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::uniform_int_distribution<int> pick(0, 5);
  const double lo = u(rng);
  const double hi = lo + std::uniform_real_distribution<double>(0.0, 0.8)(rng);
  TermId t = x;
  switch (pick(rng)) {
    case 0: t = c.sin(x); break;
    case 1: t = c.cos(x); break;
    case 2: t = c.tan(x); break;
    case 3: t = c.atan2(y, x); break;
    case 4: t = c.sin(c.add(x, y)); break;
    default: t = c.cos(c.mul(x, y)); break;
  }
  return c.conj(c.ge(t, c.constant(lo)), c.le(t, c.constant(hi)));
}

TEST(ContractTest, TrigInverseImagesNeverRemoveASolution) {
  std::mt19937_64 rng(7);
  const int trials = 4000 / PGCD_SOLVER_SAMPLE_DIVISOR;
  long certified = 0;
  long refuted_boxes = 0;
  long narrowed = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Context c;
    const double cx = std::uniform_real_distribution<double>(-8, 8)(rng);
    const double cy = std::uniform_real_distribution<double>(-8, 8)(rng);
    const double w = std::pow(10.0, std::uniform_real_distribution<double>(-3, 0.8)(rng));
    const TermId x = c.var("x", {cx - w, cx + w});
    const TermId y = c.var("y", {cy - w, cy + w});
    FormulaId f = random_formula(c, x, y, rng);
    if (trial % 2 == 0) f = c.conj(f, random_formula(c, x, y, rng));
    const Box original = c.domain();
    Box b = original;
    const bool alive = contract(c, f, b);
    if (!alive) ++refuted_boxes;
    if (alive && (b[0].width() < original[0].width() || b[1].width() < original[1].width())) ++narrowed;
    std::uniform_real_distribution<double> px(original[0].lo, original[0].hi);
    std::uniform_real_distribution<double> py(original[1].lo, original[1].hi);
    for (int s = 0; s < 200; ++s) {
      const std::vector<double> p{px(rng), py(rng)};
      if (!check_witness(c, f, p, 0.0)) continue;
      ++certified;
      ASSERT_TRUE(alive) << "a refuted box holds the solution (" << p[0] << ", " << p[1]
                         << ") of " << c.show_formula(f);
      ASSERT_TRUE(inside(b, p)) << "contraction removed the solution (" << p[0] << ", " << p[1]
                                << ") of " << c.show_formula(f) << "; box " << b[0].str() << " x "
                                << b[1].str();
    }
  }
  std::printf("%d boxes: %ld refuted, %ld narrowed, %ld certified solutions all kept\n", trials,
              refuted_boxes, narrowed, certified);
  EXPECT_GT(certified, 1000);
  EXPECT_GT(narrowed, trials / 10);
}

TEST(ContractTest, InverseImagesAreTight) {
  {  // sin(x) >= 0.9999 on [0, 3]: x in [asin 0.9999, pi - asin 0.9999]
    Context c;
    const TermId x = c.var("x", {0, 3});
    Box b = c.domain();
    ASSERT_TRUE(contract(c, c.ge(c.sin(x), c.constant(0.9999)), b));
    const double a = std::asin(0.9999);
    EXPECT_LE(b[0].lo, a);
    EXPECT_GE(b[0].hi, kPi - a);
    EXPECT_NEAR(b[0].lo, a, 1e-9);
    EXPECT_NEAR(b[0].hi, kPi - a, 1e-9);
  }
  {  // cos(x) <= -0.5 on [-7, -1]: the one piece [-4pi/3, -2pi/3]
    Context c;
    const TermId x = c.var("x", {-7, -1});
    Box b = c.domain();
    ASSERT_TRUE(contract(c, c.le(c.cos(x), c.constant(-0.5)), b));
    EXPECT_NEAR(b[0].lo, -4 * kPi / 3, 1e-9);
    EXPECT_NEAR(b[0].hi, -2 * kPi / 3, 1e-9);
  }
  {  // tan(x) in [1, 2] on [3, 4.5]: x in [pi + pi/4, pi + atan 2]
    Context c;
    const TermId x = c.var("x", {3, 4.5});
    Box b = c.domain();
    ASSERT_TRUE(contract(c, c.conj(c.ge(c.tan(x), c.constant(1)), c.le(c.tan(x), c.constant(2))), b));
    EXPECT_NEAR(b[0].lo, kPi + kPi / 4, 1e-9);
    EXPECT_NEAR(b[0].hi, kPi + std::atan(2.0), 1e-9);
  }
  {  // Across the pole 3pi/2: |tan(x) - 1.5| <= 0.5 on [3, 5] (one atom, bounded target: the pole rule)
    Context c;
    const TermId x = c.var("x", {3, 5});
    Box b = c.domain();
    ASSERT_TRUE(contract(c, c.le(c.abs(c.sub(c.tan(x), c.constant(1.5))), c.constant(0.5)), b));
    EXPECT_NEAR(b[0].lo, kPi + kPi / 4, 1e-9);
    EXPECT_NEAR(b[0].hi, kPi + std::atan(2.0), 1e-9);
    Box one = c.domain();  // tan(x) >= 1 alone: up to the pole (certified just beyond it)
    ASSERT_TRUE(contract(c, c.ge(c.tan(x), c.constant(1)), one));
    EXPECT_GE(one[0].hi, 3 * kPi / 2);
    EXPECT_LT(one[0].hi, 3 * kPi / 2 + 1e-5);
  }
  {  // atan2(y, x) in [0.2, 0.3] with x in [1, 2], y in [-1, 3]: y in [tan 0.2, 2 tan 0.3]
    Context c;
    const TermId x = c.var("x", {1, 2});
    const TermId y = c.var("y", {-1, 3});
    const TermId th = c.atan2(y, x);
    Box b = c.domain();
    ASSERT_TRUE(contract(c, c.conj(c.ge(th, c.constant(0.2)), c.le(th, c.constant(0.3))), b));
    EXPECT_NEAR(b[1].lo, std::tan(0.2), 1e-6);
    EXPECT_NEAR(b[1].hi, 2 * std::tan(0.3), 1e-6);
  }
  {  // sin(x) > 1.5 has no solution: refuted without bisection
    Context c;
    const TermId x = c.var("x", {-100, 100});
    Box b = c.domain();
    EXPECT_FALSE(contract(c, c.gt(c.sin(x), c.constant(1.5)), b));
  }
}

TEST(ContractTest, PaveCoversTheSolutions) {
  Context c;
  const TermId x = c.var("x", {-2, 2});
  const TermId y = c.var("y", {-2, 2});
  const FormulaId disc = c.le(c.add(c.pow(x, 2), c.pow(c.sin(y), 2)), c.constant(0.5));
  const std::vector<Box> cover = pave(c, disc, c.domain(), 200, 1e-3);
  EXPECT_FALSE(cover.empty());
  EXPECT_LE(cover.size(), 200u);
  double area = 0;
  for (const Box& b : cover) area += b[0].width() * b[1].width();
  EXPECT_LT(area, 16.0 * 0.6);  // much less than the domain
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  long covered = 0;
  for (int s = 0; s < 20000; ++s) {
    const std::vector<double> p{u(rng), u(rng)};
    if (!check_witness(c, disc, p, 0.0)) continue;
    bool in = false;
    for (const Box& b : cover) in = in || inside(b, p);
    ASSERT_TRUE(in) << p[0] << ", " << p[1];
    ++covered;
  }
  EXPECT_GT(covered, 1000);
  const FormulaId none = c.gt(c.add(c.pow(x, 2), c.pow(c.sin(y), 2)), c.constant(5));
  EXPECT_TRUE(pave(c, none, c.domain(), 200, 1e-3).empty());
}

TEST(ContractTest, ContractNarrowsAStateBox) {
  // The VC layer's use: an arm joint box narrowed by "the tip is above height 0.5".
  Context c;
  const TermId a = c.var("a", {-2, 2});
  const TermId tip_y = c.mul(c.constant(0.6), c.cos(a));
  Box b = c.domain();
  ASSERT_TRUE(contract(c, c.ge(tip_y, c.constant(0.5)), b));
  const double bound = std::acos(0.5 / 0.6);
  EXPECT_LE(b[0].lo, -bound);
  EXPECT_GE(b[0].hi, bound);
  EXPECT_LT(b[0].hi, bound + 1e-6);
  Box empty_box = c.domain();
  EXPECT_FALSE(contract(c, c.ge(tip_y, c.constant(0.7)), empty_box));
}

// A prepared formula contracts every box exactly as the formula itself (the search prepares its
// hypothesis once and contracts thousands of boxes with it), also with disjunctions, on random boxes.
TEST(ContractTest, APreparedFormulaContractsAsTheFormula) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-3, 3), w(0, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    Context c;
    const TermId x = c.var("x", {-3, 3});
    const TermId y = c.var("y", {-3, 3});
    const FormulaId f = trial % 2 == 0 ? c.conj(random_formula(c, x, y, rng), random_formula(c, x, y, rng))
                                       : c.disj(random_formula(c, x, y, rng), random_formula(c, x, y, rng));
    const auto prepared = prepare_formula(c, f);
    for (int k = 0; k < 5; ++k) {
      const double x0 = u(rng), y0 = u(rng);
      Box plain{Interval(x0, x0 + w(rng)), Interval(y0, y0 + w(rng))};
      Box again = plain;
      const bool a = contract(c, f, plain);
      const bool b = contract(c, *prepared, again);
      ASSERT_EQ(a, b) << trial;
      if (a) {
        EXPECT_EQ(plain[0], again[0]) << trial;
        EXPECT_EQ(plain[1], again[1]) << trial;
      }
    }
  }
}

TEST(LocalSearchTest, CeresFindsWitnessesOfEqualities) {
  // The circle meets y = sin(3x) + 0.1 cos(5y): two equalities; midpoints of bisected boxes only
  // satisfy both within 1e-9 after very deep bisection.
  Context c;
  const TermId x = c.var("x", {-2, 2});
  const TermId y = c.var("y", {-2, 2});
  const TermId curve =
      c.add(c.sin(c.mul(c.constant(3), x)), c.mul(c.constant(0.1), c.cos(c.mul(c.constant(5), y))));
  const FormulaId f = c.conj({c.eq(c.add(c.pow(x, 2), c.pow(y, 2)), c.constant(1)), c.eq(y, curve),
                              c.gt(x, c.constant(0.2))});
  Options with;
  const Result r = solve(c, f, with);
  ASSERT_EQ(r.verdict, Verdict::Sat);
  EXPECT_GE(r.stats.ceres_runs, 1u);
  EXPECT_EQ(r.stats.ceres_witnesses, 1u);
  EXPECT_TRUE(check_witness(c, f, r.witness.point, 1e-9));
  Options without;
  without.local_search = false;
  without.max_boxes = 20000;
  const Result s = solve(c, f, without);
  EXPECT_EQ(s.stats.ceres_runs, 0u);
  std::printf("with Ceres: %s after %zu boxes (%zu runs, %.4f s); without: %s after %zu boxes (%.4f s)\n",
              to_string(r.verdict), r.stats.boxes, r.stats.ceres_runs, r.stats.seconds,
              to_string(s.verdict), s.stats.boxes, s.stats.seconds);
  EXPECT_LT(r.stats.boxes, s.stats.boxes);
}

TEST(LocalSearchTest, CeresPointsAreOnlyCandidates) {
  // Unsat formula: Ceres runs but the verdict comes from the intervals, never from a local minimum.
  Context c;
  const TermId x = c.var("x", {-3, 3});
  const FormulaId f = c.conj(c.eq(c.sin(x), c.constant(0.5)), c.gt(c.cos(x), c.constant(0.9)));
  const Result r = solve(c, f);
  EXPECT_EQ(r.verdict, Verdict::Unsat);
  EXPECT_EQ(r.stats.ceres_witnesses, 0u);
}

}  // namespace

// An atom that holds on the whole box is skipped (its backward pass could only send back what the
// forward pass found); one that holds on part of it still narrows, and one that holds nowhere refutes.
TEST(ContractTest, OnlyAtomsThatDoNotHoldOnTheWholeBoxNarrowIt) {
  Context c;
  const TermId x = c.var("x", {0, 1});
  const TermId y = c.var("y", {0, 1});
  const TermId s = c.add(x, y);
  auto run = [&](FormulaId f, Box& box) { return contract(c, *prepare_formula(c, f), box); };
  Box box{Interval(0, 1), Interval(0, 1)};
  EXPECT_TRUE(run(c.conj(c.le(s, c.constant(2)), c.ne(x, c.constant(5))), box));
  EXPECT_EQ(box[0], Interval(0, 1));
  EXPECT_EQ(box[1], Interval(0, 1));
  // x + y <= 0.5 holds on part of the box: both variables narrow to [0, 0.5].
  EXPECT_TRUE(run(c.conj(c.le(s, c.constant(2)), c.le(s, c.constant(0.5))), box));
  EXPECT_LE(box[0].hi, 0.5 + 1e-12);
  EXPECT_LE(box[1].hi, 0.5 + 1e-12);
  EXPECT_GE(box[0].hi, 0.5);
  // x == y + 0.25 with x, y in [0, 0.5]: x narrows to [0.25, 0.5], y to [0, 0.25].
  EXPECT_TRUE(run(c.eq(x, c.add(y, c.constant(0.25))), box));
  EXPECT_GE(box[0].lo, 0.25 - 1e-12);
  EXPECT_LE(box[1].hi, 0.25 + 1e-12);
  Box fresh{Interval(0, 1), Interval(0, 1)};
  EXPECT_FALSE(run(c.lt(s, c.constant(0)), fresh));
  Box point{Interval(0.5, 0.5), Interval(0.5, 0.5)};
  EXPECT_FALSE(run(c.ne(s, c.constant(1)), point));
}
