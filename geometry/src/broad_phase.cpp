#include "broad_phase.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <unordered_map>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/vc_discharge.h"
#include "analysis.h"
#include "pgcd/solver/solver.h"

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

// One member's bounds to compute: its shape under the conjuncts of the hypothesis linked to it. The same
// (linked conjuncts, shape) in several groups (a parked process in many combinations) is one request.
struct Request {
  solver::FormulaId linked = -1;
  std::vector<int> variables;  // what the linked conjuncts and the shape read
  const SymShape* shape = nullptr;
  std::optional<Bounds3> bounds;
};

}  // namespace

bool apart(const Bounds3& a, const Bounds3& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (a[1][i] < b[0][i] || b[1][i] < a[0][i]) return true;
  }
  return false;
}

std::vector<std::pair<std::size_t, std::size_t>> meeting_pairs(const FootprintGroup& group,
                                                               const std::vector<std::optional<Bounds3>>& bounds) {
  const std::size_t m = group.members.size();
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::vector<std::size_t> bounded, unbounded;
  for (std::size_t i = 0; i < m; ++i) (bounds[i] ? bounded : unbounded).push_back(i);
  const auto add = [&](std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    if (group.pairs(i, j)) out.emplace_back(i, j);
  };
  // A member without bounds meets every other.
  for (const std::size_t i : unbounded)
    for (std::size_t j = 0; j < m; ++j)
      if (j != i && (bounds[j] || j > i)) add(i, j);
  // The sweep axis: where the centres spread most (the fewest overlaps along it, as a rule).
  std::size_t axis = 0;
  double best = -1;
  for (std::size_t a = 0; a < 3; ++a) {
    double lo = 0, hi = 0;
    bool first = true;
    for (const std::size_t i : bounded) {
      const double c = 0.5 * ((*bounds[i])[0][a] + (*bounds[i])[1][a]);
      lo = first ? c : std::min(lo, c);
      hi = first ? c : std::max(hi, c);
      first = false;
    }
    if (!first && hi - lo > best) {
      best = hi - lo;
      axis = a;
    }
  }
  std::sort(bounded.begin(), bounded.end(), [&](std::size_t x, std::size_t y) {
    return (*bounds[x])[0][axis] < (*bounds[y])[0][axis] || ((*bounds[x])[0][axis] == (*bounds[y])[0][axis] && x < y);
  });
  for (std::size_t p = 0; p < bounded.size(); ++p) {
    const Bounds3& a = *bounds[bounded[p]];
    // Sorted by the low end: the first box starting strictly beyond a's high end, and every one after
    // it, is apart from a along the axis.
    for (std::size_t q = p + 1; q < bounded.size() && !((*bounds[bounded[q]])[0][axis] > a[1][axis]); ++q) {
      if (!apart(a, *bounds[bounded[q]])) add(bounded[p], bounded[q]);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<GroupResult> separate_groups(VcSet& set, const DischargeOptions& options) {
  Analysis analysis(*set.ctx);
  return separate_groups(set, options, analysis);
}

std::vector<GroupResult> separate_groups(VcSet& set, const DischargeOptions& options, Analysis& analysis) {
  solver::Context& ctx = *set.ctx;
  std::vector<GroupResult> results(set.groups.size());
  // The requests, built single-threaded (the cone of influence builds formulas).
  FormulaVariables& variables = analysis.variables;
  ConeOfInfluence& cone = analysis.cone;
  std::vector<Request> requests;
  std::unordered_map<std::string, std::size_t> request_of;
  std::vector<std::vector<std::optional<std::size_t>>> member_request(set.groups.size());
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const FootprintGroup& group = set.groups[g];
    member_request[g].resize(group.members.size());
    if (!group.error.empty() || group.hypothesis < 0) continue;
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      const FootprintGroup::Member& m = group.members[i];
      if (!m.shape || !m.error.empty()) continue;
      const std::vector<int> shape_vars = shape_variables(ctx, *m.shape);
      const solver::FormulaId linked = cone.formula(ctx, group.hypothesis, shape_vars);
      std::string key = std::to_string(linked) + ":";
      append_key(*m.shape, key);
      const auto [it, fresh] = request_of.try_emplace(std::move(key), requests.size());
      if (fresh) {
        Request r;
        r.linked = linked;
        r.variables = variables(linked);
        r.variables.insert(r.variables.end(), shape_vars.begin(), shape_vars.end());
        std::sort(r.variables.begin(), r.variables.end());
        r.variables.erase(std::unique(r.variables.begin(), r.variables.end()), r.variables.end());
        r.shape = &*m.shape;
        requests.push_back(std::move(r));
      }
      member_request[g][i] = it->second;
    }
  }
  // The bounds, in parallel (each request reads the context only).
  solver::Options so;
  so.max_boxes = options.solver_boxes;
  so.eps = options.eps;
  if (options.time_limit_seconds > 0)
    so.deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                         std::chrono::duration<double>(options.time_limit_seconds));
  const auto run = [&] {
    tbb::parallel_for(std::size_t{0}, requests.size(), [&](std::size_t k) {
      Request& r = requests[k];
      solver::Box box = domain_of_variables(ctx, r.variables);
      // No state at all (the linked conjuncts contradict each other): no bounds, and the pairs' VCs
      // say why (vacuous) as they always did.
      if (!solver::contract(ctx, r.linked, box, so)) return;
      std::string ignored;
      r.bounds = outer_bounds(ctx, *r.shape, box, options.enclosure, &ignored);
    });
  };
  if (options.jobs > 0) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, options.jobs);
    run();
  } else {
    run();
  }
  // The pairs whose bounds meet become VCs, each group's at its place in generation order.
  std::vector<Vc> vcs;
  vcs.reserve(set.vcs.size());
  std::vector<std::size_t> new_index(set.vcs.size());
  std::size_t next = 0;
  const auto copy_until = [&](std::size_t position) {
    for (; next < position && next < set.vcs.size(); ++next) {
      new_index[next] = vcs.size();
      vcs.push_back(std::move(set.vcs[next]));
    }
  };
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const FootprintGroup& group = set.groups[g];
    GroupResult& result = results[g];
    result.bounds.resize(group.members.size());
    for (std::size_t i = 0; i < group.members.size(); ++i)
      if (member_request[g][i]) result.bounds[i] = requests[*member_request[g][i]].bounds;
    copy_until(group.position);
    const auto meeting = meeting_pairs(group, result.bounds);
    for (const auto& [i, j] : meeting) {
      result.vcs.push_back(vcs.size());
      vcs.push_back(pair_vc(set, group, i, j));
    }
    result.apart = group.pair_count() - meeting.size();
  }
  copy_until(set.vcs.size());
  for (Vc& vc : vcs)
    if (vc.same_as) vc.same_as = new_index[*vc.same_as];
  set.vcs = std::move(vcs);
  return results;
}

}  // namespace pgcd::geometry
