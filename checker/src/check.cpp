// check_communication: builds the model, explores it, then decides the verdict.
//
// Verdict priority: the whole reachable state space is explored first (the combination set must be
// complete), then a deadlock is reported if any was found (with a shortest trace of the explored
// graph; with partial-order reduction some other interleaving may be shorter), else a Zeno cycle, else
// ok. A search stopped by a limit is Unknown unless it already found a deadlock or a Zeno cycle
// (a concrete trace stays true however far the search went); `complete` tells the combination set
// may then lack entries.
//
// Unbounded tracked data (e.g. `i = i + 1` in a loop whose condition reads i) makes the state space
// infinite. Where the variable decides a condition it is not widened to Unknown: the search ends at
// --max-states, --max-memory or --time-limit with Unknown, the statistics so far, and a hint that
// names the variable with the most distinct values and suggests --abstract-data, whose state space is
// finite. Where it reaches no condition (only motion arguments and payloads: data_analysis.h), it
// cannot change a path: past CheckOptions::max_distinct_values the search starts again with it
// untracked, and a "state-widened" warning says so.
#include "pgcd/checker/check.h"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "combinations.h"
#include "explorer.h"
#include "model.h"
#include "properties.h"
#include "trace.h"
#include "pgcd/frontend/internal_error.h"

namespace pgcd::checker {

CheckResult check_communication(const SystemSpec& system, const CheckOptions& options,
                                frontend::Diagnostics& diags) {
  PGCD_CHECK(options.is_valid(), "check_communication called with invalid options");
  CheckResult r;
  r.options = options;
  for (const auto& p : system) {
    if (!p.program) {
      diags.error(nullptr, {}, "process '" + p.name + "' has no program");
      r.reason = "input errors";
      return r;
    }
  }
  Model m = build_model(system, options.data, diags, r.warnings);
  if (diags.has_errors()) {
    r.verdict = Verdict::Unknown;
    r.reason = "input errors (see the diagnostics)";
    r.complete = false;
    return r;
  }

  const std::vector<bool> cyclic = zero_time_cycles(m, r.warnings);

  ExploreLimits limits;
  limits.max_states = options.max_states;
  limits.max_memory_bytes = options.max_memory_mib << 20;
  limits.time_limit_seconds = options.time_limit_seconds;
  limits.progress = options.progress;
  limits.progress_interval_seconds = options.progress_interval_seconds;
  limits.partial_order_reduction = options.partial_order_reduction;
  limits.merge_local_chains = options.partial_order_reduction;
  limits.jobs = options.jobs;
  limits.hash_compact = options.hash_compact;
  limits.store = options.store == CheckOptions::Store::Flat    ? ExploreLimits::Store::Flat
                 : options.store == CheckOptions::Store::Codes ? ExploreLimits::Store::Codes
                 : options.store == CheckOptions::Store::Tree  ? ExploreLimits::Store::Tree
                                                               : ExploreLimits::Store::Auto;
  limits.max_distinct_values = options.data == DataSemantics::Tracked ? options.max_distinct_values : 0;
  // Without decodable states find_zeno needs the zero-time edges; only worth keeping if a cycle may exist.
  limits.record_zero_edges =
      options.hash_compact && std::find(cyclic.begin(), cyclic.end(), true) != cyclic.end();
  Exploration x = explore(m, limits);
  Untracked untracked;
  double spent = x.seconds;
  while (x.widen_slot) {
    // Name the variable, take it out of the state and search again from the start; the time limit
    // counts every search.
    for (const ProcessModel& pm : m.procs) {
      if (*x.widen_slot < pm.slot_base || *x.widen_slot >= pm.slot_base + pm.data.slot_names.size()) continue;
      const std::string& var = pm.data.slot_names[*x.widen_slot - pm.slot_base];
      untracked.emplace(pm.name, var);
      r.warnings.push_back({"state-widened",
                            "the variable '" + pm.name + "." + var + "' took more than " +
                                std::to_string(options.max_distinct_values) +
                                " distinct values and decides no condition (it reaches only motion "
                                "arguments and payloads): it is untracked, so the motion arguments and "
                                "payloads it reaches are unknown (?)",
                            {}});
    }
    frontend::Diagnostics again_diags;
    std::vector<Warning> again_warnings;
    m = build_model(system, options.data, again_diags, again_warnings, untracked);
    if (limits.time_limit_seconds > 0) limits.time_limit_seconds = std::max(1e-3, options.time_limit_seconds - spent);
    x = explore(m, limits);
    spent += x.seconds;
  }
  x.seconds = spent;

  r.complete = x.complete;
  r.timed = m.timed;
  r.stats.states = x.store.size();
  r.stats.transitions = x.transitions;
  r.stats.rounds = x.rounds;
  r.stats.seconds = x.seconds;
  r.stats.peak_memory_bytes = x.peak_memory_bytes;
  const double per_state_bytes = static_cast<double>(x.store.memory_bytes() + x.parents.memory_bytes());
  r.stats.bytes_per_state = x.store.size() ? per_state_bytes / static_cast<double>(x.store.size()) : 0.0;
  r.stats.states_per_second = x.seconds > 0 ? static_cast<double>(x.store.size()) / x.seconds : 0.0;
  switch (x.store.mode()) {
    case StateStore::Mode::Codes: r.stats.store = "codes"; break;
    case StateStore::Mode::Tree: r.stats.store = "tree"; break;
    case StateStore::Mode::HashCompact: r.stats.store = "hashes"; break;
    default: r.stats.store = "flat"; break;
  }
  r.deadlock_states = x.deadlock_count;
  r.exhaustive = x.store.lossless();
  r.omission_probability = x.store.omission_bound();

  for (const auto& [key, combo] : x.combos) r.combinations.push_back(combo);
  std::sort(r.combinations.begin(), r.combinations.end());
  for (const auto& key : x.combo_order) {
    const auto& c = x.combos.at(key);
    const auto it = std::lower_bound(r.combinations.begin(), r.combinations.end(), c);
    r.discovery_order.push_back(static_cast<std::size_t>(it - r.combinations.begin()));
  }

  idle_forever_warnings(m, x, r.warnings);
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    for (std::size_t l = 0; l < x.branch_outcomes[p].size(); ++l) {
      const std::uint8_t taken = x.branch_outcomes[p][l];
      const frontend::Expr* cond = m.procs[p].cfa.locs[l].cond;
      if (!cond) continue;
      if (taken & 1) r.branches_taken.emplace(m.procs[p].name, cond, true);
      if (taken & 2) r.branches_taken.emplace(m.procs[p].name, cond, false);
    }
  }

