#include "substitution.h"

#include <algorithm>
#include <iterator>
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

const std::vector<int>& FormulaVariables::term(TermId t) {
  if (const auto it = term_memo_.find(t); it != term_memo_.end()) return it->second;
  const solver::TermNode& n = ctx_.term(t);
  std::vector<int> vars;
  if (n.op == Op::Var) {
    vars.push_back(n.n);
  } else {
    // Copies before the second call: it may rehash term_memo_.
    if (n.a >= 0) vars = term(n.a);
    if (n.b >= 0) {
      const std::vector<int>& b = term(n.b);
      std::vector<int> merged;
      merged.reserve(vars.size() + b.size());
      std::set_union(vars.begin(), vars.end(), b.begin(), b.end(), std::back_inserter(merged));
      vars = std::move(merged);
    }
  }
  return term_memo_.emplace(t, std::move(vars)).first->second;
}

const std::vector<int>& FormulaVariables::operator()(solver::FormulaId f) {
  if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
  const solver::FormulaNode& n = ctx_.formula(f);
  std::vector<int> vars;
  if (n.kind == FKind::Atom) vars = term(n.term);
  // A conjunction of many conjuncts (conj() flattens the hypothesis into every VC's query): all of
  // their variables, then sorted once.
  for (const solver::FormulaId c : n.children) {
    const std::vector<int>& more = (*this)(c);  // may rehash memo_: copied before the next call
    vars.insert(vars.end(), more.begin(), more.end());
  }
  if (!n.children.empty()) {
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
  }
  return memo_.emplace(f, std::move(vars)).first->second;
}

const ConeOfInfluence::Split& ConeOfInfluence::split(solver::FormulaId f) {
  if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
  Split sp;
  for (std::vector<solver::FormulaId> todo{f}; !todo.empty();) {
    const solver::FormulaId g = todo.back();
    todo.pop_back();
    const solver::FormulaNode& n = ctx_.formula(g);
    if (n.kind == FKind::And) todo.insert(todo.end(), n.children.begin(), n.children.end());
    else if (n.kind != FKind::True) sp.conjuncts.push_back(g);
  }
  // Union-find over the conjuncts: two are in one component when a chain of shared variables links them.
  std::vector<int> parent(sp.conjuncts.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  const auto root = [&](int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  std::unordered_map<int, int> first_with;  // variable -> a conjunct that reads it
  for (std::size_t i = 0; i < sp.conjuncts.size(); ++i) {
    for (const int v : variables_(sp.conjuncts[i])) {
      const auto [it, fresh] = first_with.emplace(v, static_cast<int>(i));
      if (!fresh) parent[static_cast<std::size_t>(root(static_cast<int>(i)))] = root(it->second);
    }
  }
  sp.component.resize(sp.conjuncts.size());
  for (std::size_t i = 0; i < sp.conjuncts.size(); ++i) sp.component[i] = root(static_cast<int>(i));
  for (const auto& [v, i] : first_with) sp.component_of.emplace(v, sp.component[static_cast<std::size_t>(i)]);
  for (std::size_t i = 0; i < sp.conjuncts.size(); ++i) {
    if (variables_(sp.conjuncts[i]).empty()) sp.always.push_back(static_cast<int>(i));
    else sp.members[sp.component[i]].push_back(static_cast<int>(i));
  }
  return memo_.emplace(f, std::move(sp)).first->second;
}

std::vector<solver::FormulaId> ConeOfInfluence::conjuncts(solver::FormulaId f, const std::vector<int>& seed) {
  const Split& sp = split(f);
  std::vector<int> wanted;
  for (const int v : seed) {
    if (const auto it = sp.component_of.find(v); it != sp.component_of.end()) wanted.push_back(it->second);
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  // The conjuncts of the wanted components, and those without variables (false: the formula is then
  // unsatisfiable), which always stay; in the order of f. Only these are visited: a combination's
  // hypothesis has every process's conjuncts, and a pair's VC reads two processes' components.
  std::vector<int> picked = sp.always;
  for (const int c : wanted) {
    const auto it = sp.members.find(c);
    if (it != sp.members.end()) picked.insert(picked.end(), it->second.begin(), it->second.end());
  }
  std::sort(picked.begin(), picked.end());
  std::vector<solver::FormulaId> out;
  out.reserve(picked.size());
  for (const int i : picked) out.push_back(sp.conjuncts[static_cast<std::size_t>(i)]);
  return out;
}

solver::FormulaId ConeOfInfluence::formula(solver::Context& ctx, solver::FormulaId f, const std::vector<int>& seed) {
  std::vector<solver::FormulaId> out = conjuncts(f, seed);
  if (out.empty()) return ctx.truth();
  if (out.size() == split(f).conjuncts.size()) return f;  // every conjunct is linked
  return ctx.conj(std::move(out));
}

std::vector<std::vector<solver::FormulaId>> ConeOfInfluence::components(solver::FormulaId f) {
  const Split& sp = split(f);
  std::vector<std::vector<solver::FormulaId>> out;
  for (const int i : sp.always) out.push_back({sp.conjuncts[static_cast<std::size_t>(i)]});
  for (const auto& [c, members] : sp.members) {
    std::vector<solver::FormulaId> group;
    for (const int i : members) group.push_back(sp.conjuncts[static_cast<std::size_t>(i)]);
    std::sort(group.begin(), group.end());
    out.push_back(std::move(group));
  }
  std::sort(out.begin(), out.end());  // a stable order
  return out;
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
