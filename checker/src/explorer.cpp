#include "explorer.h"

#include <algorithm>
#include <atomic>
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
#include "local_chains.h"
#include "por.h"
#include "state_tree.h"
#include "pgcd/frontend/internal_error.h"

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
  Step step;  // a merged transition: its first step
  std::string bytes;
  std::uint64_t hash = 0;  // of the bytes; with a tree store, of the entry (when keyed)
  // A tree store (state_tree.h, either layout): where each process's part of the bytes ends, and the
  // entry when the lookups of expand found it (else the state is new, and its entry is made when it is
  // stored).
  std::vector<std::uint32_t> ends;
  std::string entry;
  bool keyed = false;
  // A merged transition (local_chains.h): its branch steps, each with the location it was taken at.
  bool merged = false;
  std::size_t merged_length = 0;
  std::vector<std::pair<Step, std::uint16_t>> branches;
};

// One state's expansion, computed from its stored bytes alone, so that a chunk of states can be
// expanded in parallel before their successors are inserted in the order a sequential search would.
struct Expansion {
  State s;
  bool reduced = false;  // POR used a reduced candidate
  bool proviso = false;  // the cycle proviso replaced the reduced expansion by the full one
  // succ[0, count): the zero-time successors, or the round's. Entries past count keep their buffers
  // for the next state expanded into this slot.
  std::vector<Candidate> succ;
  std::size_t count = 0;
  bool round = false;  // succ[0, count) are the round's successors (several: merged chains after it)
  std::string key;     // for a round: its combination key
  std::string round_error;  // a round is due but a duration could not be computed
  std::uint32_t children = 0;  // new states among the successors
  std::size_t mem = 0;         // memory_bytes() when last expanded in parallel
  // A tree store: the expanded state unpacked (its bytes, and the reference of its successors'
  // entries), and a successor's entry made after expand.
  StateTree::Unpacked parent;
  StateTree::Scratch scratch;
  std::string entry;

  // `tree`: the tree store's tree (either layout), looked up (not written) for the successor's entry.
  void push(const Model& m, const Step& step, const State& t, const StateTree* tree) {
    if (count == succ.size()) succ.emplace_back();
    Candidate& c = succ[count++];
    c.step = step;
    c.merged = false;
    c.merged_length = 0;
    c.branches.clear();
    c.bytes.clear();
    if (!tree) {
      encode_state(m, t, c.bytes);
      c.hash = StateStore::hash(c.bytes);
      return;
    }
    c.ends.resize(m.procs.size());
    encode_state(m, t, c.bytes, c.ends.data());
    c.keyed = tree->find_entry(c.bytes, c.ends.data(), &parent, scratch, c.entry);
    c.hash = c.keyed ? tree->entry_hash(c.entry) : 0;
  }

  std::size_t memory_bytes() const {
    std::size_t b = sizeof(*this) + succ.capacity() * sizeof(Candidate) + key.capacity() +
                    s.slots.capacity() * sizeof(Value) + (s.loc.capacity() + s.last.capacity()) * 2 +
                    parent.bytes.capacity() + (parent.ends.capacity() + parent.ids.capacity()) * 4 +
                    parent.short_leaves.capacity() * 8 + parent.entry.capacity() + entry.capacity() +
                    (scratch.ids.capacity() + 1) * 5 + scratch.leaf.capacity();
    for (const auto& c : succ)
      b += (c.bytes.capacity() > 15 ? c.bytes.capacity() : 0) + (c.entry.capacity() > 15 ? c.entry.capacity() : 0) +
           c.ends.capacity() * 4;
    return b;
  }
};

