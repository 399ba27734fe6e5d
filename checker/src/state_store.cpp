#include "state_store.h"
#include "state_tree.h"
#include "pgcd/frontend/internal_error.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#include <sys/mman.h>

namespace pgcd::checker {

namespace {
constexpr std::size_t kMinCapacity = 64;  // small searches stay small: the table grows gradually (grown)
// Load factor 0.8: linear probing stays short because the tag settles most occupied slots at once.
bool over_load(std::size_t n, std::size_t capacity) { return n * 5 > capacity * 4; }
// Capacities need not be powers of two: the home slot is the high half of hash * capacity, and the
// table grows by 1.125 or 1.25, so the load stays between 0.71 or 0.64 and 0.8 (fewer bytes per state
// than doubling).
__extension__ using u128 = unsigned __int128;
std::size_t home(std::uint64_t h, std::size_t capacity) {
  return static_cast<std::size_t>((static_cast<u128>(h) * capacity) >> 64);
}
// Tables of up to 2^16 slots (256 KiB: they stay in the caches, so a rehash is cheap) grow by an
// eighth, which keeps their load between 0.71 and 0.8 (a small search holds up to 0.6 byte per state
// less); larger ones by a quarter, which rehashes half as often.
std::size_t grown(std::size_t capacity) { return capacity + (capacity <= (std::size_t{1} << 16) ? capacity / 8 : capacity / 4); }

// A zeroed table of `capacity` slots and the bytes allocated for it: from 8 MiB on, in whole 2 MiB
// pages, advised as huge pages (a hint: without transparent huge pages it is an ordinary allocation).
std::atomic<std::uint32_t>* allocate_table(std::size_t capacity, std::size_t& bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  bytes = capacity * sizeof(std::uint32_t);
  void* mem = nullptr;
  if (bytes >= 4 * kHuge) {
    bytes = (bytes + kHuge - 1) / kHuge * kHuge;
    mem = std::aligned_alloc(kHuge, bytes);
    if (mem) madvise(mem, bytes, MADV_HUGEPAGE);
  } else {
    mem = std::malloc(bytes);
  }
  if (!mem) throw std::bad_alloc();
  auto* t = static_cast<std::atomic<std::uint32_t>*>(mem);
  for (std::size_t i = 0; i < capacity; ++i) new (&t[i]) std::atomic<std::uint32_t>(0);
  return t;
}

}  // namespace

// A state of Keys or Tree mode: its 8-byte key.
std::uint64_t StateStore::key_of(std::string_view b) {
  std::uint64_t k;
  PGCD_CHECK(b.size() == sizeof k, "state store: a key of another size");
  std::memcpy(&k, b.data(), sizeof k);
  return k;
}

void StateStore::FreeTable::operator()(std::atomic<std::uint32_t>* p) const { std::free(p); }

StateStore::StateStore(Mode mode, std::uint64_t max_states, std::size_t parts,
                       std::function<void(std::string_view, std::uint32_t*)> split)
    : mode_(mode) {
  // Ids + 1 up to max_states + 1 (and batch candidate numbers) must fit; the rest of 31 bits is tag.
  id_bits_ = std::clamp<unsigned>(static_cast<unsigned>(std::bit_width(max_states + 1)), 20, 31);
  tag_bits_ = 31 - id_bits_;
  if (mode_ == Mode::Tree || mode_ == Mode::Codes) {
    // Leaves and nodes: at most a few per state in any search seen; their ids have 31 bits at most.
    const std::uint64_t entries = std::min<std::uint64_t>(0x7FFFFFF0ull, 8 * std::min<std::uint64_t>(max_states, 0x7FFFFFF0ull) + 4096);
    tree_ = std::make_unique<StateTree>(parts, std::move(split), entries,
                                        mode_ == Mode::Codes ? StateTree::Layout::Codes : StateTree::Layout::Pairs);
  }
  grow_to(kMinCapacity);
}

StateStore::~StateStore() = default;
StateStore::StateStore(StateStore&&) noexcept = default;
StateStore& StateStore::operator=(StateStore&&) noexcept = default;

std::uint64_t StateStore::hash(std::string_view b) {
  // 64-bit multiply-xorshift over 8-byte words; states are short, so this is cheap and mixes well.
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ b.size();
  std::size_t i = 0;
  for (; i + 8 <= b.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, b.data() + i, 8);
    h = (h ^ w) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  std::uint64_t w = 0;
  if (i < b.size()) std::memcpy(&w, b.data() + i, b.size() - i);
  h = (h ^ w) * 0x94D049BB133111EBull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 32);
}

