#include "data_analysis.h"

#include <algorithm>
#include <set>

namespace pgcd::checker {

namespace {

using VarSet = std::set<std::string>;

std::vector<std::string> reads_of(const frontend::Expr* e) {
  std::vector<std::string> r;
  if (e) collect_reads(*e, r);
  return r;
}

// Per process: the variables a program can assign, and what each assignment reads.
struct Flow {
  VarSet assigned;
  std::unordered_map<std::string, VarSet> deps;  // x -> variables read by right-hand sides of x
  VarSet roots;                                   // read by conditions and motion arguments
  VarSet conditions;                              // read by conditions
};

Flow flow_of(const Cfa& cfa, const std::map<std::uint32_t, std::vector<std::size_t>>* timing) {
  Flow f;
  if (timing) {
    for (const auto& [at, args] : *timing)
      for (const std::size_t i : args) {
        if (i >= cfa.locs[at].motion_args.size()) continue;
        for (auto& v : reads_of(cfa.locs[at].motion_args[i])) {
          f.roots.insert(v);
          f.conditions.insert(v);
        }
      }
  }
  for (const auto& l : cfa.locs) {
    switch (l.kind) {
      case LocKind::Local:
        if (l.assign_var) {
          f.assigned.insert(*l.assign_var);
          auto& d = f.deps[*l.assign_var];
          for (auto& v : reads_of(l.assign_value)) d.insert(v);
        }
        break;
      case LocKind::Branch:
        for (auto& v : reads_of(l.cond)) {
          f.roots.insert(v);
          f.conditions.insert(v);
        }
        break;
      case LocKind::Receive:
        for (const auto& c : l.cases)
          for (const auto& p : c.params) f.assigned.insert(p);
        [[fallthrough]];
      case LocKind::Motion:
        for (const auto* a : l.motion_args)
          for (auto& v : reads_of(a)) f.roots.insert(v);
        break;
      default: break;
    }
  }
  return f;
}

// The least fixpoint of "relevant": the seeds, then whatever an assignment to a relevant variable reads,
// and whatever a payload reads whose receiving parameter is relevant in the destination.
std::vector<VarSet> close_relevant(const std::vector<Cfa>& cfas, const std::vector<Flow>& flows,
                                   std::vector<VarSet> relevant) {
  const std::size_t n = cfas.size();
  auto index_of = [&](const std::string& name) -> int {
    for (std::size_t q = 0; q < n; ++q)
      if (cfas[q].process == name) return static_cast<int>(q);
    return -1;
  };

  // Least fixpoint; each round either adds a variable somewhere or stops.
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t p = 0; p < n; ++p) {
      // Through assignments.
      std::vector<std::string> work(relevant[p].begin(), relevant[p].end());
      while (!work.empty()) {
        const std::string x = work.back();
        work.pop_back();
        auto it = flows[p].deps.find(x);
        if (it == flows[p].deps.end()) continue;
        for (const auto& y : it->second)
          if (relevant[p].insert(y).second) {
            work.push_back(y);
            changed = true;
          }
      }
      // Through payloads: a payload position matters when some receive of the destination that
      // could take this message binds a relevant parameter there.
      for (const auto& l : cfas[p].locs) {
        if (l.kind != LocKind::Send) continue;
        const int q = index_of(l.dest);
        if (q < 0) continue;
        for (const auto& rl : cfas[q].locs) {
          if (rl.kind != LocKind::Receive) continue;
          if (rl.sender && *rl.sender != cfas[p].process) continue;
          for (const auto& c : rl.cases) {
            if (c.message != l.message) continue;
            for (std::size_t i = 0; i < c.params.size() && i < l.payload.size(); ++i) {
              if (!relevant[q].count(c.params[i])) continue;
              for (auto& v : reads_of(l.payload[i]))
                if (relevant[p].insert(v).second) changed = true;
            }
          }
        }
      }
    }
  }

  return relevant;
}

}  // namespace

