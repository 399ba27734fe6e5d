// Outward rounding of the field operations and basic enclosures.
#include <gtest/gtest.h>

#include <cfenv>
#include <cmath>
#include <limits>

#include "pgcd/solver/interval.h"

namespace {

using pgcd::solver::Interval;
namespace s = pgcd::solver;

TEST(IntervalTest, OneThirdEnclosesAndIsNotDegenerate) {
  // The -frounding-math pitfall: without it g++ folded Boost's interval<double>(1)/3 to a point.
  const volatile double one = 1.0;
  const Interval third = Interval::point(one) / Interval::point(3.0);
  EXPECT_LT(third.lo, third.hi);
  EXPECT_EQ(std::nextafter(third.lo, 1.0), third.hi);  // one ulp wide
  // 3 * lo < 1 < 3 * hi exactly: fma gives the exact sign of 3 lo - 1.
  EXPECT_LT(std::fma(3.0, third.lo, -1.0), 0.0);
  EXPECT_GT(std::fma(3.0, third.hi, -1.0), 0.0);
  // Also when the operands are compile-time constants.
  const Interval c = Interval::point(1.0) / Interval::point(3.0);
  EXPECT_EQ(c, third);
}

// sqr is pow(a, 2) bound for bound: signs, zero inside, points, infinite and empty intervals.
TEST(IntervalTest, SquareIsTheSecondPower) {
  const double inf = std::numeric_limits<double>::infinity();
  const Interval cases[] = {Interval(0.1, 0.3),   Interval(-0.3, -0.1), Interval(-0.2, 0.7), Interval(-0.7, 0.2),
                            Interval::point(0.1), Interval::point(-3),  Interval(0, 0),      Interval(1e-200, 1e-150),
                            Interval(1e200, 1e300), Interval(-inf, 2),  Interval(-1, inf),   Interval::entire(),
                            Interval::empty()};
  for (const Interval& a : cases) {
    const Interval q = s::sqr(a), p = s::pow(a, 2);
    if (p.is_empty()) {
      EXPECT_TRUE(q.is_empty());
      continue;
    }
    EXPECT_EQ(q.lo, p.lo) << a.lo << " " << a.hi;
    EXPECT_EQ(q.hi, p.hi) << a.lo << " " << a.hi;
  }
  for (int k = 0; k < 2000; ++k) {
    const double lo = std::ldexp(static_cast<double>(k % 97) - 48.0, -(k % 13)) / 7.0;
    const Interval a(lo, lo + static_cast<double>(k % 11) / 3.0);
    EXPECT_EQ(s::sqr(a).lo, s::pow(a, 2).lo);
    EXPECT_EQ(s::sqr(a).hi, s::pow(a, 2).hi);
  }
}

TEST(IntervalTest, ExactOperationsStayPoints) {
  EXPECT_EQ(Interval::point(0.3) - Interval::point(0.3), Interval::point(0.0));
  EXPECT_EQ(Interval::point(1.5) * Interval::point(2.0), Interval::point(3.0));
  EXPECT_EQ(Interval::point(1.0) + Interval::point(0x1p-52), Interval::point(1.0 + 0x1p-52));
  EXPECT_EQ(s::sqrt(Interval::point(2.25)), Interval::point(1.5));
}

TEST(IntervalTest, InexactSumsAreWidenedOnTheRightSide) {
  // 0.1 + 0.2: the double sum 0.30000000000000004 is above the exact sum of the two doubles.
  const Interval sum = Interval::point(0.1) + Interval::point(0.2);
  EXPECT_EQ(sum.hi, 0.1 + 0.2);
  EXPECT_EQ(sum.lo, std::nextafter(0.1 + 0.2, 0.0));
  // 1 + 2^-60 is not representable: [1, 1 + ulp].
  const Interval t = Interval::point(1.0) + Interval::point(0x1p-60);
  EXPECT_EQ(t.lo, 1.0);
  EXPECT_EQ(t.hi, std::nextafter(1.0, 2.0));
}

TEST(IntervalTest, UnderflowAndOverflowWidenBothWays) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Interval p = Interval::point(tiny) * Interval::point(0.5);
  EXPECT_LE(p.lo, 0.0);
  EXPECT_GT(p.hi, 0.0);
  const double big = std::numeric_limits<double>::max();
  const Interval q = Interval::point(big) * Interval::point(2.0);
  EXPECT_EQ(q.hi, std::numeric_limits<double>::infinity());
  EXPECT_EQ(q.lo, big);
}

