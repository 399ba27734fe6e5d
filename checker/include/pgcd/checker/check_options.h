// What the communication check is asked to do: the one place where each option and its default is
// written. The command line binds its flags to these members; the explorer's own limits are built
// from them (check.cpp), and every CheckResult records the options it was made with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pgcd::checker {

enum class DataSemantics {
  Tracked,   // default: exactly tracked locals decide conditions (SEMANTICS §3 "Data")
  Abstract,  // every condition except literal true/false is nondeterministic (the paper's abstraction)
};

struct CheckOptions {
  DataSemantics data = DataSemantics::Tracked;
  std::uint64_t max_states = 10'000'000;  // stored states before the search stops (verdict unknown)
  std::uint64_t max_memory_mib = 8192;    // memory before the search stops (verdict unknown)
  double time_limit_seconds = 0.0;        // 0: none
  bool progress = false;                  // print a progress line on stderr every progress_interval_seconds
  double progress_interval_seconds = 1.0;
  // SEMANTICS §3: a tracked variable that reaches no condition, only motion arguments and payloads,
  // and takes more than this many distinct values is untracked (its motion arguments and payloads
  // become unknown; a "state-widened" warning names it). 0: never.
  std::size_t max_distinct_values = 32;
  // Partial-order reduction over zero-time steps (explorer's por.h): the same verdict, deadlocks and
  // combination set with fewer states; traces stay valid but need not be the shortest.
  bool partial_order_reduction = true;
  // Threads expanding the frontier and inserting into the concurrent visited set (oneTBB); new states
  // still get the ids of the sequential order, so every result (states, verdict, trace, combinations)
  // is identical for every value.
  unsigned jobs = 1;
  static constexpr unsigned kMaxJobs = 256;
  // Hash compaction: store a 64-bit hash per state instead of its bytes. Not exhaustive: two states
  // with equal hashes are taken for one; the result says so (CheckResult::exhaustive) and bounds the
  // probability (CheckResult::omission_probability). Deadlock and Zeno traces stay concrete.
  bool hash_compact = false;
  // Without hash compaction, how states are stored (lossless either way, and the same search: states,
  // ids, verdict, trace and combinations do not depend on it): the flat bytes; Codes, each state a short
  // code per process over that process's interned parts; Tree, each state an 8-byte key over interned
  // process parts and pairs of them (the explorer's state_tree.h). Auto starts flat, moves to Codes at
  // 1,024 states if that takes at most 78% of the flat bytes, and to Tree at 65,536 states if that takes
  // at most 85% of the bytes then. --store on the command line.
  enum class Store { Auto, Flat, Codes, Tree };
  Store store = Store::Auto;
  // A store's name as --store and the JSON spell it ("auto", "flat", "codes", "tree"), and back (nullopt
  // for any other name).
  static const char* store_name(Store s);
  static std::optional<Store> store_named(std::string_view name);

  // True when the options can be used; otherwise false, with the reason in `why` (if given).
  bool is_valid(std::string* why = nullptr) const;
};

}  // namespace pgcd::checker