// `scratch`, `buffer` and `chains` are the caller's reusable buffers (one set per thread).
// `tree`: the tree or codes store's tree (then `stored` is e.parent.bytes), or null.
void expand(const Model& m, const PartialOrder* por, bool merge, std::string_view stored, Expansion& e,
            std::vector<Successor>& scratch, SuccessorBuffer& buffer, std::vector<ChainSuccessor>& chains,
            const StateTree* tree) {
  decode_state(m, stored, e.s);
  e.count = 0;
  e.reduced = false;
  e.proviso = false;
  e.round = false;
  e.children = 0;
  scratch.clear();
  e.round_error.clear();
  if (por && merge) {
    // Merged transitions (local_chains.h): the chains from a Local state, else each ample step, or the
    // round, followed by the chains from where it leads.
    chains.clear();
    if (merged_successors(m, *por, e.s, chains)) {
      e.reduced = true;
    } else {
      e.reduced = por->ample_steps(e.s, scratch);
      for (auto& sc : scratch)
        extend_chain(m, *por, sc.step, e.s.loc[sc.step.proc], std::move(sc.state), chains);
      if (scratch.empty() && round_ready(m, e.s)) {
        const RoundPlan plan = plan_round(m, e.s);
        if (!plan.error.empty()) {
          e.round_error = plan.error;
          return;
        }
        e.round = true;
        extend_chain(m, *por, Step{StepKind::Round, kNoProcess, kNoProcess, 0}, 0, round_successor(m, e.s, plan),
                     chains);
        e.key.clear();
        combination_key(m, e.s, plan, e.key);
      }
    }
    for (const auto& ch : chains) {
      e.push(m, ch.steps.front(), ch.state, tree);
      Candidate& c = e.succ[e.count - 1];
      c.merged = true;
      c.merged_length = ch.steps.size();
      for (std::size_t k = 0; k < ch.steps.size(); ++k)
        if (ch.steps[k].kind == StepKind::Branch) c.branches.emplace_back(ch.steps[k], ch.froms[k]);
    }
    return;
  }
  if (por) {
    e.reduced = por->ample_steps(e.s, scratch);
    for (const auto& sc : scratch) e.push(m, sc.step, sc.state, tree);
  } else {
    buffer.clear();
    zero_time_steps(m, e.s, buffer);
    for (const auto& sc : buffer) e.push(m, sc.step, sc.state, tree);
  }
  if (e.count == 0 && round_ready(m, e.s)) {
    const RoundPlan plan = plan_round(m, e.s);
    if (!plan.error.empty()) {
      e.round_error = plan.error;
      return;
    }
    e.round = true;
    e.push(m, Step{StepKind::Round, kNoProcess, kNoProcess, 0}, round_successor(m, e.s, plan), tree);
    e.key.clear();
    combination_key(m, e.s, plan, e.key);
  }
}

// The store the search starts with (explorer.h): with hash compaction the hashes; else the flat bytes,
// or the codes or tree store when asked for. With Store::Auto the search may move to one of those later
// (Search::try_store).
StateStore::Mode store_mode(const ExploreLimits& limits) {
  if (limits.hash_compact) return StateStore::Mode::HashCompact;
  switch (limits.store) {
    case ExploreLimits::Store::Tree:
      return StateStore::Mode::Tree;
    case ExploreLimits::Store::Codes:
      return StateStore::Mode::Codes;
    default:
      return StateStore::Mode::Lossless;
  }
}

// The split of canonical state bytes into their process parts (state_tree.h), for the callers of the
// tree and codes stores that do not have the encoder's ends: decoded and encoded again.
std::function<void(std::string_view, std::uint32_t*)> part_splitter(const Model& m) {
  return [&m](std::string_view b, std::uint32_t* ends) {
    State s;
    decode_state(m, b, s);
    std::string again;
    encode_state(m, s, again, ends);
    PGCD_CHECK(again == b, "a state encoding that is not canonical");
  };
}

