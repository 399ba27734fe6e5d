// The tracked-value arithmetic of SEMANTICS §3 "Data".
#include "value.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pgcd/frontend/parser.h"

namespace pgcd::checker {
namespace {

// Parses `x = EXPR;` and evaluates EXPR with the slots {a: 3, b: Unknown}.
Value eval_text(const std::string& expr) {
  frontend::Diagnostics diags;
  auto p = frontend::parse_program_text("x = " + expr + ";", "value_test.pgcd", diags);
  EXPECT_TRUE(p) << expr;
  if (!p) return {};
  const Value slots[] = {Value::number(3), Value::unknown()};
  auto slot_of = [](const std::string& n) { return n == "a" ? 0 : n == "b" ? 1 : -1; };
  return eval(compile_expr(*p->body[0]->value, slot_of), slots);
}

TEST(Value, IeeeArithmeticOnTrackedNumbers) {
  EXPECT_EQ(eval_text("a + 1.5"), Value::number(4.5));
  EXPECT_EQ(eval_text("a / 2"), Value::number(1.5));
  EXPECT_EQ(eval_text("2 ** 10"), Value::number(1024));
  EXPECT_EQ(eval_text("0.1 + 0.2"), Value::number(0.1 + 0.2));  // not 0.3
  EXPECT_EQ(eval_text("1 / 0"), Value::number(INFINITY));
}

TEST(Value, ModuloIsFlooredLikeTheOriginalTool) {
  EXPECT_EQ(eval_text("-1 % 3"), Value::number(2));
  EXPECT_EQ(eval_text("7 % 3"), Value::number(1));
}

TEST(Value, UnknownPropagatesExceptWhereTheResultIsDecided) {
  EXPECT_TRUE(eval_text("b + 1").is_unknown());
  EXPECT_TRUE(eval_text("C_x > 0.1").is_unknown());  // untracked physical variable
  EXPECT_EQ(eval_text("false && b > 1"), Value::from_bool(false));
  EXPECT_EQ(eval_text("b > 1 || true"), Value::from_bool(true));
  EXPECT_TRUE(eval_text("b > 1 && true").is_unknown());
  EXPECT_TRUE(eval_text("foo(1)").is_unknown());  // uninterpreted call
}

// A boolean that meets a number is 1 or 0, as in the original's Python; before, `b == 1`
// with b true was unknown, a free choice whose else branch could deadlock.
TEST(Value, BooleansMeetNumbersAsOneAndZero) {
  EXPECT_EQ(eval_text("true == 1"), Value::from_bool(true));
  EXPECT_EQ(eval_text("false == 0"), Value::from_bool(true));
  EXPECT_EQ(eval_text("true != 1"), Value::from_bool(false));
  EXPECT_EQ(eval_text("(a > 1) == 1"), Value::from_bool(true));
  EXPECT_EQ(eval_text("true + 1"), Value::number(2));
  EXPECT_EQ(eval_text("true + true"), Value::number(2));
  EXPECT_EQ(eval_text("false * a"), Value::number(0));
  EXPECT_EQ(eval_text("-true"), Value::number(-1));
  EXPECT_EQ(eval_text("true < 2"), Value::from_bool(true));
  EXPECT_EQ(eval_text("abs(true)"), Value::number(1));
  EXPECT_EQ(eval_text("Pnt(true, 0, a)"), Value::point({1.0, 0.0, 3.0}));
  EXPECT_EQ(eval_text("true == false"), Value::from_bool(false));
  // Logic stays three-valued on truth values: a boolean is not turned into a number there.
  EXPECT_EQ(eval_text("true && a"), Value::from_bool(true));
  EXPECT_EQ(eval_text("!false"), Value::from_bool(true));
  EXPECT_TRUE(eval_text("true == b").is_unknown());
}

TEST(Value, NumbersAsConditions) {
  EXPECT_EQ(truth_of(Value::number(0)), Truth::False);
  EXPECT_EQ(truth_of(Value::number(-2)), Truth::True);
  EXPECT_EQ(truth_of(Value::unknown()), Truth::Unknown);
  EXPECT_EQ(truth_of(eval_text("!a")), Truth::False);
}

TEST(Value, PointsKeepTheirKnownCoordinates) {
  const Value p = eval_text("Pnt(a, b, 0)");
  ASSERT_EQ(p.kind, Value::Kind::Point);
  std::vector<std::optional<double>> flat;
  flatten_args(p, flat);
  EXPECT_EQ(flat, (std::vector<std::optional<double>>{3.0, std::nullopt, 0.0}));
  EXPECT_EQ(eval_text("Pnt(1, 2, 3) + Pnt(a, 0, 0)"), Value::point({4.0, 2.0, 3.0}));
  EXPECT_EQ(eval_text("Pnt(1, 2, 3) == Pnt(1, 2, 3)"), Value::from_bool(true));
  EXPECT_EQ(eval_text("sqrt(16) + cos(0)"), Value::number(5));
}

}  // namespace
}  // namespace pgcd::checker
