#include "explorer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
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
  return store.memory_bytes() + parents.capacity() * sizeof(ParentLink) + combo_bytes;
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One state's expansion, computed from its stored bytes alone (so a chunk of states can be expanded
// in parallel before the sequential pass inserts the successors in id order, exactly as a sequential
// search would: -j N explores the same states in the same order and numbers them alike).
struct Expansion {
  State s;
  bool reduced = false;  // POR used a reduced candidate
  // succ[0, count): the zero-time successors (encoded), or the round's. Entries past count keep their
  // buffers for the next state expanded into this slot.
  std::vector<std::pair<Step, std::string>> succ;
  std::size_t count = 0;
  bool round = false;  // succ[0] is the round successor

  void push(const Model& m, const Step& step, const State& t) {
    if (count == succ.size()) succ.emplace_back();
    succ[count].first = step;
    succ[count].second.clear();
    encode_state(m, t, succ[count].second);
    ++count;
  }
};

void expand(const Model& m, const PartialOrder* por, std::string_view stored, Expansion& e,
            std::vector<Successor>& scratch) {
  decode_state(m, stored, e.s);
  e.count = 0;
  e.reduced = false;
  e.round = false;
  scratch.clear();
  if (por) e.reduced = por->ample_steps(e.s, scratch);
  else zero_time_steps(m, e.s, scratch);
  for (const auto& sc : scratch) e.push(m, sc.step, sc.state);
  if (e.count == 0 && round_ready(m, e.s)) {
    e.round = true;
    e.push(m, Step{StepKind::Round, kNoProcess, kNoProcess, 0}, round_successor(m, e.s));
  }
}

}  // namespace