// The breadth-first search, one chunk of states at a time in three phases: expand (the successors of
// every state of the chunk, in parallel with -j), claim (with -j, the successors inserted into the
// concurrent store, then numbered in sequential order) and judge (each state in id order: its
// transitions counted, its round's combination recorded, a deadlock noted, the limits checked).
class Search {
 public:
  Search(const Model& m, const ExploreLimits& limits)
      : m_(m),
        limits_(limits),
        max_states_(std::min<std::uint64_t>(limits.max_states, 0x7FFFFFF0ull)),
        x_(store_mode(limits), max_states_, m.procs.size(), part_splitter(m)),
        lossless_(x_.store.lossless()),
        tree_(x_.store.tree()),
        t0_(Clock::now()),
        last_progress_(t0_) {
    x_.reduced = limits.partial_order_reduction;
    // The cycle proviso compares single reduced steps with the store: it runs without merging.
    merge_ = limits.partial_order_reduction && limits.merge_local_chains && !limits.cycle_proviso;
    x_.merged = merge_;
    if (limits.partial_order_reduction) por_.emplace(m);
    x_.branch_outcomes.resize(m.procs.size());
    for (std::size_t p = 0; p < m.procs.size(); ++p) x_.branch_outcomes[p].assign(m.procs[p].locs.size(), 0);
    if (limits.max_distinct_values > 0)
      for (const auto& pm : m.procs)
        for (std::size_t i = 0; i < pm.data.bounded.size(); ++i)
          if (pm.data.bounded[i]) bounded_.push_back(pm.slot_base + i);
    distinct_.resize(bounded_.size());
    // More threads than oneTBB's default concurrency (the cores available) would only be refused with
    // a warning on stderr: clamp. The cycle proviso reads the store between two expansions: sequential.
    jobs_ = std::clamp<std::size_t>(limits.jobs, 1,
                                    static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency())));
    if (limits.cycle_proviso) jobs_ = 1;
    // The chunk is bounded so that the buffered successors stay small next to the store. One thread
    // still expands a few states ahead of the one it inserts from, so that the table lookups of their
    // successors can be prefetched (judge_chunk); the proviso needs the store between expansions.
    chunk_max_ = jobs_ > 1 ? 4096 : limits.cycle_proviso ? 1 : kSequentialChunk;
    chunk_.resize(chunk_max_);
    if (jobs_ > 1) arena_.emplace(static_cast<int>(jobs_));
  }

  Exploration run() {
    std::string bytes;
    encode_state(m_, initial_state(m_), bytes);
    x_.store.insert(bytes);
    if (!lossless_) x_.frontier.push(bytes);
    StateId next = 0;
    bool stopped = false;
    while (next < x_.store.size() && !stopped) {
      // The bars: measured at the trials, the old families' codes stores took 70-76% of the flat bytes
      // (relay, turntable, docking, docking-repaired: 38-55% fewer bytes at their ends), the narrow
      // POR-hard ones 80-88% (patrol, collect, pipeline: where they would save little and cost speed).
      if (trials_ == 0 && x_.store.size() >= kCodesTrialStates) try_store(StateStore::Mode::Codes, 78);
      if (trials_ == 1 && x_.store.size() >= kTreeTrialStates) try_store(StateStore::Mode::Tree, 85);
      // Limits: before every parallel chunk, else every 1024 states.
      if ((chunk_max_ > kSequentialChunk || next == 0 || (next >> 10) != (last_check_ >> 10)) && !within_limits(next))
        break;
      last_check_ = next;
      const StateId begin = next;
      // A parallel chunk is at most 1/64 of the states stored so far (at least 64): a batch grows the
      // table for all its candidates at once, which in a small search left it twice too large.
      const std::size_t cap =
          chunk_max_ > kSequentialChunk ? std::clamp<std::size_t>(x_.store.size() / 64, 64, chunk_max_) : chunk_max_;
      const std::size_t count = std::min<std::size_t>(x_.store.size() - next, cap);
      expand_chunk(begin, count);
      const bool batched = claim_chunk(begin, count);
      const std::size_t judged = judge_chunk(begin, count, batched, stopped);
      next += static_cast<StateId>(judged);
      if (!lossless_) x_.frontier.pop(judged);
    }
    // States never expanded (the frontier at a stop) are not judged: no deadlock is claimed for them.
    const std::size_t mem = x_.memory_bytes();
    x_.store.shrink_to_fit();  // after the peak is taken: the peak held the whole last block
    if (mem > x_.peak_memory_bytes) x_.peak_memory_bytes = mem;
    x_.seconds = since(t0_);
    return std::move(x_);
  }

 private:
  // The bytes of chunk state i; with a tree store unpacked into e.parent (the reference of its
  // successors' entries).
  std::string_view stored(StateId begin, std::size_t i, Expansion& e) const {
    if (tree_) {
      tree_->unpack(x_.store.entry(static_cast<StateId>(begin + i)), e.parent);
      return e.parent.bytes;
    }
    return lossless_ ? x_.store.bytes(static_cast<StateId>(begin + i)) : x_.frontier.at(i);
  }

  // Store::Auto, once kCodesTrialStates and then kTreeTrialStates states are stored (between two
  // chunks: no expansion refers to the store): a store of `mode` is built from the current one's states,
  // inserted in id order so that every state keeps its id, and the search goes on with it when it takes
  // at most `percent` % of the current store's bytes. The codes store pays where processes have few
  // distinct parts next to their bits, the tree where states are wide; narrow states stay flat (their
  // bytes cost less than an entry and a share of the parts, and the flat store is the fastest). The
  // choice changes the bytes held, never the search.
  void try_store(StateStore::Mode mode, std::size_t percent) {
    ++trials_;
    if (limits_.store != ExploreLimits::Store::Auto || !lossless_) return;
    if (mode == StateStore::Mode::Codes && m_.procs.size() > StateTree::kMaxCodesParts) return;
    StateStore t(mode, max_states_, m_.procs.size(), part_splitter(m_));
    std::string buf;
    for (StateId id = 0; id < x_.store.size(); ++id)
      PGCD_CHECK(t.insert(x_.store.bytes(id, buf)) == std::make_pair(id, true), "state store: a state renumbered");
    // Compared without the unused ends of their last blocks (up to 1 MiB, a lot at this size).
    x_.store.shrink_to_fit();
    t.shrink_to_fit();
    if (t.memory_bytes() * 100 > x_.store.memory_bytes() * percent) return;
    x_.store = std::move(t);
    tree_ = x_.store.tree();
  }

  void stop(std::string why, Limit limit = Limit::None) {
    x_.complete = false;
    x_.stop_reason = std::move(why);
    x_.stopped_by = limit;
  }

  // False when a limit stops the search (checked between chunks, or every 1024 states).
  bool within_limits(StateId next) {
    const std::size_t mem = x_.memory_bytes();
    if (mem > x_.peak_memory_bytes) x_.peak_memory_bytes = mem;
    if (mem > limits_.max_memory_bytes) {
      stop("memory limit reached (" + std::to_string(limits_.max_memory_bytes >> 20) + " MiB)", Limit::Memory);
      return false;
    }
    if (limits_.time_limit_seconds > 0 && since(t0_) > limits_.time_limit_seconds) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", limits_.time_limit_seconds);
      stop(std::string("time limit reached (") + buf + " s)", Limit::Time);
      return false;
    }
    if (limits_.progress && since(last_progress_) >= limits_.progress_interval_seconds) {
      const double dt = since(last_progress_);
      std::fprintf(stderr, "pgcd-mc: %zu states, %.0f states/s, frontier %zu, %.1f MiB\n", x_.store.size(),
                   static_cast<double>(x_.store.size() - last_progress_states_) / dt,
                   static_cast<std::size_t>(x_.store.size() - next), static_cast<double>(mem) / 1048576.0);
      last_progress_ = Clock::now();
      last_progress_states_ = x_.store.size();
    }
    return true;
  }

  // Phase 1: the successors of the states [begin, begin + count), from their stored bytes alone.
  void expand_chunk(StateId begin, std::size_t count) {
    const PartialOrder* po = por_ ? &*por_ : nullptr;
    if (jobs_ > 1 && count > 1) {
      arena_->execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            std::vector<Successor> scratch;
                            SuccessorBuffer buffer;
                            std::vector<ChainSuccessor> chains;
                            // The buffers' bytes kept up to date here, where the expansions are in cache.
                            std::size_t delta = 0;  // modulo 2^64: may be negative
                            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              Expansion& e = chunk_[i];
                              expand(m_, po, merge_, stored(begin, i, e), e, scratch, buffer, chains, tree_);
                              const std::size_t b = e.memory_bytes();
                              delta += b - e.mem;
                              e.mem = b;
                            }
                            chunk_bytes_.fetch_add(delta, std::memory_order_relaxed);
                          });
      });
    } else {
      for (std::size_t i = 0; i < count; ++i)
        expand(m_, po, merge_, stored(begin, i, chunk_[i]), chunk_[i], succs_, buffer_, chains_, tree_);
    }
    if (limits_.cycle_proviso) {  // chunk_max_ == 1
      Expansion& e = chunk_[0];
      bool any_stored = false;
      for (std::size_t k = 0; k < e.count && !any_stored; ++k)
        any_stored = find(e, e.succ[k]).has_value();
      if (e.reduced && any_stored) {
        succs_.clear();
        zero_time_steps(m_, e.s, succs_);
        e.count = 0;
        for (const auto& sc : succs_) e.push(m_, sc.step, sc.state, tree_);
        e.proviso = true;
      }
    }
  }

  // Candidate c of expansion e looked up, or inserted, in the store (with a tree store by its entry:
  // the one expand found, else one made now, by lookups or by interning its missing parts).
  std::optional<StateId> find(Expansion& e, const Candidate& c) {
    if (!tree_) return x_.store.find(c.bytes, c.hash);
    if (c.keyed) return x_.store.find_entry(c.entry, c.hash);
    if (!tree_->find_entry(c.bytes, c.ends.data(), &e.parent, e.scratch, e.entry)) return std::nullopt;
    return x_.store.find_entry(e.entry, tree_->entry_hash(e.entry));
  }
  std::pair<StateId, bool> insert(Expansion& e, const Candidate& c) {
    if (!tree_) return x_.store.insert(c.bytes, c.hash);
    if (c.keyed) return x_.store.insert_entry(c.entry, c.hash);
    tree_->entry(c.bytes, c.ends.data(), &e.parent, true, e.scratch, e.entry);
    return x_.store.insert_entry(e.entry, tree_->entry_hash(e.entry));
  }

  // A successor of chunk state i is stored (or was already, as `id`).
  void stored_successor(StateId begin, std::size_t i, StateId id, bool fresh, const Candidate& c) {
    if (fresh) {
      ++chunk_[i].children;
      if (!lossless_) x_.frontier.push(c.bytes);
    }
    if (limits_.record_zero_edges && !chunk_[i].round)
      x_.zero_edges.push_back({static_cast<StateId>(begin + i), id});
  }

  // Phase 2, with jobs > 1: every successor claimed in the concurrent store, then the new ones
  // numbered in the order a sequential search would give. False when the chunk is left to phase 3
  // (one thread, or the batch could pass the state limit).
  bool claim_chunk(StateId begin, std::size_t count) {
    if (jobs_ <= 1 || count <= 1) return false;
    // Candidates are numbered state by state: those of state i are first_[i], ..., first_[i + 1] - 1.
    first_.resize(count + 1);
    first_[0] = 0;
    for (std::size_t i = 0; i < count; ++i) first_[i + 1] = first_[i] + static_cast<std::uint32_t>(chunk_[i].count);
    const std::size_t n = first_[count];
    cands_.resize(n);
    claims_.resize(n);
    x_.buffer_bytes = std::max(x_.buffer_bytes, chunk_bytes_.load(std::memory_order_relaxed) +
                                                    cands_.capacity() * (sizeof(void*) + sizeof(StateStore::Claim)) +
                                                    first_.capacity() * sizeof(std::uint32_t));
    const StateStore::ParallelFor par = [&](std::size_t c, const std::function<void(std::size_t, std::size_t)>& body) {
      arena_->execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, c, 1),
                          [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
      });
    };
    if (x_.store.size() + n > max_states_ || !x_.store.prepare_batch(n, &par)) return false;
    const std::function<std::string_view(std::uint32_t)> cand_bytes = [&](std::uint32_t k) {
      return std::string_view(tree_ ? cands_[k]->entry : cands_[k]->bytes);
    };
    const std::function<std::uint64_t(std::uint32_t)> cand_hash = [&](std::uint32_t k) { return cands_[k]->hash; };
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        // A candidate's pointer is written before its claim can make it visible to others.
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          for (std::size_t j = 0; j < chunk_[i].count; ++j) cands_[first_[i] + j] = &chunk_[i].succ[j];
        const std::size_t kb = first_[r.begin()], ke = first_[r.end()];
        // The slots a few candidates ahead are prefetched (as in judge_chunk).
        for (std::size_t k = kb; k != ke && k < kb + kPrefetchCands; ++k) x_.store.prefetch(cands_[k]->hash);
        for (std::size_t k = kb; k != ke; ++k) {
          if (k + kPrefetchCands < ke) x_.store.prefetch(cands_[k + kPrefetchCands]->hash);
          const Candidate& c = *cands_[k];
          if (tree_ && !c.keyed) {
            // A part or node of it is not interned: a new state, numbered in the commit below.
            claims_[k] = {StateStore::Claim::Pending, 0};
            continue;
          }
          claims_[k] = x_.store.claim(tree_ ? c.entry : c.bytes, c.hash,
                                      static_cast<std::uint32_t>(k), cand_bytes, cand_hash);
        }
      });
    });
    if (!lossless_ || limits_.record_zero_edges || tree_) {
      // The frontier and the zero-time edges are appended in candidate order: all in one pass. With the
      // tree store the pending candidates (new states whose keys are made now, interning their parts and
      // nodes in candidate order) are inserted in the same pass, so their ids are the sequential ones.
      for (std::size_t i = 0; i < count; ++i)
        for (std::size_t k = first_[i]; k < first_[i + 1]; ++k) {
          if (k + kPrefetchCands < n && claims_[k + kPrefetchCands].kind == StateStore::Claim::Marked)
            x_.store.prefetch_slot(claims_[k + kPrefetchCands].value);
          const Candidate& c = *cands_[k];
          if (claims_[k].kind == StateStore::Claim::Found) {
            stored_successor(begin, i, claims_[k].value, false, c);
          } else if (claims_[k].kind == StateStore::Claim::Pending) {
            const auto [id, fresh] = insert(chunk_[i], c);
            stored_successor(begin, i, id, fresh, c);
          } else {
            const auto [id, fresh] =
                x_.store.commit(claims_[k].value, static_cast<std::uint32_t>(k),
                                tree_ ? c.entry : c.bytes, c.hash);
            stored_successor(begin, i, id, fresh, c);
          }
        }
      return true;
    }
    // Only the new states need the one thread: which candidates still own their mark is settled in
    // parallel (the beaten ones become Lost), and so are the new children of each state.
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          std::uint32_t children = 0;
          for (std::size_t k = first_[i]; k < first_[i + 1]; ++k) {
            StateStore::Claim& cl = claims_[k];
            if (cl.kind != StateStore::Claim::Marked) continue;
            if (x_.store.owns(cl.value, static_cast<std::uint32_t>(k), cands_[k]->hash)) ++children;
            else cl.kind = StateStore::Claim::Lost;
          }
          chunk_[i].children = children;
        }
      });
    });
    for (std::size_t k = 0; k < n; ++k) {
      // The slot a commit reads, a few candidates ahead (the claims wrote it, perhaps on another core).
      if (k + kPrefetchCands < n && claims_[k + kPrefetchCands].kind == StateStore::Claim::Marked)
        x_.store.prefetch_slot(claims_[k + kPrefetchCands].value);
      if (claims_[k].kind != StateStore::Claim::Marked) continue;
      const Candidate& c = *cands_[k];
      x_.store.commit(claims_[k].value, static_cast<std::uint32_t>(k), c.bytes, c.hash);
    }
    return true;
  }

  // A round from a state where every process still running waits in a receive: remembered once per
  // set of receive locations (the idle-forever check).
  void note_idle(StateId id, const State& s) {
    std::vector<std::uint16_t> receivers, locs;
    for (std::size_t p = 0; p < m_.procs.size(); ++p) {
      if (s.loc[p] == kTerminated) continue;
      if (m_.procs[p].locs[s.loc[p]].kind != LocKind::Receive) return;
      receivers.push_back(static_cast<std::uint16_t>(p));
      locs.push_back(s.loc[p]);
    }
    std::vector<std::uint16_t> sig;
    for (std::size_t k = 0; k < receivers.size(); ++k) {
      sig.push_back(receivers[k]);
      sig.push_back(locs[k]);
    }
    if (idle_seen_.insert(sig).second) x_.idle_forever.push_back({id, receivers, locs});
  }

  // True when state s makes a bounded variable pass its bound on distinct values.
  bool passes_value_bound(const State& s) {
    for (std::size_t k = 0; k < bounded_.size(); ++k) {
      const Value& v = s.slots[bounded_[k]];
      if (v.is_unknown()) continue;
      value_bytes_.clear();
      encode_value(v, value_bytes_);
      if (distinct_[k].insert(value_bytes_).second && distinct_[k].size() > limits_.max_distinct_values) {
        x_.widen_slot = bounded_[k];
        return true;
      }
    }
    return false;
  }

  // Phase 3: the chunk's states judged in id order (and their successors inserted here when phase 2
  // did not). Returns how many were judged; sets `stopped` when a limit or an error ends the search.
  std::size_t judge_chunk(StateId begin, std::size_t count, bool batched, bool& stopped) {
    // Sequential insertion: the table slots of the successors of the states kPrefetchAhead ahead are
    // prefetched, so that their cache misses overlap with the work on this state.
    auto prefetch = [&](std::size_t i) {
      if (batched || i >= count) return;
      const Expansion& e = chunk_[i];
      for (std::size_t k = 0; k < e.count; ++k) x_.store.prefetch(e.succ[k].hash);
    };
    for (std::size_t i = 0; i < kPrefetchAhead; ++i) prefetch(i);
    for (std::size_t done = 0; done < count; ++done) {
      prefetch(done + kPrefetchAhead);
      const StateId id = static_cast<StateId>(begin + done);
      Expansion& e = chunk_[done];
      const State& s = e.s;
      bool over = false;
      if (!e.round_error.empty()) {
        stop(e.round_error);
        stopped = true;
        return done;
      }
      auto add = [&](const Candidate& c) {
        ++x_.transitions;
        if (batched) return;
        if (x_.store.size() >= max_states_) {
          // At the limit new states are not stored; an already stored one still counts as an edge.
          const auto found = find(e, c);
          if (!found) over = true;
          else stored_successor(begin, done, *found, false, c);
          return;
        }
        const auto [to, fresh] = insert(e, c);
        stored_successor(begin, done, to, fresh, c);
      };

      // A merged transition's branch steps (local_chains.h), each at the location it was taken at.
      auto merged_branches = [&](const Candidate& c) {
        for (const auto& [b, from] : c.branches) x_.branch_outcomes[b.proc][from] |= b.choice == 0 ? 1 : 2;
        ++x_.origins.merged_edges;
        x_.origins.merged_steps += c.merged_length;
      };
      if (!e.round && e.count > 0) {
        for (std::size_t k = 0; k < e.count; ++k) {
          const Step& step = e.succ[k].step;
          if (e.succ[k].merged) merged_branches(e.succ[k]);
          else if (step.kind == StepKind::Branch) x_.branch_outcomes[step.proc][s.loc[step.proc]] |= step.choice == 0 ? 1 : 2;
          if (step.kind == StepKind::Send && !s.waited[step.partner])
            x_.receives_before_round.emplace(step.partner, s.loc[step.partner], step.choice);
          add(e.succ[k]);
        }
      } else if (e.round) {
        ++x_.rounds;
        if (!x_.combos.count(e.key)) {
          x_.combos.emplace(e.key, make_combination(m_, s));
          x_.combo_order.push_back(e.key);
        }
        note_idle(id, s);
        // With merging, one round may lead into several chains (the branches after it).
        for (std::size_t k = 0; k < e.count; ++k) {
          if (e.succ[k].merged) merged_branches(e.succ[k]);
          add(e.succ[k]);
        }
      } else if (!all_terminated(s)) {
        ++x_.deadlock_count;
        if (!x_.first_deadlock) {
          x_.first_deadlock = id;
          x_.first_deadlock_bytes =
              tree_ ? e.parent.bytes : std::string(lossless_ ? x_.store.bytes(id) : x_.frontier.at(done));
          if (limits_.stop_at_first_deadlock) {
            x_.parents.push(e.children);
            stop("stopped at the first deadlock");
            stopped = true;
            return done + 1;
          }
        }
      }
      steps_.clear();
      for (std::size_t k = 0; k < e.count; ++k) steps_.push_back(e.succ[k].step);
      x_.origins.count(m_, s, steps_.data(), steps_.size(), e.proviso);
      x_.parents.push(e.children);
      if (!over && !x_.widen_slot && passes_value_bound(s)) stop("a variable passed the bound on distinct values");
      if (x_.widen_slot) {
        stopped = true;
        return done + 1;
      }
      if (over) {
        stop("state limit reached (" + std::to_string(limits_.max_states) + " states)", Limit::States);
        stopped = true;
        return done + 1;
      }
    }
    return count;
  }

  const Model& m_;
  const ExploreLimits& limits_;
  const std::uint64_t max_states_;  // state ids are below 2^31 (the store keeps a bit for marks)
  Exploration x_;
  const bool lossless_;
  StateTree* tree_ = nullptr;  // the tree store's tree (either layout), or null
  int trials_ = 0;             // the stores try_store has tried
  static constexpr std::size_t kCodesTrialStates = std::size_t{1} << 10;
  static constexpr std::size_t kTreeTrialStates = std::size_t{1} << 16;
  const Clock::time_point t0_;
  Clock::time_point last_progress_;
  std::uint64_t last_progress_states_ = 0;
  std::optional<PartialOrder> por_;
  std::set<std::vector<std::uint16_t>> idle_seen_;
  std::vector<Successor> succs_;
  SuccessorBuffer buffer_;  // the successors of a --no-por expansion (sequential search)
  std::vector<Step> steps_;  // a state's steps, for StateOrigins
  std::vector<ChainSuccessor> chains_;
  bool merge_ = false;  // merge chains of local steps (local_chains.h)
  std::vector<std::size_t> bounded_;  // the bounded slots, and the distinct values (encoded) of each
  std::vector<std::unordered_set<std::string>> distinct_;
  std::string value_bytes_;
  static constexpr std::size_t kSequentialChunk = 16;
  static constexpr std::size_t kPrefetchAhead = 2;
  static constexpr std::size_t kPrefetchCands = 8;
  std::size_t jobs_ = 1;
  std::size_t chunk_max_ = 1;
  StateId last_check_ = 0;  // where the limits were last checked
  std::vector<Expansion> chunk_;
  std::optional<tbb::task_arena> arena_;
  std::vector<const Candidate*> cands_;  // a chunk's successors in sequential insertion order
  std::vector<std::uint32_t> first_;     // the number of the first candidate of each chunk state
  std::atomic<std::size_t> chunk_bytes_{0};  // the sum of the chunk's Expansion::mem
  std::vector<StateStore::Claim> claims_;
};

}  // namespace

Exploration explore(const Model& m, const ExploreLimits& limits) { return Search(m, limits).run(); }

std::optional<std::pair<std::string, std::size_t>> growing_variable(const Model& m, const Exploration& x) {
  // With hash compaction the stored states cannot be decoded.
  if (m.total_slots == 0 || x.store.size() == 0 || !x.store.lossless()) return std::nullopt;
  constexpr std::size_t kSample = 200'000;
  constexpr std::size_t kCap = 100'000;
  std::vector<std::unordered_set<std::string>> seen(m.total_slots);
  const std::size_t n = x.store.size();
  const std::size_t from = n > kSample ? n - kSample : 0;
  State s;
  std::string enc, buf;
  for (std::size_t id = from; id < n; ++id) {
    decode_state(m, x.store.bytes(static_cast<StateId>(id), buf), s);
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
