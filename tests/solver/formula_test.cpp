// The formula IR: sharing, constant folding, negation normal form, equality relaxation.
#include <gtest/gtest.h>

#include "pgcd/solver/formula.h"
#include "pgcd/solver/smt2.h"

namespace {

using namespace pgcd::solver;

TEST(FormulaTest, CommonSubexpressionsAreShared) {
  Context c;
  const TermId x = c.var("x", {-1, 1});
  const TermId y = c.var("y", {-1, 1});
  EXPECT_EQ(c.sin(c.add(x, y)), c.sin(c.add(y, x)));  // commutative operands are ordered
  EXPECT_EQ(c.mul(x, c.constant(2)), c.mul(c.constant(2), x));
  const std::size_t n = c.term_count();
  (void)c.pow(c.sub(x, y), 2);
  (void)c.pow(c.sub(x, y), 2);
  EXPECT_EQ(c.term_count(), n + 2);
  EXPECT_NE(c.sub(x, y), c.sub(y, x));
  EXPECT_THROW(c.var("x", {0, 1}), std::invalid_argument);
}

TEST(FormulaTest, ConstantsFoldOnlyWhenExact) {
  Context c;
  const TermId five = c.add(c.constant(2), c.constant(3));
  EXPECT_EQ(c.term(five).op, Op::Const);
  EXPECT_EQ(c.term(five).value, 5.0);
  EXPECT_EQ(c.term(c.add(c.constant(0.1), c.constant(0.2))).op, Op::Add);  // inexact: kept
  EXPECT_EQ(c.term(c.sqrt(c.constant(2))).op, Op::Sqrt);
  EXPECT_EQ(c.term(c.sin(c.constant(1))).op, Op::Sin);
  const TermId x = c.var("x", {0, 1});
  EXPECT_EQ(c.add(x, c.constant(0)), x);
  EXPECT_EQ(c.mul(c.constant(1), x), x);
  EXPECT_EQ(c.neg(c.neg(x)), x);
  EXPECT_EQ(c.formula(c.lt(c.constant(1), c.constant(2))).kind, FKind::True);
  EXPECT_EQ(c.formula(c.eq(c.constant(1), c.constant(2))).kind, FKind::False);
}

TEST(FormulaTest, NegationIsPushedToAtoms) {
  Context c;
  const TermId x = c.var("x", {0, 1});
  const FormulaId f = c.negate(c.conj(c.lt(x, c.constant(0.5)), c.eq(x, c.constant(0.25))));
  const FormulaNode& n = c.formula(f);
  ASSERT_EQ(n.kind, FKind::Or);
  ASSERT_EQ(n.children.size(), 2u);
  EXPECT_EQ(c.formula(n.children[0]).rel, Rel::Le);  // 0.5 - x <= 0
  EXPECT_EQ(c.formula(n.children[1]).rel, Rel::Ne);
  EXPECT_EQ(c.show_formula(f), "((-(x - 0.5)) <= 0 or (x - 0.25) != 0)");
}

TEST(FormulaTest, GoalEqualitiesAreRelaxedToEpsilon) {
  Context c;
  const TermId x = c.var("x", {0, 1});
  const FormulaId g = c.relax_equalities(c.eq(x, c.constant(0.3)), 1e-9);
  EXPECT_EQ(c.show_formula(g), "(abs((x - 0.29999999999999999)) - 1.0000000000000001e-09) <= 0");
}

TEST(FormulaTest, ExactDecimalsAndSmt2Text) {
  EXPECT_EQ(exact_decimal(0.1), "0.1000000000000000055511151231257827021181583404541015625");
  EXPECT_EQ(exact_decimal(0.5), "0.5");
  EXPECT_EQ(exact_decimal(3.0), "3.0");
  EXPECT_EQ(exact_decimal(-1.25), "-1.25");
  EXPECT_EQ(exact_decimal(1e22), "10000000000000000000000.0");
  EXPECT_EQ(exact_decimal(0x1p-1074).size(), 1076u);  // "0." and 1074 digits
  Context c;
  const TermId x = c.var("x", {-1, 2});
  const TermId s = c.sin(x);
  const FormulaId f = c.conj(c.lt(c.mul(s, s), c.constant(0.25)), c.ge(s, c.constant(0)));
  const std::string text = to_smt2(c, f, c.domain());
  EXPECT_NE(text.find("(declare-fun x () Real)"), std::string::npos);
  EXPECT_NE(text.find("(assert (<= (- 1.0) x))"), std::string::npos);
  EXPECT_NE(text.find("(sin t"), std::string::npos);
  EXPECT_EQ(text.find("(sin", text.find("(sin") + 1), std::string::npos);  // shared: written once
  EXPECT_NE(text.find("(check-sat)"), std::string::npos);
}

}  // namespace
