// The visited set: every stored state, numbered densely in insertion order.
//
// Four modes:
//   Lossless (default): each state's canonical bytes, back to back in blocks of up to 1 MiB; a group of 16
//     consecutive states is contiguous, so one pointer per group plus a one-byte length per state
//     locates any state (lengths of 255 and more go to a side table).
//   Tree (lossless): each state is the 8-byte key of its tree (state_tree.h: the process parts of the
//     state interned as leaves, pairs of subtrees as nodes), 8 bytes per state here plus the shared
//     leaves and nodes. The bytes passed to insert, find and matches are canonical state bytes, as in
//     Lossless mode; those passed to claim and commit are the 8-byte key (StateTree::key), and the hash
//     with them key_hash(key). bytes(id, buf) rebuilds the canonical bytes from the tree.
//   Codes (lossless): each state is its entry in the codes layout of state_tree.h (per process the
//     index of its part among that process's distinct parts, as a short prefix code), stored as the
//     Lossless mode stores bytes, plus the parts. The bytes passed to insert, find and matches are
//     canonical state bytes; those passed to claim, commit, insert_entry and find_entry are entries
//     (StateTree::entry), and the hash with them StateTree::entry_hash. bytes(id) is the entry,
//     bytes(id, buf) the canonical bytes rebuilt.
//   Keys: fixed 8-byte entries (a uint64 in host order, as 8 bytes) stored as they are; the tree's
//     nodes live in such a store.
//   HashCompact (--hash-compact): only a 64-bit hash per state. Two distinct states with equal hashes
//     are taken for one, so the search is not exhaustive; for n states and a uniform hash the chance
//     that any state is omitted is at most n^2 / 2^65 (omission_bound).
// An open-addressing table (linear probing, load 0.64 to 0.8; 0.71 to 0.8 up to 2^16 slots) of 32-bit
// slots finds states: each slot holds the id + 1 in its low id_bits and some bits of the hash as a tag in
// the others, so most probes are decided without touching the state.
//
// Parallel insertion (explorer.cpp) runs in two phases over a batch of candidate states numbered
// 0..n-1 in the order a sequential search would insert them:
//   claim   (any number of threads, no other writer): each candidate finds its stored state, or marks
//           the table slot of its bytes with its own number; among equal candidates the smallest
//           number wins, by compare-and-swap, so the outcome does not depend on the schedule;
//   commit  (one thread, in candidate order): every candidate still owning its mark gets the next id
//           (which ones do may be asked first, by any number of threads: owns).
// Ids are therefore exactly those of a sequential insertion, for any number of threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "seg_vector.h"

namespace pgcd::checker {

using StateId = std::uint32_t;
class StateTree;

class StateStore {
 public:
  enum class Mode { Lossless, HashCompact, Tree, Keys, Codes };

  // `max_states` bounds the ids (it decides how many slot bits are left for the tag). Modes Tree and Codes need
  // the number of process parts of a state and a function that finds the end bit of each part of a
  // state's canonical bytes (state_tree.h).
  explicit StateStore(Mode mode = Mode::Lossless, std::uint64_t max_states = 0xFFFFFFF0ull, std::size_t parts = 0,
                      std::function<void(std::string_view, std::uint32_t*)> split = {});
  ~StateStore();
  StateStore(StateStore&&) noexcept;
  StateStore& operator=(StateStore&&) noexcept;

  static std::uint64_t hash(std::string_view bytes);
  // The hash of an 8-byte key (Tree and Keys modes), and the key as the bytes the store compares.
  static std::uint64_t key_hash(std::uint64_t key) {
    // A 64-bit finalizer (MurmurHash3's fmix64): a bijection that mixes every bit into every bit.
    key ^= key >> 33;
    key *= 0xFF51AFD7ED558CCDull;
    key ^= key >> 33;
    key *= 0xC4CEB9FE1A85EC53ull;
    return key ^ (key >> 33);
  }
  static std::string_view key_bytes(const std::uint64_t& key) {
    return {reinterpret_cast<const char*>(&key), sizeof key};
  }
  // The key of an 8-byte entry (key_bytes back; an internal error for another size).
  static std::uint64_t key_of(std::string_view entry);

