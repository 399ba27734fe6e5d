// The tree store: a lossless compression of the visited set for wide states (many processes), in the
// spirit of LTSmin's tree database and SPIN's COLLAPSE mode.
//
// Layout. A state's canonical bytes (state.h) are one bit stream made of one contiguous part per
// process, process 0 first. Each part is a *leaf*: its bits followed by a closing 1 bit, zero padded to
// a byte, interned once (equal parts of different processes share a leaf): a part of up to 56 bits as
// the 64-bit number of those bytes (bits | 1 << length) in `short_leaves_`, a store of 8-byte keys
// whose id is the leaf id; a longer part as its bytes in `long_leaves_` (lossless; leaf id = kLong | its
// id). The P leaves of a state are the leaves of a fixed balanced binary tree (the same shape for every
// state: node(lo, hi) has children node(lo, mid) and node(mid, hi), mid = lo + (hi - lo + 1) / 2, and
// node(p, p + 1) is leaf p). Every internal node but the root is the pair (left id, right id) of its
// children's ids, interned once in `nodes_` (a store of 8-byte keys, dense 32-bit node ids; a pair is
// read by its place in the shape, so nodes at different places may share an id without ambiguity). The
// root is not interned here: its pair, packed into 64 bits (left << 32 | right), is the state's *key*,
// which the visited set (StateStore, Mode::Tree) stores as the state's 8 bytes, by state id, and looks
// up in its table of 32-bit slots (hash: key_hash). With one process the key is the leaf id.
//
// Cost. A stored state costs its 8-byte key and its table slot (StateStore: 4 bytes at load 0.64-0.8),
// plus the leaves and nodes no earlier state had, and, as in the flat store, about half a byte of
// parent link (parent_index.h): 13.5 to 15 bytes in all. States that differ from stored ones in a few
// processes share every subtree over the other processes, so in a search where each step changes one or
// two processes the new nodes per new state stay few, and on a product of independent processes the
// node count is far below the state count (a node over half the processes takes as many values as that
// half does). Measured with --no-por: fetch N=32 (33 processes, 10^7 states) 38.7 -> 13.8 bytes per
// state, turntable N=12 (13 processes) 22.1 -> 13.75; the nodes and leaves were well under a byte per
// state in both. Where the states are narrow (a few bytes) the flat Lossless store is smaller and
// faster, and the explorer keeps it: it starts flat and, at 65,536 states, builds the tree of the
// states so far and moves to it only if it takes at most 85% of the current store's bytes (explorer.cpp,
// try_store; at 1,024 states it has tried the codes layout below the same way). The leaf and node ids have 31 bits, at most 8 per state of max_states (an internal error
// beyond: far more than any search needs, since every state adds at most P - 1 nodes and P leaves and
// in practice a small fraction of one).
//
// Losslessness and soundness. Interning is injective: a leaf id names exactly one bit string (the
// closing 1 bit makes its length recoverable: the part is the bits below the highest set bit), and a
// node id exactly one pair of ids. By induction over the shape, a key determines every node and leaf id
// below it, hence every part, hence (concatenating the parts in order) the canonical bytes: unpack
// rebuilds them exactly. Conversely the key is a function of the bytes: the parts are those of the
// encoder (whose ends the explorer passes; other callers get the same ends by decoding and encoding
// again), and interning returns the id of an equal string or pair. So two states have equal keys if and
// only if their canonical bytes are equal: the visited set keyed by the key holds exactly the states the
// flat store would hold, numbered in the same insertion order, and the search (verdicts, counts,
// combinations, traces, for every -j) cannot tell the stores apart. Leaf and node ids are assigned only
// where the store is written by one thread (an insert, or the commit of a parallel batch, in candidate
// order), so they too are the same for every -j.
//
// Incremental keys. A successor differs from the state it was expanded from in the parts of the
// processes that moved. key() takes that state's unpacked tree as a reference: the parts that lie before
// the first byte in which the two streams differ, or (equal lengths) after the last one, at the same
// places as the reference's, keep their leaf ids without being looked at; each part between is compared
// with the reference's part (a short one as its leaf number); a node keeps its id unless a leaf below it
// changed, and only the ancestors of changed leaves are looked up. Lookups only (insert = false) are safe
// on any number of threads while nobody inserts; they fail (nullopt) when some part or node is not
// interned, and then no stored state equals this one (every stored state's parts and nodes are
// interned). The explorer looks up every successor's key while expanding; one without a key is new, and
// cannot equal a successor with a key either (the two would have the same parts and nodes), so a
// parallel batch claims only the keyed ones and leaves the others (Claim::Pending) to its commit, which
// in candidate order makes their keys by interning (equal ones among them then find each other), so the
// ids are those of the sequential search. With one job the lookups of a chunk run before its inserts,
// so a key may be missing only because an earlier candidate interns it later: the insert makes it then.
// The codes layout (StateStore::Mode::Codes, SPIN's COLLAPSE in spirit). There are no inner nodes:
// each part is interned per process (the process's number is interned with it: a short leaf carries it
// above its closing bit, a part of more than 48 bits is a long leaf with the number in two bytes after
// it), and a leaf's *local index* is the number of leaves of its process interned before it. A state's
// entry is the concatenation, process 0 first, of each part's local index as a prefix code (3, 5, 8,
// 12 or 36 bits: write_codes), zero padded to a byte; the visited set stores entries as the flat store
// stores bytes. Where the processes have few distinct parts next to their bits (counters, a few
// locations, values that repeat) an entry is about half the canonical bytes: relay N=10 without POR
// takes 12.1 bytes per state in all instead of 18.7 (bench/results/explorer-states.md).
//
// Losslessness of the codes layout. A local index names exactly one leaf of its process (indices are
// dense per process, assigned once, never changed), the leaf one part, and the prefix code is
// uniquely decodable with the number of parts known: read_codes recovers each index, hence each part,
// hence the canonical bytes. Conversely the entry is a function of the bytes (the parts are the
// encoder's, interning returns the leaf of an equal part of the same process), and zero padding cannot
// make two entries equal, since two different code sequences of the same number of codes differ in a
// code both have. So entries are equal exactly when the canonical bytes are, and the argument above for
// keys (same states, same ids, any -j; lookups without inserts thread-safe; a missing part means a new
// state) carries over word for word, with entries in place of keys and leaves in place of nodes.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seg_vector.h"
#include "state_store.h"

