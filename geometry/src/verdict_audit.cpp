#include "verdict_audit.h"

#include <algorithm>
#include <map>
#include <optional>
#include <unordered_map>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "pgcd/geometry/enclosure.h"
#include "pgcd/solver/solver.h"
#include "broad_phase.h"
#include "substitution.h"

namespace pgcd::geometry {

using solver::FormulaId;
using solver::TermId;

namespace {

// Every term of a shape (frame, arguments, parts).
void shape_terms(const SymShape& s, std::vector<TermId>& out) {
  out.insert(out.end(), s.frame.r.begin(), s.frame.r.end());
  out.insert(out.end(), s.frame.t.begin(), s.frame.t.end());
  out.insert(out.end(), s.scalars.begin(), s.scalars.end());
  for (const SymPoint& p : s.points) out.insert(out.end(), p.c.begin(), p.c.end());
  for (const SymShape& part : s.parts) shape_terms(part, out);
}

// The conditions under which every term a VC reads is defined (all of them), with a memo per formula and
// per term: the VCs of a combination share their hypothesis and their processes' shapes, and building
// the same conditions again for every pair was most of the audit of a fleet.
class Definedness {
 public:
  explicit Definedness(solver::Context& ctx) : ctx_(ctx) {}
  std::vector<FormulaId> of(const Vc& vc) {
    std::vector<FormulaId> fs{formula(vc.hypothesis)};
    if (vc_shape(vc.kind) == VcShape::Implication) fs.push_back(formula(vc.goal));
    std::vector<TermId> terms;
    if (vc.a) shape_terms(*vc.a, terms);
    if (vc.b) shape_terms(*vc.b, terms);
    std::sort(terms.begin(), terms.end());
    terms.erase(std::unique(terms.begin(), terms.end()), terms.end());
    for (const TermId t : terms) {
      const auto [it, fresh] = terms_.emplace(t, -1);
      if (fresh) it->second = ctx_.defined_term(t);
      fs.push_back(it->second);
    }
    return fs;
  }