  for (const auto& [q, at, c] : x.receives_before_round)
    r.receives_before_round.emplace(m.procs[q].name, m.procs[q].cfa.locs[at].where, c);

  std::optional<Lasso> lasso;
  if (!x.first_deadlock && std::find(cyclic.begin(), cyclic.end(), true) != cyclic.end())
    lasso = find_zeno(m, x);

  if (x.first_deadlock) {
    r.verdict = Verdict::Deadlock;
    // With merged chains of local steps the BFS counts merged transitions, not steps: the trace comes
    // from the reduced search without merging, stopped at its first deadlock (the shortest trace of the
    // reduced graph, as without merging). If that search hits a limit, the merged search's trace stays.
    std::optional<Exploration> unmerged;
    if (x.merged) {
      ExploreLimits again = limits;
      again.merge_local_chains = false;
      again.stop_at_first_deadlock = true;
      again.progress = false;
      if (again.time_limit_seconds > 0) again.time_limit_seconds = std::max(1.0, options.time_limit_seconds - spent);
      unmerged.emplace(explore(m, again));
      if (!unmerged->first_deadlock) unmerged.reset();
    }
    const Exploration& tx = unmerged ? *unmerged : x;
    r.trace = path_to(m, tx, *tx.first_deadlock);
    State s;
    decode_state(m, tx.first_deadlock_bytes, s);
    r.final_state = describe_state(m, s);
  } else if (lasso) {
    r.verdict = Verdict::Zeno;
    State entry;
    ExactTime entry_time;
    r.trace = path_to(m, x, lasso->entry, &entry, &entry_time);
    r.lasso_start = r.trace.size();
    for (auto& step : lasso_cycle(m, x, *lasso, entry, entry_time)) r.trace.push_back(std::move(step));
  } else if (!x.complete) {
    r.verdict = Verdict::Unknown;
  } else {
    r.verdict = Verdict::Ok;
  }

  if (!x.complete) {
    r.reason = x.stop_reason + " after " + std::to_string(r.stats.states) + " states";
    r.stopped_by = x.stopped_by;
    if (r.verdict == Verdict::Unknown && x.stop_reason.rfind("the duration", 0) == 0) {
      // Not a limit: a duration that the tracked data does not determine.
    } else if (r.verdict == Verdict::Unknown) {
      r.abstract_data_may_help = options.data == DataSemantics::Tracked;
      if (auto g = growing_variable(m, x)) {
        r.reason += "; the tracked variable '" + g->first + "' took " + std::to_string(g->second) +
                    " distinct values and may grow without bound: raise the limit, or use the abstract "
                    "data semantics (every condition nondeterministic, a finite state space)";
      } else {
        r.reason += r.abstract_data_may_help
                        ? "; raise the limit, or use the abstract data semantics for a smaller state space"
                        : "; raise the limit";
      }
    } else {
      r.reason += "; the verdict holds, but the combination set may be incomplete";
    }
    r.warnings.push_back({"incomplete", r.reason, {}});
  }
  if (!r.exhaustive) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "hash compaction: not exhaustive; the probability that some reachable state was omitted "
                  "is at most %.3g (n^2/2^65 for %llu states)",
                  r.omission_probability, static_cast<unsigned long long>(r.stats.states));
    r.warnings.push_back({"not-exhaustive", buf, {}});
  }
  return r;
}

}  // namespace pgcd::checker
