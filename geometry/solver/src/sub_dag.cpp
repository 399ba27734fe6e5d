#include "sub_dag.h"

#include <algorithm>
#include <unordered_set>

namespace pgcd::solver {

std::int32_t SubDag::local(TermId t) const {
  const auto it = std::lower_bound(terms.begin(), terms.end(), t);
  return it != terms.end() && *it == t ? static_cast<std::int32_t>(it - terms.begin()) : -1;
}

SubDag sub_dag(const Context& ctx, const std::vector<TermId>& roots) {
  SubDag d;
  std::unordered_set<TermId> seen;
  std::vector<TermId> todo;
  for (const TermId r : roots)
    if (r >= 0 && seen.insert(r).second) todo.push_back(r);
  while (!todo.empty()) {
    const TermId t = todo.back();
    todo.pop_back();
    d.terms.push_back(t);
    const TermNode& n = ctx.term(t);
    if (n.op == Op::Const || n.op == Op::Var) continue;
    if (n.a >= 0 && seen.insert(n.a).second) todo.push_back(n.a);
    if (n.b >= 0 && seen.insert(n.b).second) todo.push_back(n.b);
  }
  // Hash-consing creates operands before their users, so ascending ids are a topological order.
  std::sort(d.terms.begin(), d.terms.end());
  d.a.resize(d.terms.size(), -1);
  d.b.resize(d.terms.size(), -1);
  for (std::size_t i = 0; i < d.terms.size(); ++i) {
    const TermNode& n = ctx.term(d.terms[i]);
    if (n.op == Op::Const || n.op == Op::Var) continue;
    if (n.a >= 0) d.a[i] = d.local(n.a);
    if (n.b >= 0) d.b[i] = d.local(n.b);
  }
  return d;
}

void atom_terms(const Context& ctx, FormulaId f, std::vector<TermId>& out) {
  std::vector<FormulaId> todo{f};
  while (!todo.empty()) {
    const FormulaId g = todo.back();
    todo.pop_back();
    const FormulaNode& n = ctx.formula(g);
    if (n.kind == FKind::Atom) out.push_back(n.term);
    todo.insert(todo.end(), n.children.begin(), n.children.end());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

SubDag sub_dag_of_formula(const Context& ctx, FormulaId f) {
  std::vector<TermId> roots;
  atom_terms(ctx, f, roots);
  return sub_dag(ctx, roots);
}

}  // namespace pgcd::solver