namespace pgcd::checker {

class StateTree {
 public:
  // Pairs: the balanced tree above, the entry an 8-byte key. Codes: no nodes, the entry the parts'
  // per-process codes (see the codes layout above).
  enum class Layout { Pairs, Codes };

  // `split(bytes, ends)` writes ends[p], the end bit of part p of canonical `bytes`, for each of the
  // `parts` parts (for callers that do not have the encoder's ends). `max_entries` bounds the leaf and
  // node ids.
  using Splitter = std::function<void(std::string_view, std::uint32_t*)>;
  StateTree(std::size_t parts, Splitter split, std::uint64_t max_entries, Layout layout = Layout::Pairs);

  std::size_t parts() const { return parts_; }
  Layout layout() const { return layout_; }
  // The codes layout numbers processes in 15 bits.
  static constexpr std::size_t kMaxCodesParts = 0x7FFF;

  // A state's tree, unpacked: its canonical bytes, the end bit of each part, its entry, and the id of
  // every leaf (ids[0, parts); in the codes layout each leaf's local index) and internal node below the
  // root (ids[parts + j], j in the shape's order).
  struct Unpacked {
    std::string bytes;
    std::vector<std::uint32_t> ends;
    std::vector<std::uint32_t> ids;
    std::vector<std::uint64_t> short_leaves;  // per part its short leaf (0: a long one)
    std::string entry;
  };
  // Per-thread buffers of entry().
  struct Scratch {
    std::vector<std::uint32_t> ids;
    std::vector<std::uint8_t> changed;
    std::string leaf;
  };