  // Inserts `bytes` unless an equal state is stored; returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::string_view bytes) { return insert(bytes, hash(bytes)); }
  std::pair<StateId, bool> insert(std::string_view bytes, std::uint64_t h);
  std::optional<StateId> find(std::string_view bytes) const { return find(bytes, hash(bytes)); }
  // A hint: the table slot where a lookup of hash `h` starts will be read soon (a cache prefetch; the
  // search issues it a few states ahead so that the misses of several lookups overlap).
  // (Out of line: inlined into a loop of such hints, GCC 12 dropped the prefetches as dead code.)
  void prefetch(std::uint64_t h) const;
  void prefetch_slot(std::uint32_t slot) const;
  std::optional<StateId> find(std::string_view bytes, std::uint64_t h) const;

  bool lossless() const { return mode_ != Mode::HashCompact; }
  Mode mode() const { return mode_; }
  // The stored bytes of `id` (Lossless, Keys and Codes modes only: a view into the store).
  std::string_view bytes(StateId id) const;
  // Tree and Codes modes: the entry of `id` (StateTree::entry; a view into the store), and the table
  // operations on entries (`h`: StateTree::entry_hash of the entry).
  std::string_view entry(StateId id) const { return mode_ == Mode::Tree ? key_bytes(keys_[id]) : bytes(id); }
  std::pair<StateId, bool> insert_entry(std::string_view entry, std::uint64_t h) {
    return keyed() ? insert_key(key_of(entry)) : insert_bytes(entry, h);
  }
  std::optional<StateId> find_entry(std::string_view entry, std::uint64_t h) const {
    return keyed() ? find_key(key_of(entry)) : find_bytes(entry, h);
  }
  // The canonical bytes of `id` in any lossless mode: a view into the store, or (Tree mode) into `buf`,
  // where they are rebuilt.
  std::string_view bytes(StateId id, std::string& buf) const;
  // Tree and Codes modes: the tree (its leaves and, Tree, nodes).
  StateTree* tree() { return tree_.get(); }
  const StateTree* tree() const { return tree_.get(); }
  // Keys and Tree modes: the 8-byte key of `id`, and the raw 8-byte entry operations (no tree: `key` is what is stored).
  std::uint64_t key(StateId id) const { return keys_[id]; }
  std::pair<StateId, bool> insert_key(std::uint64_t key);
  std::optional<StateId> find_key(std::uint64_t key) const;
  // Whether `bytes` is the state stored as `id` (in hash-compact mode: has its hash).
  bool matches(StateId id, std::string_view bytes) const;
  std::size_t size() const { return size_; }

  // --- parallel insertion (see the header comment) ---
  // Prepares the table for `n` more states; false when candidate numbers would not fit in a slot
  // (then insert sequentially).
  // `par`, when given, runs body(begin, end) over a split of [0, count) on several threads: then a
  // growth of the table rehashes in parallel (compare-and-swap into the new table; where equal-home
  // states land in a run of slots does not matter to any lookup).
  using ParallelFor = std::function<void(std::size_t count, const std::function<void(std::size_t, std::size_t)>& body)>;
  bool prepare_batch(std::size_t n, const ParallelFor* par = nullptr);
  struct Claim {
    // stored already / holds a mark / beaten / (the explorer's, Tree mode) not claimed: a new state
    // whose key is made at its commit (state_tree.h)
    enum Kind : std::uint8_t { Found, Marked, Lost, Pending } kind;
    std::uint32_t value;                                    // Found: the id; Marked: the slot
  };
  // `cand_bytes(k)` and `cand_hash(k)` describe candidate k (only read for candidates with the same
  // tag). Thread-safe against other claims.
  Claim claim(std::string_view bytes, std::uint64_t h, std::uint32_t k,
              const std::function<std::string_view(std::uint32_t)>& cand_bytes,
              const std::function<std::uint64_t(std::uint32_t)>& cand_hash);
  // After all claims, before any commit (thread-safe): whether candidate k (hash `h`) still owns its
  // mark at `slot`, i.e. will be a new state.
  bool owns(std::uint32_t slot, std::uint32_t k, std::uint64_t h) const {
    return table_[slot].load(std::memory_order_relaxed) == (kMarker | tag_of(h) | k);
  }
  // Single thread, candidate order: the id of candidate k at `slot` if it still owns its mark (a new
  // state, now stored), else the id its equal, smaller candidate got.
  std::pair<StateId, bool> commit(std::uint32_t slot, std::uint32_t k, std::string_view bytes, std::uint64_t h);

