// Breadth-first exploration of the product of the processes' automata (SEMANTICS.md §3).
//
// States are numbered in BFS order, so the frontier is the id range [expanded, size) and the parent
// link of each state gives a shortest path from the initial state in the explored graph: every
// deadlock found is reported with a shortest trace (with POR: shortest among the reduced paths).
// Exploration always runs to completion (or to a limit) so that the combination set is complete; the
// verdict is chosen afterwards (check.cpp).
//
// Successors: the enabled zero-time steps; only when there is none, the round (if every
// non-terminated process is at a motion point). A state with neither, where some process has not
// terminated, is a deadlock.
//
// Partial-order reduction (por.h): with ExploreLimits::partial_order_reduction the "all
// zero-time steps" call is replaced by an ample set (PartialOrder::ample_steps); rounds stay global and
// are unaffected, so the combination set is preserved (the argument is in por.h). With POR, traces stay
// valid but need not be the shortest.
//
// Parallel search (ExploreLimits::jobs > 1, oneTBB): chunks of up to 4096 consecutive frontier states
// are expanded (decode, successors, encode, hash) by a work-stealing parallel_for; then their
// successors are claimed in the concurrent visited set by all threads at once (state_store.h: lock-free
// compare-and-swap on the table slots, the smallest candidate number winning among equal states); all
// threads then settle which candidates won (the new states, and so each state's new children), and one
// thread gives only the winners their ids in candidate order and judges the chunk's states. So ids,
// parent links, counts, traces and combinations are exactly those of the sequential search for every
// number of jobs; only the order in which the work is done differs. A chunk that would cross the state
// limit, or a search with the cycle proviso (which reads the store between two expansions), runs the
// sequential insertion instead. One job expands chunks of 16 states the same way (without the claim
// phase), so that the table slots of the next states' successors can be prefetched while it inserts
// those of the current one (the lookups are cache misses: a third of the time of a large search).
//
// Storage: the store keeps bit-packed state bytes (state.h), or for wide states their trees
// (state_tree.h: each state an 8-byte key over shared, interned process parts; a search starts flat
// and moves to the tree at 65,536 states when the tree is then at most 85% of the flat bytes), or, with
// hash compaction, only a 64-bit hash per state plus the frontier's bytes; parent links cost about half
// a byte per state (parent_index.h) and traces replay the steps (trace.cpp). Memory limits count the
// store, the links, the combinations and the chunk buffers.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <limits>
#include <vector>

#include "frontier_queue.h"
#include "model.h"
#include "parent_index.h"
#include "seg_vector.h"
#include "pgcd/checker/check_result.h"
#include "state.h"
#include "state_origins.h"
#include "state_store.h"
#include "transitions.h"