 private:
  FormulaId formula(FormulaId f) {
    const auto [it, fresh] = formulas_.emplace(f, -1);
    if (fresh) it->second = ctx_.defined(f);
    return it->second;
  }
  solver::Context& ctx_;
  std::unordered_map<FormulaId, FormulaId> formulas_;
  std::unordered_map<TermId, FormulaId> terms_;
};

// The top-level conjuncts of f, appended (none for true).
void top_conjuncts(const solver::Context& ctx, FormulaId f, std::vector<FormulaId>& out) {
  const solver::FormulaNode& n = ctx.formula(f);
  if (n.kind == solver::FKind::True) return;
  if (n.kind != solver::FKind::And) {
    out.push_back(f);
    return;
  }
  for (const FormulaId c : n.children) top_conjuncts(ctx, c, out);
}

}  // namespace

AuditFindings audit_verdicts(VcSet& set, std::vector<VcResult>& results, std::vector<GroupResult>& groups,
                             const DischargeOptions& options, Analysis& analysis) {
  solver::Context& ctx = *set.ctx;
  AuditFindings findings;

  // The queries, built single-threaded (building grows the context), each solved once.
  // Vacuity asks whether the hypotheses are satisfiable within eps (as the satisfiability VCs do, every
  // atom loosened by eps): unsatisfiable even so means vacuous. It only labels proved VCs, so it runs on
  // a small budget; definedness decides verdicts and gets the full one.
  std::vector<FormulaId> queries;
  std::vector<bool> small;
  std::map<FormulaId, std::size_t> query_of;
  auto query = [&](FormulaId f, bool labels_only) {
    const auto [it, fresh] = query_of.emplace(f, queries.size());
    if (fresh) {
      queries.push_back(f);
      small.push_back(labels_only);
    } else if (!labels_only) {
      small[it->second] = false;
    }
    return it->second;
  };
  // One per component of each hypothesis (ConeOfInfluence::components), and each component once: the
  // hypotheses of a fleet's combinations share most of their processes' components, and one query per
  // whole hypothesis was most of the audit. (loosen builds a new formula each time, which query() would
  // not recognise, hence the memos.) A vacuity set is the queries of one hypothesis's components.
  FormulaVariables& variables = analysis.variables;
  ConeOfInfluence& cone = analysis.cone;
  std::map<FormulaId, std::size_t> vacuity_of;            // hypothesis -> its vacuity set
  std::map<std::vector<FormulaId>, std::size_t> component_query;  // component (its conjuncts) -> its query
  std::vector<std::vector<std::size_t>> vacuity_sets;
  auto vacuity_query = [&](FormulaId h) {
    const auto it = vacuity_of.find(h);
    if (it != vacuity_of.end()) return it->second;
    std::vector<std::size_t> set_of;
    for (std::vector<FormulaId>& c : cone.components(h)) {
      const auto [at, fresh] = component_query.emplace(std::move(c), 0);
      if (fresh) at->second = query(ctx.loosen(ctx.conj(at->first), options.eps), true);
      set_of.push_back(at->second);
    }
    vacuity_sets.push_back(std::move(set_of));
    vacuity_of.emplace(h, vacuity_sets.size() - 1);
    return vacuity_sets.size() - 1;
  };
  // Satisfiability of hypotheses already settled by the satisfiability VCs.
  std::map<FormulaId, bool> known_sat;
  for (std::size_t i = 0; i < set.vcs.size(); ++i) {
    const Vc& vc = set.vcs[i];
    if (!vc.error.empty() || vc_shape(vc.kind) != VcShape::Satisfiable) continue;
    if (results[i].verdict == VcVerdict::Proved) known_sat[vc.hypothesis] = true;
    if (results[i].verdict == VcVerdict::Refuted) known_sat[vc.hypothesis] = false;
  }

  // Definedness, in parts: the VC's terms are defined wherever the hypothesis may hold exactly when each
  // fact of their definedness condition (a top-level conjunct: "x >= 0" under a sqrt, a non-zero
  // denominator, ...) is; and a fact can fail only together with the hypothesis conjuncts linked to its
  // variables (the others read other variables), so "lax(linked) and not fact" unsatisfiable shows it.
  // The VCs of a combination share their hypothesis and their processes' terms, so most parts are the
  // same query (at 16 carts, 19,040 VCs had one query each). A VC some part of which is not shown gets the
  // whole query as before (the parts can only fail to show what it shows where the linked conjuncts are
  // satisfiable and the hypothesis is not, i.e. for a vacuous VC).
  Definedness conditions(ctx);
  std::map<std::pair<FormulaId, FormulaId>, std::size_t> part_of;                  // (hypothesis, fact)
  std::map<std::pair<FormulaId, std::vector<FormulaId>>, std::size_t> part_query;  // (fact, linked conjuncts)
  // The parts of vc's definedness (none: nothing to show).
  const auto definedness_of = [&](const Vc& vc) {
    std::vector<std::size_t> parts;
    std::vector<FormulaId> facts;
    for (const FormulaId d : conditions.of(vc)) top_conjuncts(ctx, d, facts);
    std::sort(facts.begin(), facts.end());
    facts.erase(std::unique(facts.begin(), facts.end()), facts.end());
    for (const FormulaId fact : facts) {
      const auto [at, fresh] = part_of.emplace(std::pair{vc.hypothesis, fact}, 0);
      if (fresh) {
        std::vector<FormulaId> linked = cone.conjuncts(vc.hypothesis, variables(fact));
        std::vector<FormulaId> key = linked;
        std::sort(key.begin(), key.end());
        const auto [q, new_query] = part_query.emplace(std::pair{fact, std::move(key)}, 0);
        if (new_query) q->second = query(ctx.conj(ctx.lax(ctx.conj(std::move(linked))), ctx.negate(fact)), false);
        at->second = q->second;
      }
      parts.push_back(at->second);
    }
    return parts;
  };
  std::vector<std::vector<std::size_t>> definedness_parts(set.vcs.size());
  std::vector<bool> needs_definedness(set.vcs.size(), false);
  std::vector<std::optional<std::size_t>> vacuity(set.vcs.size());
  for (std::size_t i = 0; i < set.vcs.size(); ++i) {
    const Vc& vc = set.vcs[i];
    const VcResult& r = results[i];
    if (!vc.error.empty() || vc.hypothesis < 0) continue;
    // A witness was re-checked with every term defined at it; the other verdicts rest on the whole
    // hypothesis, where an undefined atom reads false.
    const bool by_witness = vc_shape(vc.kind) == VcShape::Satisfiable ? r.verdict == VcVerdict::Proved
                                                                       : r.verdict == VcVerdict::Refuted;
    if (r.verdict != VcVerdict::Unknown && !by_witness) {
      definedness_parts[i] = definedness_of(vc);
      needs_definedness[i] = !definedness_parts[i].empty();
    }
    if (r.verdict == VcVerdict::Proved && vc_shape(vc.kind) != VcShape::Satisfiable && !known_sat.count(vc.hypothesis)) {
      vacuity[i] = vacuity_query(vc.hypothesis);
    }
  }
  // The pairs of a group proved apart by their bounds rest on the hypothesis and on each bounded
  // member's footprint as a VC of that one footprint does: the same definedness, per member (it is the
  // same for each of its pairs), and the same vacuity, per group.
  struct MemberCheck {
    std::size_t group, member;
    Vc vc;  // the footprint alone under the group's hypothesis: what its pairs' VCs would read of it
    std::vector<std::size_t> parts;
    std::optional<std::size_t> whole;
  };
  std::vector<MemberCheck> member_checks;
  std::vector<std::optional<std::size_t>> group_vacuity(set.groups.size());
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const FootprintGroup& group = set.groups[g];
    if (groups[g].apart == 0 || group.hypothesis < 0) continue;
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      if (!groups[g].bounds[i]) continue;
      MemberCheck c{g, i, {}, {}, {}};
      c.vc.kind = group.kind;
      c.vc.hypothesis = group.hypothesis;
      c.vc.a = group.members[i].shape;
      c.parts = definedness_of(c.vc);
      if (!c.parts.empty()) member_checks.push_back(std::move(c));
    }
    if (!known_sat.count(group.hypothesis)) group_vacuity[g] = vacuity_query(group.hypothesis);
  }
  std::vector<std::optional<std::size_t>> combination_vacuity(set.combination_hypotheses.size());
  for (std::size_t k = 0; k < set.combination_hypotheses.size(); ++k) {
    const FormulaId h = set.combination_hypotheses[k];
    if (h >= 0 && !known_sat.count(h)) combination_vacuity[k] = vacuity_query(h);
  }
  std::optional<std::size_t> initial_vacuity;
  if (set.initial_hypothesis >= 0 && !known_sat.count(set.initial_hypothesis)) initial_vacuity = vacuity_query(set.initial_hypothesis);

  std::vector<solver::Result> answers;
  const auto solve_from = [&](std::size_t from) {
    // The variables here, one thread (the memo is not thread-safe); each domain in its task (a domain
    // holds every variable of the context, thousands of queries' domains at once were most of a fleet's
    // audit memory).
    std::vector<std::vector<int>> reads;
    for (std::size_t q = from; q < queries.size(); ++q) reads.push_back(variables(queries[q]));
    answers.resize(queries.size());
    const auto run = [&] {
      tbb::parallel_for(from, queries.size(), [&](std::size_t q) {
        solver::Options so;
        so.max_boxes = small[q] ? std::min<std::size_t>(options.solver_boxes, 2000) : options.solver_boxes;
        so.eps = options.eps;
        answers[q] = solver::solve(ctx, queries[q], domain_of_variables(ctx, reads[q - from]), so);
      });
    };
    if (options.jobs > 0) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, options.jobs);
      run();
    } else {
      run();
    }
  };
  solve_from(0);
  // The VCs a part of which was not shown: the whole query (see above).
  std::vector<std::optional<std::size_t>> definedness(set.vcs.size());
  const std::size_t second = queries.size();
  for (std::size_t i = 0; i < set.vcs.size(); ++i) {
    if (!needs_definedness[i]) continue;
    const bool shown = std::all_of(definedness_parts[i].begin(), definedness_parts[i].end(),
                                   [&](std::size_t q) { return answers[q].verdict == solver::Verdict::Unsat; });
    if (shown) continue;
    const Vc& vc = set.vcs[i];
    definedness[i] = query(ctx.conj(ctx.lax(vc.hypothesis), ctx.negate(ctx.conj(conditions.of(vc)))), false);
  }
  for (MemberCheck& c : member_checks) {
    const bool shown = std::all_of(c.parts.begin(), c.parts.end(),
                                   [&](std::size_t q) { return answers[q].verdict == solver::Verdict::Unsat; });
    if (!shown) c.whole = query(ctx.conj(ctx.lax(c.vc.hypothesis), ctx.negate(ctx.conj(conditions.of(c.vc)))), false);
  }
  if (queries.size() > second) solve_from(second);
  auto unsat = [&](const std::optional<std::size_t>& q, FormulaId h) -> std::optional<bool> {
    if (!q) {
      const auto it = known_sat.find(h);
      if (it == known_sat.end()) return std::nullopt;
      return !it->second;
    }
    // Unsatisfiable when one component is; satisfiable when every one is (they share no variable).
    bool all_sat = true;
    for (const std::size_t c : vacuity_sets[*q]) {
      if (answers[c].verdict == solver::Verdict::Unsat) return true;
      if (answers[c].verdict != solver::Verdict::Sat) all_sat = false;
    }
    if (!all_sat) return std::nullopt;
    return false;
  };

  for (std::size_t i = 0; i < set.vcs.size(); ++i) {
    const Vc& vc = set.vcs[i];
    VcResult& r = results[i];
    if (definedness[i] && answers[*definedness[i]].verdict != solver::Verdict::Unsat) {
      const bool seen = answers[*definedness[i]].verdict == solver::Verdict::Sat;
      r.verdict = VcVerdict::Unknown;
      r.vacuous = false;
      r.how = std::string(seen ? "a state the hypotheses admit makes a term undefined (sqrt of a negative, division "
                                 "by zero, atan2(0, 0) or tan at a pole)"
                               : "definedness of its terms (sqrt, division, atan2, tan) could not be proved") +
              "; the argument was: " + r.how;
      continue;
    }
    if (r.verdict != VcVerdict::Proved || vc.hypothesis < 0 || vc_shape(vc.kind) == VcShape::Satisfiable) continue;
    if (r.how.rfind("vacuous", 0) == 0 || unsat(vacuity[i], vc.hypothesis).value_or(false)) {
      r.vacuous = true;
      if (r.how.rfind("vacuous", 0) != 0) r.how = "vacuous: the hypotheses are unsatisfiable; " + r.how;
    }
  }
  // A member whose definedness is not shown: its pairs proved apart are VCs after all, unknown (added
  // at the end of set.vcs; a pair of two such members once).
  std::vector<std::map<std::size_t, bool>> undefined(set.groups.size());  // member -> a state shows it undefined
  for (const MemberCheck& c : member_checks) {
    if (c.whole && answers[*c.whole].verdict != solver::Verdict::Unsat)
      undefined[c.group][c.member] = answers[*c.whole].verdict == solver::Verdict::Sat;
  }
  for (std::size_t g = 0; g < set.groups.size(); ++g) {
    const FootprintGroup& group = set.groups[g];
    GroupResult& gr = groups[g];
    gr.vacuous = gr.apart > 0 && unsat(group_vacuity[g], group.hypothesis).value_or(false);
    if (undefined[g].empty()) continue;
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      for (std::size_t j = i + 1; j < group.members.size(); ++j) {
        if (!group.pairs(i, j) || !(undefined[g].count(i) || undefined[g].count(j))) continue;
        if (!gr.bounds[i] || !gr.bounds[j] || !apart(*gr.bounds[i], *gr.bounds[j])) continue;  // a VC already
        gr.vcs.push_back(set.vcs.size());
        --gr.apart;
        set.vcs.push_back(pair_vc(set, group, i, j));
        const auto at = undefined[g].find(undefined[g].count(i) ? i : j);
        VcResult r;
        r.verdict = VcVerdict::Unknown;
        r.how = std::string("the footprints' bounding boxes are apart, but ") +
                (at->second ? "a state the hypotheses admit makes a term of " + group.members[at->first].name +
                                  "'s footprint undefined (sqrt of a negative, division by zero, atan2(0, 0) or tan at a pole)"
                            : "the definedness of the terms of " + group.members[at->first].name +
                                  "'s footprint (sqrt, division, atan2, tan) could not be proved");
        results.push_back(std::move(r));
      }
    }
  }
  if (set.initial_hypothesis >= 0 && unsat(initial_vacuity, set.initial_hypothesis).value_or(false)) {
    findings.warnings.push_back("the initial state is vacuous: the initial values contradict the invariants");
  }
  for (std::size_t k = 0; k < combination_vacuity.size(); ++k) {
    const FormulaId h = set.combination_hypotheses[k];
    if (h >= 0 && unsat(combination_vacuity[k], h).value_or(false)) {
      findings.warnings.push_back("combination c" + std::to_string(k + 1) + " " + describe(set.combinations[k]) +
                                  " is vacuous: its annotations, invariants and parked states contradict each other");
    }
  }
  return findings;
}

}  // namespace pgcd::geometry
