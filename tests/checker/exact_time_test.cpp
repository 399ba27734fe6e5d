// The exact time of a duration computed in doubles (exact_time.h): the simplest rational within a
// few ulps, exact sums, and nullopt instead of a wrong value where 64 bits do not hold the result.
#include "exact_time.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using pgcd::checker::ExactTime;
using pgcd::checker::exact_time_of;

ExactTime of(double d) {
  const auto t = exact_time_of(d);
  EXPECT_TRUE(t.has_value()) << d;
  return t.value_or(ExactTime{});
}

TEST(ExactTime, DecimalsAndFractionsAreTheSimplestRational) {
  EXPECT_EQ(of(1.0), (ExactTime{1, 1}));
  EXPECT_EQ(of(0.1), (ExactTime{1, 10}));
  EXPECT_EQ(of(0.1 + 0.2), (ExactTime{3, 10}));
  EXPECT_EQ(of(1.0 / 3.0), (ExactTime{1, 3}));
  EXPECT_EQ(of(2.0 / 3.0), (ExactTime{2, 3}));
  EXPECT_EQ(of(22.0 / 7.0), (ExactTime{22, 7}));
  EXPECT_EQ(of(0.125), (ExactTime{1, 8}));
  EXPECT_EQ(of(1234567.0), (ExactTime{1234567, 1}));
  EXPECT_EQ(of(0.0), ExactTime::zero());
}

TEST(ExactTime, SumsOfPartsEqualTheWhole) {
  const auto third = of(1.0 / 3.0);
  auto two = pgcd::checker::add(third, third);
  ASSERT_TRUE(two);
  auto three = pgcd::checker::add(*two, third);
  ASSERT_TRUE(three);
  EXPECT_EQ(*three, ExactTime::one());
  const auto half_pi = of(std::numbers::pi / 2), pi = of(std::numbers::pi);
  const auto sum = pgcd::checker::add(half_pi, half_pi);
  ASSERT_TRUE(sum);
  EXPECT_EQ(*sum, pi);
}

TEST(ExactTime, DecimalsOfManyDigitsStayDecimal) {
  EXPECT_EQ(of(0.1234567), (ExactTime{1234567, 10000000}));
  EXPECT_EQ(of(0.1234567 + 0.8765433), ExactTime::one());
}

// Without a simple form the double's exact value: pi is 884279719003555 / 2^48.
TEST(ExactTime, IrrationalsAreTheirDouble) {
  EXPECT_EQ(of(std::numbers::pi), (ExactTime{884279719003555, 281474976710656}));
  for (const double d : {std::numbers::pi, std::numbers::e, std::sqrt(2.0), 1e-3 * std::numbers::pi}) {
    const auto t = of(d);
    EXPECT_EQ(static_cast<double>(t.num) / static_cast<double>(t.den), d);
  }
}

TEST(ExactTime, WhatDoesNotFitIsNullopt) {
  EXPECT_FALSE(exact_time_of(-1.0));
  EXPECT_FALSE(exact_time_of(std::nan("")));
  EXPECT_FALSE(exact_time_of(INFINITY));
  EXPECT_FALSE(exact_time_of(1e30));
  EXPECT_FALSE(exact_time_of(5e-324));
}

TEST(ExactTime, TextIsDecimalWhenItEnds) {
  EXPECT_EQ(pgcd::checker::to_text(ExactTime{1, 3}), "1/3");
  EXPECT_EQ(pgcd::checker::to_text(ExactTime{3, 4}), "0.75");
  EXPECT_EQ(pgcd::checker::to_text(ExactTime{5, 1}), "5");
}

}  // namespace
