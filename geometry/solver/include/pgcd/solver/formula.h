// Formula IR of the verification conditions: real terms in a DAG with common-subexpression
// sharing (hash-consing) and constant folding, and formulas in negation normal form over atoms t ~ 0.
//
// Semantics. Variables range over the reals within their domains. sqrt of a negative number, division by
// zero and atan2(0, 0) are undefined; an atom whose term is undefined at a point is false there. ¬ is pushed
// to the atoms when built (¬(a < b) is a >= b), so it is complementation of the comparison.
// Exact equality a = b is an atom; goal equalities are checked within ε (SEMANTICS §5): vc() relaxes the
// goal's equalities to |a - b| <= ε before negating it.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "pgcd/solver/interval.h"

namespace pgcd::solver {

// SEMANTICS §5's equality tolerance by default: the one place the number is written (the VC options
// of geometry start from it, the CLI's --eps overrides it).
inline constexpr double kDefaultEps = 1e-9;

enum class Op : std::uint8_t {
  Const, Var, Neg, Add, Sub, Mul, Div, Pow, Sqrt, Sin, Cos, Tan, Atan2, Abs, Min, Max
};

using TermId = std::int32_t;
using FormulaId = std::int32_t;

struct TermNode {
  Op op = Op::Const;
  TermId a = -1;      // first operand (Atan2: y)
  TermId b = -1;      // second operand (Atan2: x)
  int n = 0;          // Pow exponent; Var index
  double value = 0;   // Const
  friend bool operator==(const TermNode&, const TermNode&) = default;
};

// Atom kinds, all against zero.
enum class Rel : std::uint8_t { Lt, Le, Eq, Ne };

enum class FKind : std::uint8_t { True, False, Atom, And, Or };

struct FormulaNode {
  FKind kind = FKind::True;
  TermId term = -1;  // Atom
  Rel rel = Rel::Le;
  std::vector<FormulaId> children;  // And, Or
};

struct Variable {
  std::string name;
  Interval domain;
};

class Context {
 public:
  // Variables (domains must be bounded for bisection; unbounded ones are accepted but split at 0, ±1...).
  TermId var(const std::string& name, Interval domain);
  TermId constant(double v);

  TermId neg(TermId a);
  TermId add(TermId a, TermId b);
  TermId sub(TermId a, TermId b);
  TermId mul(TermId a, TermId b);
  TermId div(TermId a, TermId b);
  TermId pow(TermId a, int n);
  TermId sqrt(TermId a);
  TermId sin(TermId a);
  TermId cos(TermId a);
  TermId tan(TermId a);
  TermId atan2(TermId y, TermId x);
  TermId abs(TermId a);
  TermId min(TermId a, TermId b);
  TermId max(TermId a, TermId b);

  FormulaId truth();
  FormulaId falsity();
  FormulaId lt(TermId a, TermId b);
  FormulaId le(TermId a, TermId b);
  FormulaId gt(TermId a, TermId b) { return lt(b, a); }
  FormulaId ge(TermId a, TermId b) { return le(b, a); }
  FormulaId eq(TermId a, TermId b);
  FormulaId ne(TermId a, TermId b);
  FormulaId conj(std::vector<FormulaId> fs);
  FormulaId disj(std::vector<FormulaId> fs);
  FormulaId conj(FormulaId a, FormulaId b) { return conj(std::vector<FormulaId>{a, b}); }
  FormulaId disj(FormulaId a, FormulaId b) { return disj(std::vector<FormulaId>{a, b}); }
  FormulaId negate(FormulaId f);
  FormulaId implies(FormulaId a, FormulaId b) { return disj(negate(a), b); }
  // Equalities t = 0 become |t| <= eps and disequalities t != 0 become |t| > eps.
  FormulaId relax_equalities(FormulaId f, double eps);
  // The VC "hyp implies goal" as a satisfiability query: hyp ∧ ¬relax(goal, eps). unsat = proved.
  // The negated goal is simplified under hyp's top-level literals (simplify_under).
  FormulaId vc(FormulaId hyp, FormulaId goal, double eps = kDefaultEps);
  // `f` with every atom that is a top-level conjunct of `facts` replaced by true and every complement of
  // one by false: unit propagation, so `facts ∧ f` is equivalent to `facts ∧ result`. A goal assumed
  // and proved as the same atom is then decided at once (interval contraction alone cannot close the
  // rounding gap between |t| <= eps assumed and |t| > eps refuted).
  FormulaId simplify_under(FormulaId f, FormulaId facts);
  // `f` with every atom loosened by eps: t <= 0 becomes t <= eps, t < 0 becomes t < eps, t = 0 becomes
  // |t| <= eps (t != 0 stays). Satisfiability "within eps" (SEMANTICS §5: the satisfiability of posts
  // and invariants is proved within eps); unsatisfiable means `f` is too.
  FormulaId loosen(FormulaId f, double eps);

  [[nodiscard]] const TermNode& term(TermId t) const { return terms_[static_cast<std::size_t>(t)]; }
  [[nodiscard]] const FormulaNode& formula(FormulaId f) const {
    return formulas_[static_cast<std::size_t>(f)];
  }
  [[nodiscard]] std::size_t term_count() const { return terms_.size(); }
  [[nodiscard]] const std::vector<Variable>& variables() const { return vars_; }
  [[nodiscard]] std::vector<Interval> domain() const;
  [[nodiscard]] std::string show(TermId t) const;
  [[nodiscard]] std::string show_formula(FormulaId f) const;

  // Definedness (SEMANTICS §5, "Undefined terms"). `defined(f)` is the condition under which every term
  // of `f` is defined: sqrt of a non-negative number, division by a nonzero one, a negative power of a
  // nonzero one, atan2 away from (0, 0), tan away from its poles; true when `f` has no partial operation.
  // `lax(f)` reads every atom whose term may be undefined as true there (`f` itself reads it as false),
  // so "lax(hyp) and not defined(hyp and goal)" is unsatisfiable exactly when no state the hypothesis may
  // admit makes a term undefined.
  FormulaId defined(FormulaId f);
  FormulaId defined_term(TermId t);
  FormulaId lax(FormulaId f);

  // Interval value of every term on a box (indexed by TermId), in topological (creation) order.
  void evaluate(const std::vector<Interval>& box, std::vector<Interval>& values) const;

 private:
  struct NodeHash {
    std::size_t operator()(const TermNode& n) const;
  };
  TermId intern(const TermNode& n);
  bool is_const(TermId t, double& v) const;
  TermId fold(TermNode n);
  FormulaId make_atom(TermId t, Rel rel);
  FormulaId push(FormulaNode n);

  std::vector<TermNode> terms_;
  std::unordered_map<TermNode, TermId, NodeHash> index_;
  std::vector<Variable> vars_;
  std::vector<FormulaNode> formulas_;
  FormulaId true_ = -1, false_ = -1;  // one node each: every truth() and falsity() is the same formula
  // defined_term(t) of every term asked so far: the same formula every time (formulas are never removed),
  // so that the VCs that read a term share its definedness condition instead of rebuilding it.
  std::unordered_map<TermId, FormulaId> definedness_;
};

// Evaluate a single operator on interval operands (shared by evaluate() and the contractor).
Interval apply(const TermNode& n, const Interval& a, const Interval& b);

}  // namespace pgcd::solver