  // The entry of canonical `bytes` whose parts end at `ends`, into `out`. `ref`, when given, is a
  // state's unpacked tree whose unchanged subtrees are reused. insert = false: lookups only (thread-safe
  // while nobody inserts), false when a part or node is not interned; insert = true: interns what is
  // missing (always true).
  bool entry(std::string_view bytes, const std::uint32_t* ends, const Unpacked* ref, bool insert, Scratch& scratch,
             std::string& out);
  bool find_entry(std::string_view bytes, const std::uint32_t* ends, const Unpacked* ref, Scratch& scratch,
                  std::string& out) const {
    return const_cast<StateTree*>(this)->entry(bytes, ends, ref, false, scratch, out);
  }
  // The same for bytes without their ends (split first: slower).
  bool entry(std::string_view bytes, bool insert, std::string& out);
  // The hash the visited set files an entry under (Pairs: StateStore::key_hash of the key; Codes:
  // StateStore::hash of the bytes).
  std::uint64_t entry_hash(std::string_view entry) const;

  // Rebuilds the state of `entry` (thread-safe while nobody inserts).
  void unpack(std::string_view entry, Unpacked& out) const;

  std::size_t leaf_count() const { return short_leaves_.size() + long_leaves_.size(); }
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t memory_bytes() const {
    std::size_t locals = local_short_.memory_bytes() + local_long_.memory_bytes();
    for (const auto& g : globals_) locals += g.capacity() * sizeof(std::uint32_t) + sizeof g;
    return short_leaves_.memory_bytes() + long_leaves_.memory_bytes() + nodes_.memory_bytes() + locals;
  }
  // Gives back unused block space of the leaves (StateStore::shrink_to_fit).
  void shrink_to_fit() { long_leaves_.shrink_to_fit(); }

 private:
  // Internal node j of the shape: its children, each a leaf index (< parts_) or parts_ + an internal
  // node's index. Children come before parents; the root is the last.
  struct Inner {
    std::uint32_t left, right;
  };

  std::optional<std::uint32_t> leaf_id(std::string_view bytes, std::size_t part, std::size_t start, std::size_t len,
                                       bool insert, Scratch& sc);
  std::optional<std::uint32_t> node_id(const std::uint32_t* ids, std::size_t j, bool insert);
  // The codes layout: a leaf's index among its process's leaves, and the entry of the parts' local
  // indices and back.
  std::uint32_t local_of(std::uint32_t leaf) const;
  void write_codes(const std::uint32_t* locals, std::string& entry) const;
  void read_codes(std::string_view entry, std::uint32_t* locals) const;

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::size_t parts_;
  Layout layout_;
  unsigned short_bits_;  // the longest part of a short leaf
  Splitter split_;
  std::vector<Inner> inner_;
  std::vector<std::uint32_t> parent_;  // per leaf and inner node: the inner node above it (kNone: root)
  static constexpr std::uint32_t kLong = 0x80000000u;  // a leaf id in long_leaves_
  static constexpr unsigned kShortBits = 56;           // the pairs layout's short leaves
  static constexpr unsigned kCodesShortBits = 48;      // the codes layout's: the process above the
  static constexpr unsigned kCodesProcessShift = kCodesShortBits + 1;  // closing bit, from this bit
  StateStore short_leaves_;  // Keys: a part of <= short_bits_ bits, a closing 1 bit above it (codes: and
                             // the process above that)
  StateStore long_leaves_;   // Lossless: each longer part's bits and a closing 1 bit (codes: and the
                             // process in two bytes)
  StateStore nodes_;   // Keys: (left id << 32 | right id) of every internal node but the root
  // The codes layout: each leaf's local index (short and long leaves by id), each process's leaves by
  // local index.
  SegVector<std::uint32_t> local_short_, local_long_;
  std::vector<std::vector<std::uint32_t>> globals_;
};

}  // namespace pgcd::checker