namespace pgcd::checker {

// The search's own limits, built from CheckOptions by check.cpp (where the defaults are). Left at
// these values a search has no limit and no reduction: what the unit tests of the explorer want.
struct ExploreLimits {
  std::uint64_t max_states = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t max_memory_bytes = std::numeric_limits<std::uint64_t>::max();
  double time_limit_seconds = 0.0;  // 0: none
  bool progress = false;
  double progress_interval_seconds = 1.0;
  bool partial_order_reduction = false;  // expand ample sets of zero-time steps (por.h)
  bool merge_local_chains = false;       // with POR: store states only at the ends of merged chains of
                                         // local steps (local_chains.h)
  bool stop_at_first_deadlock = false;   // end the search once a deadlock is found (for its trace only:
                                         // the rest of the result is then incomplete)
  bool cycle_proviso = false;            // with POR: expand fully when a reduced expansion reaches a
                                         // stored state (not needed for soundness, see por.h)
  unsigned jobs = 1;  // threads that expand chunks of the frontier; the result does not depend on it
  bool hash_compact = false;       // store 64-bit hashes only (state_store.h): not exhaustive
  // Without hash compaction: the flat store of state bytes, the codes store or the tree store
  // (state_store.h, state_tree.h), or (Auto) the flat store, moved to the codes store once 1,024 states
  // are stored if it then takes at most 78% of the flat bytes, and to the tree once 65,536 are if that
  // takes at most 85% of the store's bytes then (explorer.cpp, try_store). Each gives the same search.
  enum class Store { Auto, Flat, Codes, Tree } store = Store::Auto;
  // Bounded variables (data_analysis.h): the search stops (Exploration::widen_slot) as soon as one of
  // them has taken more than this many distinct values in the states expanded; 0: no bound.
  std::size_t max_distinct_values = 0;
  bool record_zero_edges = false;  // with hash_compact: keep the explored zero-time edges between
                                   // stored states, which find_zeno then searches (it cannot decode)
};

// A state in which every process still running waits in a receive and nothing else can happen: the
// rounds from here only run waiting motions, forever.
struct IdleForever {
  StateId state = 0;
  std::vector<std::uint16_t> receivers;  // the waiting processes
  std::vector<std::uint16_t> locs;       // their locations (the receives), parallel to receivers
};

struct Exploration {
  explicit Exploration(StateStore::Mode mode = StateStore::Mode::Lossless,
                       std::uint64_t max_states = 0xFFFFFFF0ull, std::size_t parts = 0,
                       std::function<void(std::string_view, std::uint32_t*)> split = {})
      : store(mode, max_states, parts, std::move(split)) {}

  StateStore store;
  ParentIndex parents;              // BFS parent of every stored state but the initial one
  bool reduced = false;             // partial-order reduction was used (traces replay ample sets)
  bool merged = false;              // the edges are merged chains of local steps (local_chains.h)
  FrontierQueue frontier;           // hash-compact only: bytes of the states not yet expanded
  SegVector<std::pair<StateId, StateId>> zero_edges;  // record_zero_edges: (from, to)
  std::string first_deadlock_bytes;                   // the state first_deadlock names
  std::size_t buffer_bytes = 0;                       // the chunk buffers at their largest
  std::uint64_t transitions = 0;
  std::uint64_t rounds = 0;
  std::uint64_t deadlock_count = 0;
  std::optional<StateId> first_deadlock;      // the first in BFS order: a shortest trace
  std::vector<IdleForever> idle_forever;      // one per distinct set of waiting receive locations
  std::map<std::string, Combination> combos;  // by combination_key
  std::vector<std::string> combo_order;       // the keys, in the order they were first met
  // [process][location] of each branch: bit 0 its true branch was taken from a reachable state, bit 1
  // its false branch. The VCs follow only the paths the search found (SEMANTICS §5). A branch step is
  // local to its process, so a reduced search takes it from the same local state as a full one (it
  // stays enabled until it fires: no round, deadlock or cycle passes it, the proviso guarding cycles).
  std::vector<std::vector<std::uint8_t>> branch_outcomes;
  // Receives that fired before their process had waited a round there (State::waited): (process,
  // receive location, case).
  std::set<std::tuple<std::uint16_t, std::uint16_t, std::uint16_t>> receives_before_round;
  bool complete = true;                       // false: a limit stopped the search
  std::string stop_reason;                    // which limit, when !complete
  Limit stopped_by = Limit::None;             // the limit among CheckOptions' that stopped it, if one did
  // The global slot of the bounded variable that passed ExploreLimits::max_distinct_values (then
  // !complete): the caller starts again with it untracked.
  std::optional<std::size_t> widen_slot;
  std::uint64_t peak_memory_bytes = 0;
  double seconds = 0.0;
  StateOrigins origins;  // what each expanded state was expanded by (state_origins.h)

  std::size_t memory_bytes() const;
};

Exploration explore(const Model& m, const ExploreLimits& limits);

// The tracked variable with the most distinct values among the most recently stored states, if it
// took many (a hint for a search that hit a limit): "process.variable" and the count.
std::optional<std::pair<std::string, std::size_t>> growing_variable(const Model& m, const Exploration& x);

}  // namespace pgcd::checker