std::string_view StateStore::bytes(StateId id) const {
  PGCD_CHECK(mode_ != Mode::Tree && mode_ != Mode::HashCompact, "state store: bytes(id) of a tree or of hashes");
  if (keyed()) return key_bytes(keys_[id]);
  auto len = [&](StateId j) -> std::size_t {
    const std::uint8_t l = lengths_[j];
    return l == 255 ? long_lengths_.at(j) : l;
  };
  // A group's 16 lengths lie in one segment of lengths_ (segments hold a multiple of 16): one lookup.
  static_assert(decltype(lengths_)::kSegment % 16 == 0 && decltype(lengths_)::kFirst % 16 == 0);
  const StateId first = id & ~StateId{15};
  const std::uint8_t* l = &lengths_[first];
  const char* p = groups_[id >> 4];
  for (StateId j = 0; j < (id & 15); ++j) p += l[j] == 255 ? long_lengths_.at(first + j) : l[j];
  return {p, len(id)};
}

std::string_view StateStore::bytes(StateId id, std::string& buf) const {
  if (!tree_) return bytes(id);
  StateTree::Unpacked u;
  tree_->unpack(entry(id), u);
  buf = std::move(u.bytes);
  return buf;
}

bool StateStore::equal(StateId id, std::string_view b, std::uint64_t h) const {
  if (keyed()) return std::memcmp(&keys_[id], b.data(), sizeof(std::uint64_t)) == 0;
  return holds_bytes() ? bytes(id) == b : hashes_[id] == h;
}

bool StateStore::matches(StateId id, std::string_view b) const {
  if (tree_) {
    std::string buf;
    return bytes(id, buf) == b;
  }
  return equal(id, b, hash(b));
}

StateId StateStore::append(std::string_view b, std::uint64_t h) {
  const auto id = static_cast<StateId>(size_);
  if (keyed()) {
    std::uint64_t k;
    std::memcpy(&k, b.data(), sizeof k);
    keys_.push_back(k);
  } else if (holds_bytes()) {
    const bool group_start = (id & 15) == 0;
    const char* group = group_start ? nullptr : groups_[id >> 4];
    if (blocks_.empty() || block_used_ + b.size() > block_sizes_.back()) {
      // A group never straddles blocks: the states of the group so far move to the new block (a few
      // wasted bytes at the end of the old one).
      const std::size_t carried = group ? static_cast<std::size_t>(blocks_.back().get() + block_used_ - group) : 0;
      // Blocks double from 4 KiB to 1 MiB: small searches stay small, large ones waste little.
      const std::size_t size =
          std::max(std::min(kBlock, std::size_t{4096} << std::min<std::size_t>(blocks_.size(), 8)),
                   2 * (carried + b.size()));
      blocks_.push_back(std::make_unique_for_overwrite<char[]>(size));
      block_sizes_.push_back(size);
      if (carried) std::memcpy(blocks_.back().get(), group, carried);
      block_used_ = carried;
      if (group) groups_[id >> 4] = blocks_.back().get();
    }
    char* dst = blocks_.back().get() + block_used_;
    if (group_start) groups_.push_back(dst);
    if (!b.empty()) std::memcpy(dst, b.data(), b.size());
    block_used_ += b.size();
    lengths_.push_back(static_cast<std::uint8_t>(std::min<std::size_t>(b.size(), 255)));
    if (b.size() >= 255) long_lengths_.emplace(id, static_cast<std::uint32_t>(b.size()));
  } else {
    hashes_.push_back(h);
  }
  ++size_;
  return id;
}

std::pair<StateId, bool> StateStore::insert(std::string_view b, std::uint64_t h) {
  if (tree_) {
    std::string e;
    tree_->entry(b, true, e);
    return insert_entry(e, tree_->entry_hash(e));
  }
  if (mode_ == Mode::Keys) return insert_key(key_of(b));
  return insert_bytes(b, h);
}

std::optional<StateId> StateStore::find(std::string_view b, std::uint64_t h) const {
  if (tree_) {
    std::string e;
    if (!tree_->entry(b, false, e)) return std::nullopt;
    return find_entry(e, tree_->entry_hash(e));
  }
  if (mode_ == Mode::Keys) return find_key(key_of(b));
  return find_bytes(b, h);
}

// insert_bytes and find_bytes for 8-byte keys, comparing the keys directly.
std::pair<StateId, bool> StateStore::insert_key(std::uint64_t key) {
  const std::uint64_t h = key_hash(key);
  const std::uint32_t tag = tag_of(h);
  std::size_t i = home(h, capacity_);
  for (;; i = i + 1 == capacity_ ? 0 : i + 1) {
    const std::uint32_t v = table_[i].load(std::memory_order_relaxed);
    if (v == 0) break;
    if (!(v & kMarker) && tag_field(v) == tag && keys_[id_field(v) - 1] == key) return {id_field(v) - 1, false};
  }
  PGCD_CHECK(size_ + 2 < (std::size_t{1} << id_bits_), "state store: more states than its ids can number");
  const auto id = static_cast<StateId>(size_);
  keys_.push_back(key);
  ++size_;
  table_[i].store(tag | (id + 1), std::memory_order_relaxed);
  if (over_load(size_, capacity_)) grow_to(grown(capacity_));
  return {id, true};
}