std::vector<ProcessData> analyse_data(const std::vector<Cfa>& cfas, DataSemantics semantics,
                                      const Untracked& untracked, const TimingArgs& timing) {
  const std::size_t n = cfas.size();
  std::vector<ProcessData> out(n);
  for (std::size_t p = 0; p < n; ++p) {
    out[p].live.assign(cfas[p].locs.size(), {});
    out[p].last_live.assign(cfas[p].locs.size(), 0);
  }

  if (semantics == DataSemantics::Tracked) {
    std::vector<Flow> flows;
    for (std::size_t p = 0; p < n; ++p) flows.push_back(flow_of(cfas[p], p < timing.size() ? &timing[p] : nullptr));
    std::vector<VarSet> roots(n), conditions(n);
    for (std::size_t p = 0; p < n; ++p) {
      roots[p] = flows[p].roots;
      conditions[p] = flows[p].conditions;
    }
    const std::vector<VarSet> relevant = close_relevant(cfas, flows, roots);
    const std::vector<VarSet> decides = close_relevant(cfas, flows, conditions);
    for (std::size_t p = 0; p < n; ++p) {
      for (const auto& v : relevant[p]) {
        if (!flows[p].assigned.count(v)) continue;  // never assigned: always Unknown
        if (untracked.count({cfas[p].process, v})) continue;
        out[p].slot_of[v] = static_cast<int>(out[p].slot_names.size());
        out[p].slot_names.push_back(v);
        out[p].bounded.push_back(decides[p].count(v) ? 0 : 1);
      }
    }
  }

  // Liveness of slots and of the last motion: a backward fixpoint over each CFA.
  for (std::size_t p = 0; p < n; ++p) {
    const Cfa& cfa = cfas[p];
    ProcessData& d = out[p];
    const std::size_t ns = d.slot_names.size();
    const std::size_t nl = cfa.locs.size();
    std::vector<std::vector<std::uint8_t>> use(nl, std::vector<std::uint8_t>(ns, 0));
    auto mark = [&](std::size_t loc, const frontend::Expr* e) {
      for (auto& v : reads_of(e)) {
        const int s = d.slot(v);
        if (s >= 0) use[loc][static_cast<std::size_t>(s)] = 1;
      }
    };
    for (std::size_t i = 0; i < nl; ++i) {
      const auto& l = cfa.locs[i];
      d.live[i].assign(ns, 0);
      switch (l.kind) {
        case LocKind::Local: mark(i, l.assign_value); break;
        case LocKind::Branch: mark(i, l.cond); break;
        case LocKind::Send:
          for (const auto* a : l.payload) mark(i, a);
          break;
        case LocKind::Receive:
        case LocKind::Motion:
          for (const auto* a : l.motion_args) mark(i, a);
          break;
        default: break;
      }
    }
    bool changed = true;
    while (changed) {
      changed = false;
      for (std::size_t ii = nl; ii-- > 0;) {
        const auto& l = cfa.locs[ii];
        std::vector<std::uint8_t> in = use[ii];
        std::uint8_t last = 0;
        auto flow_from = [&](std::uint32_t succ, const std::vector<int>& defs) {
          if (succ == kNoLoc) return;
          for (std::size_t s = 0; s < ns; ++s) {
            if (!d.live[succ][s]) continue;
            if (std::find(defs.begin(), defs.end(), static_cast<int>(s)) != defs.end()) continue;
            in[s] = 1;
          }
          last |= d.last_live[succ];
        };
        switch (l.kind) {
          case LocKind::Local: {
            std::vector<int> defs;
            if (l.assign_var) {
              const int s = d.slot(*l.assign_var);
              if (s >= 0) defs.push_back(s);
            }
            flow_from(l.next, defs);
            break;
          }
          case LocKind::Branch:
            flow_from(l.next, {});
            flow_from(l.next_false, {});
            break;
          case LocKind::Send: flow_from(l.next, {}); break;
          case LocKind::Motion:
            flow_from(l.next, {});
            last = 0;  // the round that leaves a motion overwrites the last motion
            break;
          case LocKind::Receive:
            for (const auto& c : l.cases) {
              std::vector<int> defs;
              for (const auto& prm : c.params) {
                const int s = d.slot(prm);
                if (s >= 0) defs.push_back(s);
              }
              flow_from(c.target, defs);
            }
            break;
          case LocKind::Exit:
          case LocKind::End: last = 1; break;
        }
        if (in != d.live[ii] || last != d.last_live[ii]) {
          // Monotone: values only grow from the all-zero start.
          for (std::size_t s = 0; s < ns; ++s) in[s] |= d.live[ii][s];
          last |= d.last_live[ii];
          if (in != d.live[ii] || last != d.last_live[ii]) {
            d.live[ii] = std::move(in);
            d.last_live[ii] = last;
            changed = true;
          }
        }
      }
    }
  }
  return out;
}

}  // namespace pgcd::checker
