// The solver's test corpus and a plain double evaluator of formulas, shared by the verdict
// test and the sampling cross-check.
#include "corpus.h"

#include <cmath>

namespace pgcd::solver::corpus {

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

namespace {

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

// Tip of the fact sheet's arm: joints a, b in [-13pi/18, 13pi/18], links 0.22 and 0.10, mount 0.23.
std::pair<TermId, TermId> reach_arm_tip(Context& c) {
  const TermId a = c.var("a", {-13 * kPi / 18, 13 * kPi / 18});
  const TermId b = c.var("b", {-13 * kPi / 18, 13 * kPi / 18});
  const TermId ab = c.add(a, b);
  const TermId px = c.add(c.mul(c.constant(0.22), c.sin(b)), c.mul(c.constant(0.10), c.sin(ab)));
  const TermId py = c.add(c.constant(0.23),
                          c.add(c.mul(c.constant(0.22), c.cos(b)), c.mul(c.constant(0.10), c.cos(ab))));
  return {px, py};
}

// The point (x0, y0) rotated by th.
std::pair<TermId, TermId> rotated(Context& c, double x0, double y0, TermId th) {
  const TermId cx = c.constant(x0);
  const TermId cy = c.constant(y0);
  return {c.sub(c.mul(c.cos(th), cx), c.mul(c.sin(th), cy)),
          c.add(c.mul(c.sin(th), cx), c.mul(c.cos(th), cy))};
}

}  // namespace

std::vector<Case> solver_corpus() {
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
  // The arm of the fact sheet's examples: joints a, b in [-13pi/18, 13pi/18], links 0.22 and 0.10 on a
  // mount at height 0.23. Its reach is exactly 0.23 + 0.22 + 0.10 at a = b = 0 (the real sum of the three
  // double constants is 0.55 - 2.8e-17, below the double 0.55), so the distance 0.55 is touched in the
  // limit; the unsat case keeps a margin of 1e-6 that interval bisection can resolve.
  cs.push_back({"13pi/18 arm: tip never farther than 0.55 + 1e-6 from the origin",
                [](Context& c) {
                  auto [px, py] = reach_arm_tip(c);
                  return c.vc(c.truth(), c.le(c.sqrt(c.add(c.pow(px, 2), c.pow(py, 2))),
                                             c.constant(0.55 + 1e-6)));
                },
                Verdict::Unsat});
  cs.push_back({"13pi/18 arm: tip at distance exactly 0.5 (equality, sat within eps)",
                [](Context& c) {
                  auto [px, py] = reach_arm_tip(c);
                  return c.eq(c.add(c.pow(px, 2), c.pow(py, 2)), c.constant(0.25));
                },
                Verdict::Sat});
  cs.push_back({"13pi/18 arm: the vc 'tip never at distance 0.5' is refuted",
                [](Context& c) {
                  auto [px, py] = reach_arm_tip(c);
                  return c.vc(c.truth(), c.ne(c.sqrt(c.add(c.pow(px, 2), c.pow(py, 2))), c.constant(0.5)));
                },
                Verdict::Sat});
  cs.push_back({"point (0.3, 0.1) rotated by [0, pi/6] stays in [0.2, 0.31] x [0.09, 0.25]",
                [](Context& c) {
                  const TermId th = c.var("th", {0, kPi / 6});
                  auto [x, y] = rotated(c, 0.3, 0.1, th);
                  return c.vc(c.truth(), in_box(c, x, y, 0.2, 0.31, 0.09, 0.25));
                },
                Verdict::Unsat});
  cs.push_back({"point (0.3, 0.1) rotated by [0, pi/6] leaves y <= 0.23",
                [](Context& c) {
                  const TermId th = c.var("th", {0, kPi / 6});
                  auto [x, y] = rotated(c, 0.3, 0.1, th);
                  return c.vc(c.truth(), in_box(c, x, y, 0.2, 0.31, 0.09, 0.23));
                },
                Verdict::Sat});
  cs.push_back({"touching in one variable: x <= 1 and x >= 1",
                [](Context& c) {
                  const TermId x = c.var("x", {-5, 5});
                  return c.conj(c.le(x, c.constant(1)), c.ge(x, c.constant(1)));
                },
                Verdict::Sat});
  cs.push_back({"strict both ways: x < 1 and x > 1",
                [](Context& c) {
                  const TermId x = c.var("x", {-5, 5});
                  return c.conj(c.lt(x, c.constant(1)), c.gt(x, c.constant(1)));
                },
                Verdict::Unsat});
  cs.push_back({"unit circle meets y = sin(3x) with x > 0.2 (two equalities)",
                [](Context& c) {
                  const TermId x = c.var("x", {-2, 2});
                  const TermId y = c.var("y", {-2, 2});
                  return c.conj({c.eq(c.add(c.pow(x, 2), c.pow(y, 2)), c.constant(1)),
                                 c.eq(y, c.sin(c.mul(c.constant(3), x))), c.gt(x, c.constant(0.2))});
                },
                Verdict::Sat});
  cs.push_back({"unit circle misses y = 0.5 sin(x) + 1.2",
                [](Context& c) {
                  const TermId x = c.var("x", {-2, 2});
                  const TermId y = c.var("y", {-2, 2});
                  return c.conj(c.eq(c.add(c.pow(x, 2), c.pow(y, 2)), c.constant(1)),
                                c.eq(y, c.add(c.mul(c.constant(0.5), c.sin(x)), c.constant(1.2))));
                },
                Verdict::Unsat});
  cs.push_back({"atan2 wedge: theta in [0.3, 0.5], r in [1, 2] keeps y <= 0.5464 x, x > 0.85",
                [](Context& c) {
                  const TermId x = c.var("x", {-3, 3});
                  const TermId y = c.var("y", {-3, 3});
                  const TermId th = c.atan2(y, x);
                  const TermId r2 = c.add(c.pow(x, 2), c.pow(y, 2));
                  const FormulaId hyp = c.conj({c.ge(th, c.constant(0.3)), c.le(th, c.constant(0.5)),
                                                c.ge(r2, c.constant(1)), c.le(r2, c.constant(4))});
                  return c.vc(hyp, c.conj(c.le(y, c.mul(x, c.constant(0.5464))),
                                          c.gt(x, c.constant(0.85))));
                },
                Verdict::Unsat});
  cs.push_back({"cos(x) = cos(y) with x != y on [0, 3] x [-3, 0]: y = -x",
                [](Context& c) {
                  const TermId x = c.var("x", {0.5, 3});
                  const TermId y = c.var("y", {-3, -0.5});
                  return c.conj(c.eq(c.cos(x), c.cos(y)), c.ne(x, y));
                },
                Verdict::Sat});
  return cs;
}


namespace {

double eval_term(const Context& c, TermId t, const std::vector<double>& p, std::vector<double>& memo,
                 std::vector<char>& done) {
  const auto i = static_cast<std::size_t>(t);
  if (done[i]) return memo[i];
  const TermNode& n = c.term(t);
  const double a = n.a >= 0 ? eval_term(c, n.a, p, memo, done) : 0.0;
  const double b = n.b >= 0 ? eval_term(c, n.b, p, memo, done) : 0.0;
  const double nan = std::nan("");
  double r = 0;
  switch (n.op) {
    case Op::Const: r = n.value; break;
    case Op::Var: r = p[static_cast<std::size_t>(n.n)]; break;
    case Op::Neg: r = -a; break;
    case Op::Add: r = a + b; break;
    case Op::Sub: r = a - b; break;
    case Op::Mul: r = a * b; break;
    case Op::Div: r = b == 0 ? nan : a / b; break;
    case Op::Pow: r = (n.n < 0 && a == 0) ? nan : std::pow(a, n.n); break;
    case Op::Sqrt: r = a < 0 ? nan : std::sqrt(a); break;
    case Op::Sin: r = std::sin(a); break;
    case Op::Cos: r = std::cos(a); break;
    case Op::Tan: r = std::tan(a); break;
    case Op::Atan2: r = (a == 0 && b == 0) ? nan : std::atan2(a, b); break;
    case Op::Abs: r = std::fabs(a); break;
    case Op::Min: r = std::fmin(a, b); break;
    case Op::Max: r = std::fmax(a, b); break;
  }
  memo[i] = r;
  done[i] = 1;
  return r;
}

bool holds(const Context& c, FormulaId f, const std::vector<double>& p, double tol,
           std::vector<double>& memo, std::vector<char>& done) {
  const FormulaNode& n = c.formula(f);
  switch (n.kind) {
    case FKind::True: return true;
    case FKind::False: return false;
    case FKind::Atom: {
      const double t = eval_term(c, n.term, p, memo, done);
      if (!std::isfinite(t)) return false;  // undefined (NaN) or overflow: not a counterexample
      switch (n.rel) {
        case Rel::Lt:
        case Rel::Le: return t <= -tol;
        case Rel::Eq: return std::fabs(t) <= tol;
        case Rel::Ne: return std::fabs(t) > tol;
      }
      return false;
    }
    case FKind::And:
      for (FormulaId k : n.children) {
        if (!holds(c, k, p, tol, memo, done)) return false;
      }
      return true;
    case FKind::Or:
      for (FormulaId k : n.children) {
        if (holds(c, k, p, tol, memo, done)) return true;
      }
      return false;
  }
  return false;
}

}  // namespace

bool satisfied_in_doubles(const Context& c, FormulaId f, const std::vector<double>& point, double tol) {
  std::vector<double> memo(c.term_count());
  std::vector<char> done(c.term_count(), 0);
  return holds(c, f, point, tol, memo, done);
}

}  // namespace pgcd::solver::corpus
