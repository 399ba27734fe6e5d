// A fast double-precision evaluator of solver formulas for the sampling soundness test: the
// sub-DAG of the terms a few formulas read, in topological (creation) order, with the slots of the terms
// that read the footprint point separated from those that read only the state, so a state is evaluated
// once and every point of it costs only the point-dependent terms.
//
// Semantics (formula.h): sqrt of a negative number, division by zero and atan2(0, 0) are NaN, and an atom
// whose term is NaN is false. Atoms are compared against zero with tolerances (Tolerance) so the test can
// accept equalities within eps and treat rounding at a boundary leniently where it must.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "pgcd/solver/formula.h"

namespace pgcd::geometry::testing {

// An atom t ~ 0 holds when: Eq |t| <= eq; Ne |t| > ne; Le t <= le; Lt t < le. NaN: false.
struct Tolerance {
  double eq = 0;
  double ne = 0;
  double le = 0;
};

class FastEvaluator {
 public:
  // `roots` are the formulas to evaluate; `point_vars` the variable indices of the footprint point (may
  // be empty: every term is then a state term).
  FastEvaluator(const solver::Context& ctx, const std::vector<solver::FormulaId>& roots,
                const std::vector<int>& point_vars) {
    std::unordered_map<solver::TermId, int> slot_of;
    std::vector<solver::TermId> terms;
    std::vector<solver::TermId> stack;
    auto visit_term = [&](solver::TermId root) {
      stack.push_back(root);
      while (!stack.empty()) {
        const solver::TermId t = stack.back();
        stack.pop_back();
        if (t < 0 || slot_of.count(t)) continue;
        slot_of.emplace(t, -1);
        terms.push_back(t);
        const solver::TermNode& n = ctx.term(t);
        if (n.op == solver::Op::Const || n.op == solver::Op::Var) continue;
        stack.push_back(n.a);
        if (n.b >= 0) stack.push_back(n.b);
      }
    };
    std::unordered_map<solver::FormulaId, int> fslot;
    // Formulas: a local copy of the DAG (children before parents).
    std::vector<std::pair<solver::FormulaId, bool>> fstack;
    for (const solver::FormulaId r : roots) {
      fstack.push_back({r, false});
      while (!fstack.empty()) {
        auto [f, expanded] = fstack.back();
        fstack.pop_back();
        if (fslot.count(f) && fslot.at(f) >= 0) continue;
        const solver::FormulaNode& node = ctx.formula(f);
        if (!expanded) {
          if (fslot.count(f)) continue;  // being expanded
          fslot.emplace(f, -1);
          fstack.push_back({f, true});
          for (const solver::FormulaId c : node.children) fstack.push_back({c, false});
          if (node.kind == solver::FKind::Atom) visit_term(node.term);
          continue;
        }
        LocalFormula lf;
        lf.kind = node.kind;
        lf.rel = node.rel;
        lf.term = node.term;  // remapped below
        lf.first = static_cast<int>(children_.size());
        for (const solver::FormulaId c : node.children) children_.push_back(c);  // remapped below
        lf.count = static_cast<int>(node.children.size());
        fslot[f] = static_cast<int>(formulas_.size());
        formulas_.push_back(lf);
      }
    }
    std::sort(terms.begin(), terms.end());  // operands are created before the terms that use them
    values_.assign(terms.size(), 0.0);
    std::vector<char> dep(terms.size(), 0);
    for (std::size_t i = 0; i < terms.size(); ++i) slot_of[terms[i]] = static_cast<int>(i);
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const solver::TermNode& n = ctx.term(terms[i]);
      Instr in;
      in.op = n.op;
      in.out = static_cast<int>(i);
      in.n = n.n;
      in.value = n.value;
      bool d = false;
      if (n.op == solver::Op::Var) {
        d = std::find(point_vars.begin(), point_vars.end(), n.n) != point_vars.end();
        variables_.push_back(n.n);
      } else if (n.op != solver::Op::Const) {
        in.a = slot_of.at(n.a);
        d = dep[static_cast<std::size_t>(in.a)] != 0;
        if (n.b >= 0) {
          in.b = slot_of.at(n.b);
          d = d || dep[static_cast<std::size_t>(in.b)] != 0;
        }
      }
      dep[i] = d ? 1 : 0;
      (d ? point_ : state_).push_back(in);
    }
    std::sort(variables_.begin(), variables_.end());
    for (LocalFormula& lf : formulas_) {
      if (lf.kind == solver::FKind::Atom) lf.term = slot_of.at(lf.term);
    }
    for (int& c : children_) c = fslot.at(c);
    for (const solver::FormulaId r : roots) root_slot_[r] = fslot.at(r);
  }

