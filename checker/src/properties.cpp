#include "properties.h"

#include <algorithm>

#include "local_chains.h"
#include "state_tree.h"
#include "transitions.h"

namespace pgcd::checker {

namespace {

std::vector<std::uint32_t> zero_time_edges(const CfaLoc& l) {
  switch (l.kind) {
    case LocKind::Local:
    case LocKind::Send: return {l.next};
    case LocKind::Branch: return {l.next, l.next_false};
    case LocKind::Receive: {
      std::vector<std::uint32_t> r;
      for (const auto& c : l.cases) r.push_back(c.target);
      return r;
    }
    default: return {};  // Motion: only a time edge; Exit and End: termination
  }
}

// Strongly connected components (Kosaraju, iterative: programs may be deep).
std::vector<int> scc_ids(const std::vector<std::vector<std::uint32_t>>& g) {
  const std::size_t n = g.size();
  std::vector<std::vector<std::uint32_t>> rg(n);
  for (std::size_t u = 0; u < n; ++u)
    for (auto v : g[u]) rg[v].push_back(static_cast<std::uint32_t>(u));
  std::vector<std::uint32_t> order;
  std::vector<char> seen(n, 0);
  for (std::size_t r = 0; r < n; ++r) {
    if (seen[r]) continue;
    std::vector<std::pair<std::uint32_t, std::size_t>> st{{static_cast<std::uint32_t>(r), 0}};
    seen[r] = 1;
    while (!st.empty()) {
      auto& [u, i] = st.back();
      if (i < g[u].size()) {
        const auto v = g[u][i++];
        if (!seen[v]) {
          seen[v] = 1;
          st.push_back({v, 0});
        }
      } else {
        order.push_back(u);
        st.pop_back();
      }
    }
  }
  std::vector<int> comp(n, -1);
  int c = 0;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (comp[*it] >= 0) continue;
    std::vector<std::uint32_t> st{*it};
    comp[*it] = c;
    while (!st.empty()) {
      const auto u = st.back();
      st.pop_back();
      for (auto v : rg[u])
        if (comp[v] < 0) {
          comp[v] = c;
          st.push_back(v);
        }
    }
    ++c;
  }
  return comp;
}

}  // namespace

std::vector<bool> zero_time_cycles(const Model& m, std::vector<Warning>& warnings) {
  std::vector<bool> out;
  for (const auto& pm : m.procs) {
    const auto& locs = pm.cfa.locs;
    std::vector<std::vector<std::uint32_t>> g(locs.size());
    for (std::size_t i = 0; i < locs.size(); ++i) g[i] = zero_time_edges(locs[i]);
    const auto comp = scc_ids(g);
    std::vector<std::size_t> size(locs.size(), 0);
    for (auto c : comp) ++size[static_cast<std::size_t>(c)];
    // Report each cyclic component once, at its earliest statement (usually the loop head).
    std::vector<int> reported;
    bool any = false;
    for (std::size_t i = 0; i < locs.size(); ++i) {
      const int c = comp[i];
      const bool self = std::find(g[i].begin(), g[i].end(), i) != g[i].end();
      if (size[static_cast<std::size_t>(c)] < 2 && !self) continue;
      any = true;
      if (std::find(reported.begin(), reported.end(), c) != reported.end()) continue;
      reported.push_back(c);
      std::size_t best = i;
      for (std::size_t j = 0; j < locs.size(); ++j) {
        if (comp[j] != c) continue;
        const auto& a = locs[j].where;
        const auto& b = locs[best].where;
        if (a.line < b.line || (a.line == b.line && a.col < b.col)) best = j;
      }
      warnings.push_back({"cycle-without-motion",
                          "process " + pm.name + ": a control-flow cycle through '" + locs[best].text +
                              "' contains no motion primitive, so it may run in zero time",
                          locs[best].where});
    }
    out.push_back(any);
  }
  return out;
}