Exploration explore(const Model& m, const ExploreLimits& limits) {
  Exploration x;
  // State ids are 32-bit; a larger budget could not be stored anyway.
  const std::uint64_t max_states = std::min<std::uint64_t>(limits.max_states, 0xFFFFFFF0ull);
  const auto t0 = Clock::now();
  auto last_progress = t0;
  std::uint64_t last_progress_states = 0;

  std::string bytes;
  encode_state(m, initial_state(m), bytes);
  x.store.insert(bytes);
  x.parents.push_back({});

  std::optional<PartialOrder> por;
  if (limits.partial_order_reduction) por.emplace(m);

  std::set<std::vector<std::uint16_t>> idle_seen;
  std::vector<Successor> succs;
  std::string key;

  auto stop = [&](std::string why) {
    x.complete = false;
    x.stop_reason = std::move(why);
  };

  // States are expanded in chunks of consecutive ids: in parallel with jobs > 1, then consumed in id
  // order. The chunk is bounded so that the buffered successors stay small next to the store.
  // More threads than oneTBB's default concurrency (the cores available) would only be refused with a
  // warning on stderr: clamp.
  const std::size_t jobs = std::clamp<std::size_t>(
      limits.jobs, 1, static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency())));
  const std::size_t chunk_max = jobs > 1 ? 4096 : 1;
  std::vector<Expansion> chunk(chunk_max);
  std::optional<tbb::task_arena> arena;
  if (jobs > 1) arena.emplace(static_cast<int>(jobs));
  StateId chunk_begin = 0, chunk_end = 0;

  StateId next = 0;
  for (; next < x.store.size(); ++next) {
    // Limits are checked between expansions, so the statistics always describe a consistent prefix.
    if ((next & 1023) == 0) {
      const std::size_t mem = x.memory_bytes();
      if (mem > x.peak_memory_bytes) x.peak_memory_bytes = mem;
      if (mem > limits.max_memory_bytes) {
        stop("memory limit reached (--max-memory " + std::to_string(limits.max_memory_bytes >> 20) +
             " MiB)");
        break;
      }
      if (limits.time_limit_seconds > 0 && since(t0) > limits.time_limit_seconds) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", limits.time_limit_seconds);
        stop(std::string("time limit reached (--time-limit ") + buf + " s)");
        break;
      }
      if (limits.progress && since(last_progress) >= 1.0) {
        const double dt = since(last_progress);
        std::fprintf(stderr, "pgcd-mc: %zu states, %.0f states/s, frontier %zu, %.1f MiB\n",
                     x.store.size(), static_cast<double>(x.store.size() - last_progress_states) / dt,
                     static_cast<std::size_t>(x.store.size() - next), static_cast<double>(mem) / 1048576.0);
        last_progress = Clock::now();
        last_progress_states = x.store.size();
      }
    }

    if (next >= chunk_end) {
      chunk_begin = next;
      chunk_end = static_cast<StateId>(std::min<std::size_t>(x.store.size(), next + chunk_max));
      const std::size_t count = chunk_end - chunk_begin;
      const PartialOrder* po = por ? &*por : nullptr;
      if (jobs > 1 && count > 1) {
        arena->execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64),
                            [&](const tbb::blocked_range<std::size_t>& r) {
                              std::vector<Successor> scratch;
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                expand(m, po, x.store.bytes(static_cast<StateId>(chunk_begin + i)), chunk[i],
                                       scratch);
                            });
        });
      } else {
        for (std::size_t i = 0; i < count; ++i)
          expand(m, po, x.store.bytes(static_cast<StateId>(chunk_begin + i)), chunk[i], succs);
      }
    }
    Expansion& e = chunk[next - chunk_begin];
    const State& s = e.s;

    if (e.reduced && limits.cycle_proviso) {
      bool stored = false;
      for (std::size_t i = 0; i < e.count && !stored; ++i)
        stored = x.store.find(e.succ[i].second).has_value();
      if (stored) {
        succs.clear();
        zero_time_steps(m, s, succs);
        e.count = 0;
        for (const auto& sc : succs) e.push(m, sc.step, sc.state);
      }
    }

    bool over = false;
    auto add = [&](const Step& step, const std::string& b) {
      ++x.transitions;
      if (x.store.size() >= max_states) {
        // At the limit new states are not stored; an already stored one still counts as an edge.
        if (!x.store.find(b)) over = true;
        return;
      }
      auto [id, fresh] = x.store.insert(b);
      if (fresh) x.parents.push_back({next, step});
    };

    if (!e.round && e.count > 0) {
      for (std::size_t i = 0; i < e.count; ++i) add(e.succ[i].first, e.succ[i].second);
    } else if (e.round) {
      ++x.rounds;
      key.clear();
      combination_key(m, s, key);
      if (!x.combos.count(key)) {
        x.combos.emplace(key, make_combination(m, s));
        x.combo_order.push_back(key);
      }

      std::vector<std::uint16_t> receivers;
      bool only_receives = true;
      for (std::size_t p = 0; p < m.procs.size(); ++p) {
        if (s.loc[p] == kTerminated) continue;
        if (m.procs[p].locs[s.loc[p]].kind != LocKind::Receive) {
          only_receives = false;
          break;
        }
        receivers.push_back(static_cast<std::uint16_t>(p));
      }
      if (only_receives) {
        std::vector<std::uint16_t> sig;
        for (auto p : receivers) {
          sig.push_back(p);
          sig.push_back(s.loc[p]);
        }
        if (idle_seen.insert(sig).second) x.idle_forever.push_back({next, receivers});
      }
      add(e.succ.front().first, e.succ.front().second);
    } else if (!all_terminated(s)) {
      ++x.deadlock_count;
      if (!x.first_deadlock) x.first_deadlock = next;
    }
    if (over) {
      stop("state limit reached (--max-states " + std::to_string(limits.max_states) + ")");
      ++next;
      break;
    }
  }
  // States never expanded (the frontier at a stop) are not judged: no deadlock is claimed for them.
  const std::size_t mem = x.memory_bytes();
  if (mem > x.peak_memory_bytes) x.peak_memory_bytes = mem;
  x.seconds = since(t0);
  return x;
}

std::optional<std::pair<std::string, std::size_t>> growing_variable(const Model& m, const Exploration& x) {
  if (m.total_slots == 0 || x.store.size() == 0) return std::nullopt;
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
