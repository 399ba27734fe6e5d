#include "broad_phase.h"

#include <algorithm>

namespace pgcd::geometry {
namespace {

// The shape term for term (terms are interned: the same ids are the same shape).
void append_key(const SymShape& s, std::string& out) {
  const auto add = [&](long v) {
    out += std::to_string(v);
    out += ',';
  };
  add(static_cast<long>(s.kind));
  for (const solver::TermId t : s.frame.r) add(t);
  for (const solver::TermId t : s.frame.t) add(t);
  out += 's';
  for (const solver::TermId t : s.scalars) add(t);
  out += 'p';
  for (const SymPoint& p : s.points)
    for (const solver::TermId t : p.c) add(t);
  out += '(';
  for (const SymShape& part : s.parts) append_key(part, out);
  out += ')';
}

}  // namespace

const BroadPhase::Request* BroadPhase::request(solver::Context& ctx, ConeOfInfluence& cone, FormulaVariables& variables,
                                               solver::FormulaId hypothesis, const SymShape& shape,
                                               const std::vector<int>& shape_vars) {
  std::string key = std::to_string(hypothesis) + ":";
  append_key(shape, key);
  const auto [it, fresh] = requests_.try_emplace(std::move(key));
  Request& r = it->second;
  if (!fresh) return &r;
  r.linked = cone.formula(ctx, hypothesis, shape_vars);
  r.variables = variables(r.linked);
  r.variables.insert(r.variables.end(), shape_vars.begin(), shape_vars.end());
  std::sort(r.variables.begin(), r.variables.end());
  r.variables.erase(std::unique(r.variables.begin(), r.variables.end()), r.variables.end());
  return &r;
}

std::optional<Bounds3> BroadPhase::bounds(const solver::Context& ctx, const Request& request, const SymShape& shape,
                                          const EnclosureOptions& options, const solver::Options& contract_options) const {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = cache_.find(&request); it != cache_.end()) return it->second;
  }
  // Computed outside the lock: two threads may compute the same bounds once each (the same value).
  std::optional<Bounds3> b;
  solver::Box box = domain_of_variables(ctx, request.variables);
  if (solver::contract(ctx, request.linked, box, contract_options)) {
    std::string ignored;
    b = outer_bounds(ctx, shape, box, options, &ignored);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  return cache_.emplace(&request, b).first->second;
}

bool apart(const Bounds3& a, const Bounds3& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (a[1][i] < b[0][i] || b[1][i] < a[0][i]) return true;
  }
  return false;
}

}  // namespace pgcd::geometry