namespace {

// With hash compaction the stored states cannot be decoded: the search runs over the zero-time edges
// the exploration recorded (those of the reduced graph under POR, which has a zero-time cycle exactly
// when the full graph has one, por.h). The lasso's steps are found again by trace replay.
std::optional<Lasso> find_zeno_in_edges(const Exploration& x) {
  const std::size_t n = x.store.size();
  std::vector<std::uint32_t> begin(n + 1, 0);
  for (std::size_t e = 0; e < x.zero_edges.size(); ++e) ++begin[x.zero_edges[e].first + 1];
  for (std::size_t i = 0; i < n; ++i) begin[i + 1] += begin[i];
  std::vector<StateId> to(x.zero_edges.size());
  {
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (std::size_t e = 0; e < x.zero_edges.size(); ++e) to[fill[x.zero_edges[e].first]++] = x.zero_edges[e].second;
  }
  std::vector<std::uint8_t> colour(n, 0);  // 0 white, 1 on the stack, 2 done
  std::vector<std::pair<StateId, std::uint32_t>> stack;  // state, next edge
  const Step no_hint{StepKind::Local, kNoProcess, kNoProcess, 0};
  for (StateId root = 0; root < n; ++root) {
    if (colour[root]) continue;
    colour[root] = 1;
    stack.push_back({root, begin[root]});
    while (!stack.empty()) {
      auto& [u, e] = stack.back();
      if (e == begin[u + 1]) {
        colour[u] = 2;
        stack.pop_back();
        continue;
      }
      const StateId t = to[e++];
      if (colour[t] == 1) {
        Lasso lasso;
        lasso.entry = t;
        std::size_t k = stack.size();
        while (stack[k - 1].first != t) --k;
        for (std::size_t j = k - 1; j < stack.size(); ++j) lasso.cycle.push_back({stack[j].first, no_hint});
        return lasso;
      }
      if (colour[t] == 0) {
        colour[t] = 1;
        stack.push_back({t, begin[t]});
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Lasso> find_zeno(const Model& m, const Exploration& x) {
  if (!x.store.lossless()) return find_zeno_in_edges(x);
  const std::size_t n = x.store.size();
  std::vector<std::uint8_t> colour(n, 0);  // 0 white, 1 on the stack, 2 done
  struct Frame {
    StateId id;
    std::vector<std::pair<StateId, Step>> succ;
    std::size_t next = 0;
  };
  State s;
  SuccessorBuffer succs;  // reused: no allocation per state
  // With merged chains (local_chains.h) the edges are the merged transitions (their inner states are
  // not stored): from a Local state its chains, from any other every zero-time step followed by the
  // chains from where it leads (merged_edges, EdgeSet::AllZeroTime).
  std::optional<PartialOrder> por;
  if (x.merged) por.emplace(m);
  std::vector<ChainSuccessor> chains;
  const Step merged_hint{StepKind::Local, kNoProcess, kNoProcess, 0};
  // A state's successors are all encoded and their table slots prefetched before they are looked up,
  // so that the cache misses of the lookups overlap (the search does the same, explorer.h).
  // With a tree store (state_tree.h) a successor's entry is looked up from the expanded state's tree,
  // as in the search, and then its slot is prefetched.
  std::vector<std::string> encs;
  std::vector<std::uint64_t> hashes;
  std::vector<std::string> entries;
  std::vector<std::uint8_t> keyed;
  const StateTree* tree = x.store.tree();
  StateTree::Unpacked unpacked;
  StateTree::Scratch scratch;
  std::vector<std::uint32_t> ends(m.procs.size());
  auto encode = [&](std::size_t k, const State& t) {
    if (encs.size() <= k) {
      encs.resize(k + 1);
      hashes.resize(k + 1);
      entries.resize(k + 1);
      keyed.resize(k + 1);
    }
    encs[k].clear();
    if (tree) {
      encode_state(m, t, encs[k], ends.data());
      keyed[k] = tree->find_entry(encs[k], ends.data(), &unpacked, scratch, entries[k]);
      if (keyed[k]) {
        hashes[k] = tree->entry_hash(entries[k]);
        x.store.prefetch(hashes[k]);
      }
      return;
    }
    encode_state(m, t, encs[k]);
    hashes[k] = StateStore::hash(encs[k]);
    x.store.prefetch(hashes[k]);
  };
  auto find = [&](std::size_t k) -> std::optional<StateId> {
    if (!tree) return x.store.find(encs[k], hashes[k]);
    // No entry: some part or node of it is not interned, so it is not stored (beyond a limit).
    return keyed[k] ? x.store.find_entry(entries[k], hashes[k]) : std::nullopt;
  };
  auto expand = [&](StateId id) {
    Frame f{id, {}, 0};
    if (tree) {
      tree->unpack(x.store.entry(id), unpacked);
      decode_state(m, unpacked.bytes, s);
    } else {
      decode_state(m, x.store.bytes(id), s);
    }
    if (por) {
      chains.clear();
      merged_edges(m, *por, s, EdgeSet::AllZeroTime, chains);
      for (std::size_t k = 0; k < chains.size(); ++k) encode(k, chains[k].state);
      for (std::size_t k = 0; k < chains.size(); ++k)
        if (auto t = find(k)) f.succ.push_back({*t, merged_hint});
      return f;
    }
    succs.clear();
    zero_time_steps(m, s, succs);
    for (std::size_t k = 0; k < succs.size(); ++k) encode(k, succs[k].state);
    for (std::size_t k = 0; k < succs.size(); ++k)  // unstored: beyond a limit
      if (auto t = find(k)) f.succ.push_back({*t, succs[k].step});
    return f;
  };
  std::vector<Frame> stack;
  for (StateId root = 0; root < n; ++root) {
    if (colour[root]) continue;
    colour[root] = 1;
    stack.push_back(expand(root));
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next == f.succ.size()) {
        colour[f.id] = 2;
        stack.pop_back();
        continue;
      }
      const auto [t, step] = f.succ[f.next++];
      if (colour[t] == 1) {
        Lasso lasso;
        lasso.entry = t;
        std::size_t k = stack.size();
        while (stack[k - 1].id != t) --k;
        for (std::size_t j = k - 1; j < stack.size(); ++j)
          lasso.cycle.push_back({stack[j].id, stack[j].succ[stack[j].next - 1].second});
        return lasso;
      }
      if (colour[t] == 0) {
        colour[t] = 1;
        stack.push_back(expand(t));
      }
    }
  }
  return std::nullopt;
}

void idle_forever_warnings(const Model& m, const Exploration& x, std::vector<Warning>& warnings) {
  constexpr std::size_t kMax = 10;
  std::size_t shown = 0;
  for (const auto& idle : x.idle_forever) {
    if (shown++ == kMax) {
      warnings.push_back({"idle-forever",
                          std::to_string(x.idle_forever.size() - kMax) + " more idle-forever situations",
                          {}});
      break;
    }
    std::string who;
    StmtLocation first;
    for (std::size_t k = 0; k < idle.receivers.size(); ++k) {
      const auto p = idle.receivers[k];
      const CfaLoc& l = m.procs[p].cfa.locs[idle.locs[k]];
      if (who.empty()) first = l.where;
      else who += ", ";
      who += m.procs[p].name + " in " + l.text + " at " + std::to_string(l.where.line) + ":" +
             std::to_string(l.where.col);
    }
    warnings.push_back({"idle-forever",
                        "idle forever: " + who +
                            (idle.receivers.size() == 1 ? " waits" : " wait") +
                            " for a message that no process can send; only waiting motions run from here",
                        first});
  }
}

}  // namespace pgcd::checker
