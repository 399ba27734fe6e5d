#include "substitution.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace pgcd::geometry {

using solver::FKind;
using solver::Op;
using solver::Rel;
using solver::TermId;

namespace {

class Substituter {
 public:
  Substituter(solver::Context& ctx, const std::map<int, TermId>& map) : ctx_(ctx), map_(map) {}

  TermId term(TermId t) {
    if (const auto it = memo_.find(t); it != memo_.end()) return it->second;
    const solver::TermNode n = ctx_.term(t);  // a copy: rebuilding may grow the term table
    TermId out = t;
    switch (n.op) {
      case Op::Const: break;
      case Op::Var:
        if (const auto it = map_.find(n.n); it != map_.end()) out = it->second;
        break;
      case Op::Neg: out = ctx_.neg(term(n.a)); break;
      case Op::Add: out = ctx_.add(term(n.a), term(n.b)); break;
      case Op::Sub: out = ctx_.sub(term(n.a), term(n.b)); break;
      case Op::Mul: out = ctx_.mul(term(n.a), term(n.b)); break;
      case Op::Div: out = ctx_.div(term(n.a), term(n.b)); break;
      case Op::Pow: out = ctx_.pow(term(n.a), n.n); break;
      case Op::Sqrt: out = ctx_.sqrt(term(n.a)); break;
      case Op::Sin: out = ctx_.sin(term(n.a)); break;
      case Op::Cos: out = ctx_.cos(term(n.a)); break;
      case Op::Tan: out = ctx_.tan(term(n.a)); break;
      case Op::Atan2: out = ctx_.atan2(term(n.a), term(n.b)); break;
      case Op::Abs: out = ctx_.abs(term(n.a)); break;
      case Op::Min: out = ctx_.min(term(n.a), term(n.b)); break;
      case Op::Max: out = ctx_.max(term(n.a), term(n.b)); break;
    }
    memo_[t] = out;
    return out;
  }

  solver::FormulaId formula(solver::FormulaId f) {
    const solver::FormulaNode n = ctx_.formula(f);
    switch (n.kind) {
      case FKind::True:
      case FKind::False: return f;
      case FKind::Atom: {
        const TermId t = term(n.term);
        if (t == n.term) return f;
        const TermId zero = ctx_.constant(0.0);
        switch (n.rel) {
          case Rel::Lt: return ctx_.lt(t, zero);
          case Rel::Le: return ctx_.le(t, zero);
          case Rel::Eq: return ctx_.eq(t, zero);
          case Rel::Ne: return ctx_.ne(t, zero);
        }
        return f;
      }
      case FKind::And:
      case FKind::Or: {
        std::vector<solver::FormulaId> children;
        for (const solver::FormulaId c : n.children) children.push_back(formula(c));
        return n.kind == FKind::And ? ctx_.conj(std::move(children)) : ctx_.disj(std::move(children));
      }
    }
    return f;
  }

 private:
  solver::Context& ctx_;
  const std::map<int, TermId>& map_;
  std::unordered_map<TermId, TermId> memo_;
};

// `seen`: a set, not a flag per term of the context (which holds the whole model).
void term_variables(const solver::Context& ctx, TermId t, std::unordered_set<TermId>& seen, std::vector<int>& out) {
  if (!seen.insert(t).second) return;
  const solver::TermNode& n = ctx.term(t);
  if (n.op == Op::Var) {
    out.push_back(n.n);
    return;
  }
  if (n.a >= 0) term_variables(ctx, n.a, seen, out);
  if (n.b >= 0) term_variables(ctx, n.b, seen, out);
}

void collect(const solver::Context& ctx, solver::FormulaId f, std::unordered_set<TermId>& seen, std::vector<int>& out) {
  const solver::FormulaNode& n = ctx.formula(f);
  if (n.kind == FKind::Atom) term_variables(ctx, n.term, seen, out);
  for (const solver::FormulaId c : n.children) collect(ctx, c, seen, out);
}

}  // namespace

solver::FormulaId substitute(solver::Context& ctx, solver::FormulaId f, const std::map<int, TermId>& map) {
  if (map.empty()) return f;
  Substituter s(ctx, map);
  return s.formula(f);
}

TermId substitute_term(solver::Context& ctx, TermId t, const std::map<int, TermId>& map) {
  if (map.empty()) return t;
  Substituter s(ctx, map);
  return s.term(t);
}

void formula_variables(const solver::Context& ctx, solver::FormulaId f, std::vector<int>& out) {
  std::unordered_set<TermId> seen;
  collect(ctx, f, seen, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void term_variables(const solver::Context& ctx, TermId t, std::vector<int>& out) {
  std::unordered_set<TermId> seen;
  term_variables(ctx, t, seen, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::vector<solver::Interval> domain_of_variables(const solver::Context& ctx, const std::vector<int>& vars) {
  std::vector<solver::Interval> box = ctx.domain();
  std::vector<char> keep(box.size(), 0);
  for (const int v : vars) keep[static_cast<std::size_t>(v)] = 1;
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (keep[i]) continue;
    const double m = box[i].contains(0.0) ? 0.0 : box[i].mid();
    box[i] = solver::Interval::point(m);
  }
  return box;
}

}  // namespace pgcd::geometry
