#include "explorer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <set>
#include <unordered_set>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "combinations.h"
#include "por.h"

namespace pgcd::checker {

std::size_t Exploration::memory_bytes() const {
  std::size_t combo_bytes = 0;
  for (const auto& [k, c] : combos) combo_bytes += k.size() + c.size() * sizeof(ComboEntry) + 64;
  return store.memory_bytes() + parents.memory_bytes() + frontier.memory_bytes() + zero_edges.memory_bytes() +
         combo_bytes + buffer_bytes;
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Candidate {
  Step step;
  std::string bytes;
  std::uint64_t hash = 0;
};

// One state's expansion, computed from its stored bytes alone, so that a chunk of states can be
// expanded in parallel before their successors are inserted in the order a sequential search would.
struct Expansion {
  State s;
  bool reduced = false;  // POR used a reduced candidate
  // succ[0, count): the zero-time successors, or the round's. Entries past count keep their buffers
  // for the next state expanded into this slot.
  std::vector<Candidate> succ;
  std::size_t count = 0;
  bool round = false;  // succ[0] is the round successor
  std::string key;     // for a round: its combination key
  std::string round_error;  // a round is due but a duration could not be computed
  std::uint32_t children = 0;  // new states among the successors

  void push(const Model& m, const Step& step, const State& t) {
    if (count == succ.size()) succ.emplace_back();
    Candidate& c = succ[count++];
    c.step = step;
    c.bytes.clear();
    encode_state(m, t, c.bytes);
    c.hash = StateStore::hash(c.bytes);
  }

  std::size_t memory_bytes() const {
    std::size_t b = sizeof(*this) + succ.capacity() * sizeof(Candidate) + key.capacity() +
                    s.slots.capacity() * sizeof(Value) + (s.loc.capacity() + s.last.capacity()) * 2;
    for (const auto& c : succ) b += c.bytes.capacity() > 15 ? c.bytes.capacity() : 0;
    return b;
  }
};

void expand(const Model& m, const PartialOrder* por, std::string_view stored, Expansion& e,
            std::vector<Successor>& scratch) {
  decode_state(m, stored, e.s);
  e.count = 0;
  e.reduced = false;
  e.round = false;
  e.children = 0;
  scratch.clear();
  if (por) e.reduced = por->ample_steps(e.s, scratch);
  else zero_time_steps(m, e.s, scratch);
  for (const auto& sc : scratch) e.push(m, sc.step, sc.state);
  e.round_error.clear();
  if (e.count == 0 && round_ready(m, e.s)) {
    const RoundPlan plan = plan_round(m, e.s);
    if (!plan.error.empty()) {
      e.round_error = plan.error;
      return;
    }
    e.round = true;
    e.push(m, Step{StepKind::Round, kNoProcess, kNoProcess, 0}, round_successor(m, e.s, plan));
    e.key.clear();
    combination_key(m, e.s, plan, e.key);
  }
}

}  // namespace

Exploration explore(const Model& m, const ExploreLimits& limits) {
  // State ids are below 2^31 (the store's slots keep a bit for marks); a larger budget could not be
  // stored anyway.
  const std::uint64_t max_states = std::min<std::uint64_t>(limits.max_states, 0x7FFFFFF0ull);
  Exploration x(limits.hash_compact ? StateStore::Mode::HashCompact : StateStore::Mode::Lossless, max_states);
  x.reduced = limits.partial_order_reduction;
  const bool lossless = x.store.lossless();
  const bool record = limits.record_zero_edges;
  const auto t0 = Clock::now();
  auto last_progress = t0;
  std::uint64_t last_progress_states = 0;

  std::string bytes;
  encode_state(m, initial_state(m), bytes);
  x.store.insert(bytes);
  if (!lossless) x.frontier.push(bytes);

  std::optional<PartialOrder> por;
  if (limits.partial_order_reduction) por.emplace(m);
  const PartialOrder* po = por ? &*por : nullptr;

  std::set<std::vector<std::uint16_t>> idle_seen;
  std::vector<Successor> succs;
  x.branch_outcomes.resize(m.procs.size());
  for (std::size_t p = 0; p < m.procs.size(); ++p) x.branch_outcomes[p].assign(m.procs[p].locs.size(), 0);

  // The bounded slots and the distinct values (encoded) each has taken so far.
  std::vector<std::size_t> bounded;
  if (limits.max_distinct_values > 0)
    for (const auto& pm : m.procs)
      for (std::size_t i = 0; i < pm.data.bounded.size(); ++i)
        if (pm.data.bounded[i]) bounded.push_back(pm.slot_base + i);
  std::vector<std::unordered_set<std::string>> distinct(bounded.size());
  std::string value_bytes;

  auto stop = [&](std::string why, Limit limit = Limit::None) {
    x.complete = false;
    x.stop_reason = std::move(why);
    x.stopped_by = limit;
  };

  // More threads than oneTBB's default concurrency (the cores available) would only be refused with a
  // warning on stderr: clamp. The cycle proviso reads the store between two expansions: sequential.
  std::size_t jobs = std::clamp<std::size_t>(
      limits.jobs, 1, static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency())));
  if (limits.cycle_proviso) jobs = 1;
  // The chunk is bounded so that the buffered successors stay small next to the store.
  const std::size_t chunk_max = jobs > 1 ? 4096 : 1;
  std::vector<Expansion> chunk(chunk_max);
  std::optional<tbb::task_arena> arena;
  if (jobs > 1) arena.emplace(static_cast<int>(jobs));
  std::vector<const Candidate*> cands;  // a chunk's successors in sequential insertion order
  std::vector<std::uint32_t> owner;     // the chunk index of each candidate's source state
  std::vector<StateStore::Claim> claims;

  // Returns false when a limit stops the search (checked between chunks, or every 1024 states).
  auto within_limits = [&](StateId next) {
    const std::size_t mem = x.memory_bytes();
    if (mem > x.peak_memory_bytes) x.peak_memory_bytes = mem;
    if (mem > limits.max_memory_bytes) {
      stop("memory limit reached (" + std::to_string(limits.max_memory_bytes >> 20) + " MiB)", Limit::Memory);
      return false;
    }
    if (limits.time_limit_seconds > 0 && since(t0) > limits.time_limit_seconds) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", limits.time_limit_seconds);
      stop(std::string("time limit reached (") + buf + " s)", Limit::Time);
      return false;
    }
    if (limits.progress && since(last_progress) >= limits.progress_interval_seconds) {
      const double dt = since(last_progress);
      std::fprintf(stderr, "pgcd-mc: %zu states, %.0f states/s, frontier %zu, %.1f MiB\n", x.store.size(),
                   static_cast<double>(x.store.size() - last_progress_states) / dt,
                   static_cast<std::size_t>(x.store.size() - next), static_cast<double>(mem) / 1048576.0);
      last_progress = Clock::now();
      last_progress_states = x.store.size();
    }
    return true;
  };

  StateId next = 0;
  bool stopped = false;
  while (next < x.store.size() && !stopped) {
    if ((chunk_max > 1 || (next & 1023) == 0) && !within_limits(next)) break;

    // 1. Expand the chunk [chunk_begin, chunk_begin + count).
    const StateId chunk_begin = next;
    const std::size_t count = std::min<std::size_t>(x.store.size() - next, chunk_max);
    auto stored = [&](std::size_t i) {
      return lossless ? x.store.bytes(static_cast<StateId>(chunk_begin + i)) : x.frontier.at(i);
    };
    if (jobs > 1 && count > 1) {
      arena->execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            std::vector<Successor> scratch;
                            for (std::size_t i = r.begin(); i != r.end(); ++i)
                              expand(m, po, stored(i), chunk[i], scratch);
                          });
      });
    } else {
      for (std::size_t i = 0; i < count; ++i) expand(m, po, stored(i), chunk[i], succs);
    }

    if (limits.cycle_proviso) {  // chunk_max == 1
      Expansion& e = chunk[0];
      bool any_stored = false;
      for (std::size_t k = 0; k < e.count && !any_stored; ++k)
        any_stored = x.store.find(e.succ[k].bytes, e.succ[k].hash).has_value();
      if (e.reduced && any_stored) {
        succs.clear();
        zero_time_steps(m, e.s, succs);
        e.count = 0;
        for (const auto& sc : succs) e.push(m, sc.step, sc.state);
      }
    }

    auto stored_new = [&](std::size_t i, StateId id, bool fresh, const Candidate& c) {
      if (fresh) {
        ++chunk[i].children;
        if (!lossless) x.frontier.push(c.bytes);
      }
      if (record && !chunk[i].round) x.zero_edges.push_back({static_cast<StateId>(chunk_begin + i), id});
    };

    // 2. With jobs > 1: claim every successor in the concurrent store, then number the new ones.
    bool batched = false;
    if (jobs > 1 && count > 1) {
      cands.clear();
      owner.clear();
      for (std::size_t i = 0; i < count; ++i)
        for (std::size_t k = 0; k < chunk[i].count; ++k) {
          cands.push_back(&chunk[i].succ[k]);
          owner.push_back(static_cast<std::uint32_t>(i));
        }
      std::size_t buf = cands.capacity() * (sizeof(void*) + sizeof(std::uint32_t) + sizeof(StateStore::Claim));
      for (const auto& e : chunk) buf += e.memory_bytes();
      x.buffer_bytes = std::max(x.buffer_bytes, buf);
      if (x.store.size() + cands.size() <= max_states && x.store.prepare_batch(cands.size())) {
        claims.resize(cands.size());
        const std::function<std::string_view(std::uint32_t)> cand_bytes = [&](std::uint32_t k) {
          return std::string_view(cands[k]->bytes);
        };
        const std::function<std::uint64_t(std::uint32_t)> cand_hash = [&](std::uint32_t k) { return cands[k]->hash; };
        arena->execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cands.size(), 256),
                            [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t k = r.begin(); k != r.end(); ++k)
                                claims[k] = x.store.claim(cands[k]->bytes, cands[k]->hash,
                                                          static_cast<std::uint32_t>(k), cand_bytes, cand_hash);
                            });
        });
        for (std::size_t k = 0; k < cands.size(); ++k) {
          const Candidate& c = *cands[k];
          if (claims[k].kind == StateStore::Claim::Found) {
            stored_new(owner[k], claims[k].value, false, c);
          } else {
            const auto [id, fresh] = x.store.commit(claims[k].value, static_cast<std::uint32_t>(k), c.bytes, c.hash);
            stored_new(owner[k], id, fresh, c);
          }
        }
        batched = true;
      }
    }

    // 3. Judge the chunk's states in id order (and insert sequentially when not batched).
    std::size_t done = 0;
    for (; done < count; ++done, ++next) {
      Expansion& e = chunk[done];
      const State& s = e.s;
      bool over = false;
      if (!e.round_error.empty()) {
        stop(e.round_error);
        stopped = true;
        break;
      }
      auto add = [&](const Candidate& c) {
        ++x.transitions;
        if (batched) return;
        if (x.store.size() >= max_states) {
          // At the limit new states are not stored; an already stored one still counts as an edge.
          const auto id = x.store.find(c.bytes, c.hash);
          if (!id) over = true;
          else stored_new(done, *id, false, c);
          return;
        }
        const auto [id, fresh] = x.store.insert(c.bytes, c.hash);
        stored_new(done, id, fresh, c);
      };

      if (!e.round && e.count > 0) {
        for (std::size_t k = 0; k < e.count; ++k) {
          const Step& step = e.succ[k].step;
          if (step.kind == StepKind::Branch) x.branch_outcomes[step.proc][s.loc[step.proc]] |= step.choice == 0 ? 1 : 2;
          if (step.kind == StepKind::Send && !s.waited[step.partner])
            x.receives_before_round.emplace(step.partner, s.loc[step.partner], step.choice);
          add(e.succ[k]);
        }
      } else if (e.round) {
        ++x.rounds;
        if (!x.combos.count(e.key)) {
          x.combos.emplace(e.key, make_combination(m, s));
          x.combo_order.push_back(e.key);
        }

        std::vector<std::uint16_t> receivers, locs;
        bool only_receives = true;
        for (std::size_t p = 0; p < m.procs.size(); ++p) {
          if (s.loc[p] == kTerminated) continue;
          if (m.procs[p].locs[s.loc[p]].kind != LocKind::Receive) {
            only_receives = false;
            break;
          }
          receivers.push_back(static_cast<std::uint16_t>(p));
          locs.push_back(s.loc[p]);
        }
        if (only_receives) {
          std::vector<std::uint16_t> sig;
          for (std::size_t k = 0; k < receivers.size(); ++k) {
            sig.push_back(receivers[k]);
            sig.push_back(locs[k]);
          }
          if (idle_seen.insert(sig).second) x.idle_forever.push_back({next, receivers, locs});
        }
        add(e.succ.front());
      } else if (!all_terminated(s)) {
        ++x.deadlock_count;
        if (!x.first_deadlock) {
          x.first_deadlock = next;
          x.first_deadlock_bytes = std::string(stored(done));
        }
      }
      x.parents.push(e.children);
      for (std::size_t k = 0; k < bounded.size() && !over && !x.widen_slot; ++k) {
        const Value& v = s.slots[bounded[k]];
        if (v.is_unknown()) continue;
        value_bytes.clear();
        encode_value(v, value_bytes);
        if (distinct[k].insert(value_bytes).second && distinct[k].size() > limits.max_distinct_values) {
          x.widen_slot = bounded[k];
          stop("a variable passed the bound on distinct values");
        }
      }
      if (x.widen_slot) {
        ++next;
        ++done;
        stopped = true;
        break;
      }
      if (over) {
        stop("state limit reached (" + std::to_string(limits.max_states) + " states)", Limit::States);
        ++next;
        ++done;
        stopped = true;
        break;
      }
    }
    if (!lossless) x.frontier.pop(done);
  }
  // States never expanded (the frontier at a stop) are not judged: no deadlock is claimed for them.
  const std::size_t mem = x.memory_bytes();
  if (mem > x.peak_memory_bytes) x.peak_memory_bytes = mem;
  x.seconds = since(t0);
  return x;
}

