#include "explorer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <unordered_set>

#include "combinations.h"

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

  std::set<std::vector<std::uint16_t>> idle_seen;
  State s;
  std::vector<Successor> succs;
  std::string key;

  auto stop = [&](std::string why) {
    x.complete = false;
    x.stop_reason = std::move(why);
  };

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

    decode_state(m, x.store.bytes(next), s);
    succs.clear();
    zero_time_steps(m, s, succs);

    bool over = false;
    auto add = [&](const Step& step, const State& t) {
      ++x.transitions;
      bytes.clear();
      encode_state(m, t, bytes);
      if (x.store.size() >= max_states) {
        // At the limit new states are not stored; an already stored one still counts as an edge.
        if (!x.store.find(bytes)) over = true;
        return;
      }
      auto [id, fresh] = x.store.insert(bytes);
      if (fresh) x.parents.push_back({next, step});
    };

    if (!succs.empty()) {
      for (const auto& sc : succs) add(sc.step, sc.state);
    } else if (round_ready(m, s)) {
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
      add(Step{StepKind::Round, kNoProcess, kNoProcess, 0}, round_successor(m, s));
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