std::optional<StateId> StateStore::find_key(std::uint64_t key) const {
  const std::uint64_t h = key_hash(key);
  const std::uint32_t tag = tag_of(h);
  for (std::size_t i = home(h, capacity_);; i = i + 1 == capacity_ ? 0 : i + 1) {
    const std::uint32_t v = table_[i].load(std::memory_order_relaxed);
    if (v == 0) return std::nullopt;
    if (!(v & kMarker) && tag_field(v) == tag && keys_[id_field(v) - 1] == key) return id_field(v) - 1;
  }
}

std::pair<StateId, bool> StateStore::insert_bytes(std::string_view b, std::uint64_t h) {
  const std::uint32_t tag = tag_of(h);
  std::size_t i = home(h, capacity_);
  for (;; i = i + 1 == capacity_ ? 0 : i + 1) {
    const std::uint32_t v = table_[i].load(std::memory_order_relaxed);
    if (v == 0) break;
    // A mark (a parallel batch between its claims and its commits, Tree mode) is another candidate.
    if (!(v & kMarker) && tag_field(v) == tag && equal(id_field(v) - 1, b, h)) return {id_field(v) - 1, false};
  }
  PGCD_CHECK(size_ + 2 < (std::size_t{1} << id_bits_), "state store: more states than its ids can number");
  const StateId id = append(b, h);
  table_[i].store(tag | (id + 1), std::memory_order_relaxed);
  if (over_load(size_, capacity_)) grow_to(grown(capacity_));
  return {id, true};
}

void StateStore::prefetch(std::uint64_t h) const { __builtin_prefetch(&table_[home(h, capacity_)]); }
void StateStore::prefetch_slot(std::uint32_t slot) const { __builtin_prefetch(&table_[slot]); }

std::optional<StateId> StateStore::find_bytes(std::string_view b, std::uint64_t h) const {
  const std::uint32_t tag = tag_of(h);
  for (std::size_t i = home(h, capacity_);; i = i + 1 == capacity_ ? 0 : i + 1) {
    const std::uint32_t v = table_[i].load(std::memory_order_relaxed);
    if (v == 0) return std::nullopt;
    if (!(v & kMarker) && tag_field(v) == tag && equal(id_field(v) - 1, b, h)) return id_field(v) - 1;
  }
}

void StateStore::grow_to(std::size_t capacity, const ParallelFor* par) {
  std::size_t bytes = 0;
  std::unique_ptr<std::atomic<std::uint32_t>[], FreeTable> t(allocate_table(capacity, bytes));
  // The new table is far larger than the caches: the hashes of a batch of states are computed first
  // and their home slots prefetched, so that the cache misses of the batch overlap (the rehash is most
  // of the cost of growing). In lossless mode the states are read in id order, group by group.
  constexpr std::size_t kBatch = 32;
  auto rehash = [&](StateId from, StateId to, bool shared) {  // from: a multiple of kBatch
    std::uint64_t hs[kBatch];
    std::size_t homes[kBatch];
    const char* p = nullptr;
    for (StateId first = from; first < to; first += kBatch) {
      const std::size_t n = std::min<std::size_t>(kBatch, to - first);
      for (std::size_t k = 0; k < n; ++k) {
        const StateId id = first + static_cast<StateId>(k);
        if (keyed()) {
          hs[k] = key_hash(keys_[id]);
        } else if (holds_bytes()) {
          if ((id & 15) == 0) p = groups_[id >> 4];
          const std::uint8_t l = lengths_[id];
          const std::size_t len = l == 255 ? long_lengths_.at(id) : l;
          hs[k] = hash(std::string_view(p, len));
          p += len;
        } else {
          hs[k] = hashes_[id];
        }
        homes[k] = home(hs[k], capacity);
        __builtin_prefetch(&t[homes[k]], 1);
      }
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t v = tag_of(hs[k]) | (first + static_cast<StateId>(k) + 1);
        for (std::size_t i = homes[k];; i = i + 1 == capacity ? 0 : i + 1) {
          std::uint32_t e = t[i].load(std::memory_order_relaxed);
          if (e != 0) continue;
          if (!shared) {
            t[i].store(v, std::memory_order_relaxed);
            break;
          }
          if (t[i].compare_exchange_strong(e, v, std::memory_order_relaxed)) break;
        }
      }
    }
  };
  constexpr std::size_t kParallelPiece = 1u << 16;  // ids per piece of a parallel rehash
  if (par && size_ >= 4 * kParallelPiece) {
    const std::size_t pieces = (size_ + kParallelPiece - 1) / kParallelPiece;
    (*par)(pieces, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k)
        rehash(static_cast<StateId>(k * kParallelPiece),
               static_cast<StateId>(std::min(size_, (k + 1) * kParallelPiece)), true);
    });
  } else {
    rehash(0, static_cast<StateId>(size_), false);
  }
  table_ = std::move(t);
  capacity_ = capacity;
  table_bytes_ = bytes;
}