std::optional<std::pair<std::string, std::size_t>> growing_variable(const Model& m, const Exploration& x) {
  // With hash compaction the stored states cannot be decoded.
  if (m.total_slots == 0 || x.store.size() == 0 || !x.store.lossless()) return std::nullopt;
  constexpr std::size_t kSample = 200'000;
  constexpr std::size_t kCap = 100'000;
  std::vector<std::unordered_set<std::string>> seen(m.total_slots);
  const std::size_t n = x.store.size();
  const std::size_t from = n > kSample ? n - kSample : 0;
  State s;
  std::string enc;
  for (std::size_t id = from; id < n; ++id) {
    decode_state(m, x.store.bytes(static_cast<StateId>(id)), s);
    for (std::size_t i = 0; i < m.total_slots; ++i) {
      if (s.slots[i].is_unknown() || seen[i].size() >= kCap) continue;
      enc.clear();
      encode_value(s.slots[i], enc);
      seen[i].insert(enc);
    }
  }
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0; i < m.total_slots; ++i)
    if (seen[i].size() > best_count) {
      best = i;
      best_count = seen[i].size();
    }
  // A handful of values is what a bounded counter or a few constants give; many suggest growth.
  if (best_count < 64) return std::nullopt;
  for (const auto& pm : m.procs) {
    if (best >= pm.slot_base && best < pm.slot_base + pm.data.slot_names.size())
      return std::make_pair(pm.name + "." + pm.data.slot_names[best - pm.slot_base], best_count);
  }
  return std::nullopt;
}

}  // namespace pgcd::checker