TEST(IntervalTest, MultiplicationSignsAndZeroTimesInfinity) {
  const Interval a{-2.0, 3.0};
  const Interval b{-5.0, 4.0};
  EXPECT_EQ(a * b, Interval(-15.0, 12.0));
  const Interval z = Interval::point(0.0) * Interval::entire();
  EXPECT_EQ(z, Interval::point(0.0));
}

TEST(IntervalTest, DivisionByZero) {
  EXPECT_TRUE((Interval::point(1.0) / Interval::point(0.0)).is_empty());
  EXPECT_EQ(Interval::point(1.0) / Interval(-1.0, 1.0), Interval::entire());
}

TEST(IntervalTest, PowersAndRoots) {
  EXPECT_EQ(s::pow(Interval(-2.0, 3.0), 2), Interval(0.0, 9.0));
  EXPECT_EQ(s::pow(Interval(-2.0, 3.0), 3), Interval(-8.0, 27.0));
  EXPECT_EQ(s::pow(Interval(-3.0, -2.0), 2), Interval(4.0, 9.0));
  const Interval r = s::pow_inverse(Interval(4.0, 9.0), Interval::entire(), 2);
  EXPECT_LE(r.lo, -3.0);
  EXPECT_GE(r.hi, 3.0);
  const Interval pos = s::pow_inverse(Interval(4.0, 9.0), Interval(0.0, 10.0), 2);
  EXPECT_LE(pos.lo, 2.0);
  EXPECT_GT(pos.lo, 1.99);
  EXPECT_GE(pos.hi, 3.0);
  EXPECT_TRUE(s::pow_inverse(Interval(-2.0, -1.0), Interval::entire(), 2).is_empty());
  EXPECT_TRUE(s::sqrt(Interval(-2.0, -1.0)).is_empty());
  EXPECT_EQ(s::sqrt(Interval(-2.0, 4.0)), Interval(0.0, 2.0));
}

TEST(IntervalTest, TrigExtremaAndPoles) {
  const double pi = 3.141592653589793;
  EXPECT_EQ(s::sin(Interval(0.0, pi)).hi, 1.0);
  EXPECT_EQ(s::cos(Interval(-0.1, 0.1)).hi, 1.0);
  EXPECT_EQ(s::cos(Interval(3.0, 3.3)).lo, -1.0);
  EXPECT_EQ(s::sin(Interval(0.1, 0.2)).hi < 1.0, true);
  EXPECT_EQ(s::tan(Interval(1.5, 1.6)), Interval::entire());
  EXPECT_TRUE(std::isfinite(s::tan(Interval(-1.5, 1.5)).hi));
  EXPECT_EQ(s::sin(Interval(1e300, 1e300)), Interval(-1.0, 1.0));
  EXPECT_EQ(s::sin(Interval(0.0, 7.0)), Interval(-1.0, 1.0));
  const Interval a = s::atan2(Interval(-1.0, 1.0), Interval(-1.0, -0.5));  // crosses the cut
  EXPECT_LE(a.lo, -pi);
  EXPECT_GE(a.hi, pi);
  const Interval q = s::atan2(Interval(1.0, 2.0), Interval(1.0, 2.0));
  EXPECT_LT(q.lo, std::atan2(1.0, 2.0));
  EXPECT_GT(q.hi, std::atan2(2.0, 1.0));
  EXPECT_LT(q.hi, 1.2);
}

TEST(IntervalTest, ResultsDoNotDependOnTheRoundingModeOfFolding) {
  // The operations assume round-to-nearest at run time; they are correct in it for any operands.
  ASSERT_EQ(std::fegetround(), FE_TONEAREST);
  volatile double x = 0.7;
  const Interval y = Interval::point(x) * Interval::point(x);
  EXPECT_GE(std::fma(x, x, -y.lo), 0.0);
  EXPECT_LE(std::fma(x, x, -y.hi), 0.0);
}

}  // namespace