bool StateStore::prepare_batch(std::size_t n, const ParallelFor* par) {
  if (size_ + n + 2 >= (std::size_t{1} << id_bits_)) return false;
  std::size_t c = capacity_;
  while (over_load(size_ + n, c)) c = grown(c);
  if (c != capacity_) grow_to(c, par);
  return true;
}

StateStore::Claim StateStore::claim(std::string_view b, std::uint64_t h, std::uint32_t k,
                                    const std::function<std::string_view(std::uint32_t)>& cand_bytes,
                                    const std::function<std::uint64_t(std::uint32_t)>& cand_hash) {
  const std::uint32_t tag = tag_of(h);
  const std::uint32_t mine = kMarker | tag | k;
  std::size_t i = home(h, capacity_);
  for (;;) {
    std::uint32_t v = table_[i].load(std::memory_order_acquire);
    if (v == 0) {
      if (table_[i].compare_exchange_strong(v, mine, std::memory_order_acq_rel))
        return {Claim::Marked, static_cast<std::uint32_t>(i)};
      continue;  // someone marked it first: look again at the same slot
    }
    if (tag_field(v) == tag) {
      if (v & kMarker) {
        const bool same = lossless() ? cand_bytes(id_field(v)) == b : cand_hash(id_field(v)) == h;  // keys too
        if (same) {
          // Only candidates equal to this one ever write this slot now: the smallest number wins.
          for (;;) {
            if (id_field(v) < k) return {Claim::Lost, static_cast<std::uint32_t>(i)};
            if (table_[i].compare_exchange_weak(v, mine, std::memory_order_acq_rel))
              return {Claim::Marked, static_cast<std::uint32_t>(i)};
          }
        }
      } else if (equal(id_field(v) - 1, b, h)) {
        return {Claim::Found, id_field(v) - 1};
      }
    }
    i = i + 1 == capacity_ ? 0 : i + 1;
  }
}

std::pair<StateId, bool> StateStore::commit(std::uint32_t slot, std::uint32_t k, std::string_view b,
                                            std::uint64_t h) {
  const std::uint32_t tag = tag_of(h);
  const std::uint32_t v = table_[slot].load(std::memory_order_relaxed);
  if (v == (kMarker | tag | k)) {
    const StateId id = append(b, h);
    table_[slot].store(tag | (id + 1), std::memory_order_relaxed);
    return {id, true};
  }
  return {id_field(v) - 1, false};  // the winner, a smaller candidate, was committed before
}

void StateStore::shrink_to_fit() {
  if (tree_) tree_->shrink_to_fit();
  if (!holds_bytes() || blocks_.empty() || block_used_ == block_sizes_.back()) return;
  const char* old = blocks_.back().get();
  const std::size_t size = std::max<std::size_t>(block_used_, 1);
  auto fresh = std::make_unique_for_overwrite<char[]>(size);
  if (block_used_) std::memcpy(fresh.get(), old, block_used_);
  // The groups that start in the last block are the last ones (a group never straddles blocks).
  const auto lo = reinterpret_cast<std::uintptr_t>(old), hi = lo + block_sizes_.back();
  for (std::size_t g = groups_.size(); g-- > 0;) {
    const auto at = reinterpret_cast<std::uintptr_t>(groups_[g]);
    if (at < lo || at >= hi) break;
    groups_[g] = fresh.get() + (at - lo);
  }
  blocks_.back() = std::move(fresh);
  block_sizes_.back() = size;
}

std::size_t StateStore::memory_bytes() const {
  std::size_t blocks = 0;
  for (auto s : block_sizes_) blocks += s;
  return blocks + groups_.memory_bytes() + lengths_.memory_bytes() + long_lengths_.size() * 32 +
         hashes_.memory_bytes() + keys_.memory_bytes() + table_bytes_ + (tree_ ? tree_->memory_bytes() : 0);
}

double StateStore::omission_bound() const {
  if (lossless()) return 0.0;
  const double n = static_cast<double>(size_);
  return std::min(1.0, n * n / 36893488147419103232.0);  // 2^65
}

}  // namespace pgcd::checker