  // Gives back the unused end of the last block of state bytes (the search calls it when it stops: the
  // blocks grow to 1 MiB, so up to 1 MiB is otherwise held for nothing). Appending after it stays legal.
  void shrink_to_fit();

  // Bytes held by the store (blocks, group pointers, lengths, hashes, keys, table, and the tree).
  std::size_t memory_bytes() const;

  // With hash compaction, an upper bound on the probability that a state was omitted: n^2 / 2^65.
  double omission_bound() const;

 private:
  std::uint32_t tag_of(std::uint64_t h) const {
    // The low bits: the home slot comes from the high ones.
    return static_cast<std::uint32_t>(h & ((std::uint64_t{1} << tag_bits_) - 1)) << id_bits_;
  }
  std::uint32_t id_field(std::uint32_t v) const { return v & ((1u << id_bits_) - 1); }
  std::uint32_t tag_field(std::uint32_t v) const { return v & ~kMarker & ~((1u << id_bits_) - 1); }
  bool equal(StateId id, std::string_view bytes, std::uint64_t h) const;
  StateId append(std::string_view bytes, std::uint64_t h);
  // The table operations on stored bytes or hashes (canonical bytes, an entry of Codes, a hash).
  std::pair<StateId, bool> insert_bytes(std::string_view bytes, std::uint64_t h);
  std::optional<StateId> find_bytes(std::string_view bytes, std::uint64_t h) const;
  bool keyed() const { return mode_ == Mode::Tree || mode_ == Mode::Keys; }
  bool holds_bytes() const { return mode_ == Mode::Lossless || mode_ == Mode::Codes; }
  void grow_to(std::size_t capacity, const ParallelFor* par = nullptr);

  static constexpr std::uint32_t kMarker = 0x80000000u;
  static constexpr std::size_t kBlock = std::size_t{1} << 20;

  Mode mode_;
  unsigned id_bits_ = 31, tag_bits_ = 0;
  std::size_t size_ = 0;
  // Lossless and Codes.
  std::vector<std::unique_ptr<char[]>> blocks_;
  std::vector<std::size_t> block_sizes_;
  std::size_t block_used_ = 0;
  SegVector<const char*> groups_;          // the first byte of each group of 16 states
  SegVector<std::uint8_t> lengths_;        // 255: see long_lengths_
  std::unordered_map<StateId, std::uint32_t> long_lengths_;
  // HashCompact.
  SegVector<std::uint64_t> hashes_;
  // Tree and Keys.
  SegVector<std::uint64_t> keys_;
  // Tree and Codes.
  std::unique_ptr<StateTree> tree_;
  // The table.
  // Large tables are allocated in 2 MiB pages where the system allows (transparent huge pages on
  // request): the lookups are random, and with 4 KiB pages nearly every one missed the TLB as well.
  struct FreeTable {
    void operator()(std::atomic<std::uint32_t>* p) const;
  };
  std::unique_ptr<std::atomic<std::uint32_t>[], FreeTable> table_;
  std::size_t capacity_ = 0;
  std::size_t table_bytes_ = 0;  // allocated for the table (capacity rounded up to whole pages when large)
};

}  // namespace pgcd::checker
