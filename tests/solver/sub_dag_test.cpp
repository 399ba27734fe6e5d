// The sub-DAG a formula reads (solver/src/sub_dag.h): what every per-box evaluation, contraction and
// local search of the solver now walks instead of the whole context (whose size grows with the model).
#include <gtest/gtest.h>

#include "pgcd/solver/solver.h"
#include "sub_dag.h"

namespace pgcd::solver {
namespace {

TEST(SubDag, HoldsExactlyTheTermsTheFormulaReadsInTopologicalOrder) {
  Context ctx;
  const TermId x = ctx.var("x", {-1, 1});
  const TermId y = ctx.var("y", {-1, 1});
  const TermId unrelated = ctx.sqrt(ctx.sub(ctx.var("z", {-1, 1}), ctx.constant(5)));  // undefined everywhere
  const FormulaId f = ctx.le(ctx.add(ctx.mul(x, x), ctx.sin(y)), ctx.constant(0.5));
  const SubDag d = sub_dag_of_formula(ctx, f);
  EXPECT_GE(d.local(x), 0);
  EXPECT_GE(d.local(y), 0);
  EXPECT_EQ(d.local(unrelated), -1);
  for (std::size_t i = 0; i < d.terms.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(d.terms[i - 1], d.terms[i]);
    }
    if (d.a[i] >= 0) {
      EXPECT_LT(static_cast<std::size_t>(d.a[i]), i);
    }
    if (d.b[i] >= 0) {
      EXPECT_LT(static_cast<std::size_t>(d.b[i]), i);
    }
    const TermNode& n = ctx.term(d.terms[i]);
    if (n.a >= 0 && n.op != Op::Var && n.op != Op::Const) {
      EXPECT_EQ(d.a[i], d.local(n.a));
    }
  }
  // The solver's answers read only those terms: an undefined term elsewhere in the context changes none.
  Box box = ctx.domain();
  EXPECT_EQ(evaluate(ctx, f, box, 0.0), Truth::Unknown);
  box[0] = Interval::point(0);
  box[1] = Interval::point(0);
  EXPECT_EQ(evaluate(ctx, f, box, 0.0), Truth::True);
  EXPECT_TRUE(check_witness(ctx, f, {0.0, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(check_witness(ctx, f, {1.0, 1.0, 0.0}, 0.0));
  const Result r = solve(ctx, f, ctx.domain(), Options{});
  EXPECT_EQ(r.verdict, Verdict::Sat);
  const Result none = solve(ctx, ctx.conj(f, ctx.ge(ctx.mul(x, x), ctx.constant(2))), ctx.domain(), Options{});
  EXPECT_EQ(none.verdict, Verdict::Unsat);
}

}  // namespace
}  // namespace pgcd::solver