  // Evaluates the state terms (vars: every variable of the context, by index).
  void set_state(const std::vector<double>& vars) { run(state_, vars); }
  // Evaluates the point terms (after set_state; vars holds the point's coordinates).
  void set_point(const std::vector<double>& vars) { run(point_, vars); }

  [[nodiscard]] bool holds(solver::FormulaId root, const Tolerance& tol) const {
    return holds_local(root_slot_.at(root), tol);
  }
  // The variable indices the formulas read (sorted).
  [[nodiscard]] const std::vector<int>& variables() const { return variables_; }
  [[nodiscard]] std::size_t state_terms() const { return state_.size(); }
  [[nodiscard]] std::size_t point_terms() const { return point_.size(); }

 private:
  struct Instr {
    solver::Op op = solver::Op::Const;
    int a = -1, b = -1, n = 0, out = 0;
    double value = 0;
  };
  struct LocalFormula {
    solver::FKind kind = solver::FKind::True;
    solver::Rel rel = solver::Rel::Le;
    int term = -1;
    int first = 0, count = 0;
  };

  static double ipow(double x, int n) {
    double r = 1;
    for (int i = 0; i < n; ++i) r *= x;
    return r;
  }

  void run(const std::vector<Instr>& prog, const std::vector<double>& vars) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    double* v = values_.data();
    for (const Instr& in : prog) {
      const double a = in.a >= 0 ? v[in.a] : 0.0;
      const double b = in.b >= 0 ? v[in.b] : 0.0;
      double r = kNaN;
      switch (in.op) {
        case solver::Op::Const: r = in.value; break;
        case solver::Op::Var: r = vars[static_cast<std::size_t>(in.n)]; break;
        case solver::Op::Neg: r = -a; break;
        case solver::Op::Add: r = a + b; break;
        case solver::Op::Sub: r = a - b; break;
        case solver::Op::Mul: r = a * b; break;
        case solver::Op::Div: r = b == 0 ? kNaN : a / b; break;
        case solver::Op::Pow:
          if (std::isnan(a)) r = kNaN;
          else if (in.n >= 0) r = ipow(a, in.n);
          else {
            const double p = ipow(a, -in.n);
            r = p == 0 ? kNaN : 1.0 / p;
          }
          break;
        case solver::Op::Sqrt: r = a < 0 ? kNaN : std::sqrt(a); break;
        case solver::Op::Sin: r = std::sin(a); break;
        case solver::Op::Cos: r = std::cos(a); break;
        case solver::Op::Tan: r = std::tan(a); break;
        case solver::Op::Atan2:
          // atan2(0, x < 0) is pi for the real 0 (-0.0 would give -pi).
          r = (a == 0 && b == 0) ? kNaN : std::atan2(a == 0 ? 0.0 : a, b);
          break;
        case solver::Op::Abs: r = std::fabs(a); break;
        case solver::Op::Min: r = (std::isnan(a) || std::isnan(b)) ? kNaN : std::min(a, b); break;
        case solver::Op::Max: r = (std::isnan(a) || std::isnan(b)) ? kNaN : std::max(a, b); break;
      }
      v[in.out] = r;
    }
  }

  [[nodiscard]] bool holds_local(int f, const Tolerance& tol) const {
    const LocalFormula& lf = formulas_[static_cast<std::size_t>(f)];
    switch (lf.kind) {
      case solver::FKind::True: return true;
      case solver::FKind::False: return false;
      case solver::FKind::Atom: {
        const double t = values_[static_cast<std::size_t>(lf.term)];
        if (std::isnan(t)) return false;
        switch (lf.rel) {
          case solver::Rel::Lt: return t < tol.le;
          case solver::Rel::Le: return t <= tol.le;
          case solver::Rel::Eq: return std::fabs(t) <= tol.eq;
          case solver::Rel::Ne: return std::fabs(t) > tol.ne;
        }
        return false;
      }
      case solver::FKind::And:
        for (int i = 0; i < lf.count; ++i) {
          if (!holds_local(children_[static_cast<std::size_t>(lf.first + i)], tol)) return false;
        }
        return true;
      case solver::FKind::Or:
        for (int i = 0; i < lf.count; ++i) {
          if (holds_local(children_[static_cast<std::size_t>(lf.first + i)], tol)) return true;
        }
        return false;
    }
    return false;
  }

  std::vector<Instr> state_, point_;
  std::vector<double> values_;
  std::vector<int> variables_;
  std::vector<LocalFormula> formulas_;
  std::vector<int> children_;
  std::unordered_map<solver::FormulaId, int> root_slot_;
};

}  // namespace pgcd::geometry::testing
