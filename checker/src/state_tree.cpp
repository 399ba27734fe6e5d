#include "state_tree.h"
#include "pgcd/frontend/internal_error.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

namespace pgcd::checker {

namespace {

std::uint64_t le64(std::uint64_t x) {
  if constexpr (std::endian::native == std::endian::big) return __builtin_bswap64(x);
  return x;
}

constexpr unsigned kChunk = 56;  // bits read at once: any bit offset within a byte plus 56 fit in 64

// The w <= 56 bits of the stream `b` from bit `pos` (bit i of the stream is bit i % 8 of byte i / 8).
std::uint64_t get_bits(std::string_view b, std::size_t pos, unsigned w) {
  const std::size_t i = pos >> 3;
  std::uint64_t x = 0;
  if (i + 8 <= b.size()) {
    std::memcpy(&x, b.data() + i, 8);
    x = le64(x);
  } else {
    for (std::size_t k = 0; i + k < b.size(); ++k)
      x |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[i + k])) << (8 * k);
  }
  return (x >> (pos & 7)) & ((std::uint64_t{1} << w) - 1);
}

bool same_bits(std::string_view a, std::size_t pa, std::string_view b, std::size_t pb, std::size_t len) {
  for (std::size_t o = 0; o < len; o += kChunk) {
    const auto w = static_cast<unsigned>(std::min<std::size_t>(kChunk, len - o));
    if (get_bits(a, pa + o, w) != get_bits(b, pb + o, w)) return false;
  }
  return true;
}

// A leaf: bits [start, start + len) of `b`, then a 1 bit, zero padded to whole bytes.
void make_leaf(std::string_view b, std::size_t start, std::size_t len, std::string& leaf) {
  leaf.assign((len + 8) / 8, '\0');
  for (std::size_t o = 0; o < len; o += kChunk) {
    const auto w = static_cast<unsigned>(std::min<std::size_t>(kChunk, len - o));
    const std::uint64_t v = get_bits(b, start + o, w);
    for (std::size_t k = 0; 8 * k < w; ++k) leaf[o / 8 + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
  }
  leaf[len / 8] = static_cast<char>(static_cast<std::uint8_t>(leaf[len / 8]) | (1u << (len % 8)));
}

// The number of bits of a leaf's part (below its closing 1 bit).
std::size_t leaf_bits(std::string_view leaf) {
  PGCD_CHECK(!leaf.empty() && leaf.back() != 0, "state tree: a corrupt leaf");
  return (leaf.size() - 1) * 8 + static_cast<std::size_t>(std::bit_width(static_cast<std::uint8_t>(leaf.back()))) - 1;
}

// Appends bits to a byte string (zero padded by finish).
class BitAppender {
 public:
  explicit BitAppender(std::string& out) : out_(out) {}
  void put(std::uint64_t v, unsigned w) {  // w <= 56
    acc_ |= v << n_;
    n_ += w;
    bits_ += w;
    while (n_ >= 8) {
      out_.push_back(static_cast<char>(acc_ & 0xFF));
      acc_ >>= 8;
      n_ -= 8;
    }
  }
  std::size_t bits() const { return bits_; }
  void finish() {
    if (n_) out_.push_back(static_cast<char>(acc_ & 0xFF));
    acc_ = 0;
    n_ = 0;
  }

 private:
  std::string& out_;
  std::uint64_t acc_ = 0;
  unsigned n_ = 0;
  std::size_t bits_ = 0;
};

}  // namespace

StateTree::StateTree(std::size_t parts, Splitter split, std::uint64_t max_entries, Layout layout)
    : parts_(parts),
      layout_(layout),
      short_bits_(layout == Layout::Codes ? kCodesShortBits : kShortBits),
      split_(std::move(split)),
      short_leaves_(StateStore::Mode::Keys, max_entries),
      long_leaves_(StateStore::Mode::Lossless, std::min<std::uint64_t>(max_entries, kLong - 16)),
      nodes_(StateStore::Mode::Keys, max_entries) {
  PGCD_CHECK(parts_ >= 1, "state tree: a state without parts");
  if (layout_ == Layout::Codes) {
    // No inner nodes: the entry is the parts' codes. A short leaf carries its process above bit 49.
    PGCD_CHECK(parts_ <= kMaxCodesParts, "state tree: too many processes for the codes layout");
    globals_.resize(parts_);
    return;
  }
  // The shape, children before parents.
  std::function<std::uint32_t(std::uint32_t, std::uint32_t)> build = [&](std::uint32_t lo, std::uint32_t hi) {
    if (hi - lo == 1) return lo;
    const std::uint32_t mid = lo + (hi - lo + 1) / 2;
    const std::uint32_t l = build(lo, mid), r = build(mid, hi);
    inner_.push_back({l, r});
    return static_cast<std::uint32_t>(parts_ + inner_.size() - 1);
  };
  build(0, static_cast<std::uint32_t>(parts_));
  parent_.assign(parts_ + inner_.size(), kNone);
  for (std::size_t j = 0; j < inner_.size(); ++j) {
    parent_[inner_[j].left] = static_cast<std::uint32_t>(j);
    parent_[inner_[j].right] = static_cast<std::uint32_t>(j);
  }
}

// The leaf id of part [start, start + len) of `bytes`, or nullopt (lookups only) when not interned.
std::optional<std::uint32_t> StateTree::leaf_id(std::string_view bytes, std::size_t p, std::size_t start,
                                                std::size_t len, bool insert, Scratch& sc) {
  const bool codes = layout_ == Layout::Codes;
  // In the codes layout a leaf is interned per process (its local index is its code): the process is
  // part of what is interned.
  if (len <= short_bits_) {
    const std::uint64_t leaf = get_bits(bytes, start, static_cast<unsigned>(len)) | (std::uint64_t{1} << len) |
                               (codes ? static_cast<std::uint64_t>(p) << kCodesProcessShift : 0);
    if (!insert) return short_leaves_.find_key(leaf);
    const auto [id, fresh] = short_leaves_.insert_key(leaf);
    if (codes && fresh) {
      local_short_.push_back(static_cast<std::uint32_t>(globals_[p].size()));
      globals_[p].push_back(id);
    }
    return id;
  }
  make_leaf(bytes, start, len, sc.leaf);
  if (codes) {
    sc.leaf.push_back(static_cast<char>(p & 0xFF));
    sc.leaf.push_back(static_cast<char>(p >> 8));
  }
  const std::uint64_t h = StateStore::hash(sc.leaf);
  if (!insert) {
    const auto f = long_leaves_.find(sc.leaf, h);
    if (!f) return std::nullopt;
    return kLong | *f;
  }
  const auto [id, fresh] = long_leaves_.insert(sc.leaf, h);
  if (codes && fresh) {
    local_long_.push_back(static_cast<std::uint32_t>(globals_[p].size()));
    globals_[p].push_back(kLong | id);
  }
  return kLong | id;
}

std::uint32_t StateTree::local_of(std::uint32_t leaf) const {
  return leaf & kLong ? local_long_[leaf & ~kLong] : local_short_[leaf];
}

std::uint64_t StateTree::entry_hash(std::string_view entry) const {
  return layout_ == Layout::Codes ? StateStore::hash(entry) : StateStore::key_hash(StateStore::key_of(entry));
}

// The codes layout's entry: each part's local index as a prefix code, process 0 first. The widths suit
// processes with a few to a few hundred distinct parts, the first ones met (BFS meets the common ones
// first) the shortest. Tier t < 4 has the prefix of t one bits and a zero, the last tier 1111; in the
// stream a prefix's first bit is the lowest, so the tier is the number of one bits the code starts with.
namespace {
struct CodeTier {
  unsigned prefix_bits, payload_bits;
  std::uint64_t prefix;  // its bits as written, first bit lowest
  std::uint64_t first;   // the first index of the tier
};
constexpr CodeTier kTiers[] = {
    {1, 2, 0b0, 0},       // 0 + 2 bits: 0..3
    {2, 3, 0b01, 4},      // 10 + 3 bits: 4..11
    {3, 5, 0b011, 12},    // 110 + 5 bits: 12..43
    {4, 8, 0b0111, 44},   // 1110 + 8 bits: 44..299
    {4, 32, 0b1111, 300}  // 1111 + 32 bits: 300 and more
};
constexpr unsigned kLongestCode = 36;
}  // namespace

void StateTree::write_codes(const std::uint32_t* locals, std::string& entry) const {
  entry.clear();
  BitAppender w(entry);
  for (std::size_t p = 0; p < parts_; ++p) {
    const std::uint32_t v = locals[p];
    std::size_t t = 0;
    while (t + 1 < std::size(kTiers) && v >= kTiers[t + 1].first) ++t;
    const CodeTier& c = kTiers[t];
    w.put(c.prefix | (v - c.first) << c.prefix_bits, c.prefix_bits + c.payload_bits);
  }
  w.finish();
}

void StateTree::read_codes(std::string_view entry, std::uint32_t* locals) const {
  std::size_t pos = 0;
  for (std::size_t p = 0; p < parts_; ++p) {
    PGCD_CHECK(pos + 3 <= 8 * entry.size(), "state tree: a corrupt entry");
    const std::uint64_t x =
        get_bits(entry, pos, std::min<unsigned>(kLongestCode, static_cast<unsigned>(8 * entry.size() - pos)));
    const CodeTier& c = kTiers[std::countr_one(x & 0xF)];
    const std::uint64_t v = c.first + ((x >> c.prefix_bits) & ((std::uint64_t{1} << c.payload_bits) - 1));
    pos += c.prefix_bits + c.payload_bits;
    PGCD_CHECK(pos <= 8 * entry.size() && v < globals_[p].size(), "state tree: a corrupt entry");
    locals[p] = static_cast<std::uint32_t>(v);
  }
}

// The id of inner node j (not the root) from its children's ids in `ids`.
std::optional<std::uint32_t> StateTree::node_id(const std::uint32_t* ids, std::size_t j, bool insert) {
  const std::uint64_t pair = (static_cast<std::uint64_t>(ids[inner_[j].left]) << 32) | ids[inner_[j].right];
  if (insert) return nodes_.insert_key(pair).first;
  return nodes_.find_key(pair);
}

bool StateTree::entry(std::string_view bytes, const std::uint32_t* ends, const Unpacked* ref, bool insert,
                      Scratch& sc, std::string& out) {
  const std::size_t total = parts_ + inner_.size();
  sc.ids.resize(total);
  std::uint32_t* ids = sc.ids.data();
  const std::size_t root = inner_.empty() ? 0 : inner_.size() - 1;
  // The entry once every leaf id (and, in the pairs layout, every node id) is known.
  auto finish = [&] {
    if (layout_ == Layout::Codes) {
      write_codes(ids, out);
      return true;
    }
    const std::uint64_t key = inner_.empty()
                                  ? ids[0]
                                  : (static_cast<std::uint64_t>(ids[inner_[root].left]) << 32) | ids[inner_[root].right];
    out.assign(StateStore::key_bytes(key));
    return true;
  };
  if (!ref) {
    for (std::size_t p = 0; p < parts_; ++p) {
      const std::size_t start = p ? ends[p - 1] : 0;
      const auto id = leaf_id(bytes, p, start, ends[p] - start, insert, sc);
      if (!id) return false;
      ids[p] = layout_ == Layout::Codes ? local_of(*id) : *id;
    }
    for (std::size_t j = 0; j < root; ++j) {
      const auto id = node_id(ids, j, insert);
      if (!id) return false;
      ids[parts_ + j] = *id;
    }
    return finish();
  }
  // With a reference: every id starts as the reference's. The bits before `first` equal the
  // reference's, and so do the bits from `tail_from` on when the lengths are equal (found by comparing
  // whole words); the parts [0, p0) and [p1, parts) lie inside those at the same places as the
  // reference's (their ends are compared), so they are unchanged without looking at them. Each part
  // between is compared with the reference's part, and only the changed ones and their ancestors are
  // looked up.
  std::memcpy(ids, ref->ids.data(), total * sizeof *ids);
  const std::size_t bits = ends[parts_ - 1], rbits = ref->ends[parts_ - 1];
  const std::size_t nb = std::min(bytes.size(), ref->bytes.size());
  std::size_t i = 0;
  for (; i + 8 <= nb; i += 8)
    if (std::memcmp(bytes.data() + i, ref->bytes.data() + i, 8) != 0) break;
  while (i < nb && bytes[i] == ref->bytes[i]) ++i;
  const std::size_t first = std::min(std::min(bits, rbits), 8 * i);
  std::size_t p0 = static_cast<std::size_t>(std::upper_bound(ends, ends + parts_, first) - ends);
  if (std::memcmp(ends, ref->ends.data(), p0 * sizeof *ends) != 0) p0 = 0;
  std::size_t p1 = parts_;
  if (bits == rbits) {
    std::size_t j = bytes.size();  // bytes [j, size) are equal
    while (j >= i + 8 && std::memcmp(bytes.data() + j - 8, ref->bytes.data() + j - 8, 8) == 0) j -= 8;
    while (j > i && bytes[j - 1] == ref->bytes[j - 1]) --j;
    const auto q = static_cast<std::size_t>(std::lower_bound(ends, ends + parts_, 8 * j) - ends);
    if (q + 1 < parts_ && std::memcmp(ends + q, ref->ends.data() + q, (parts_ - q) * sizeof *ends) == 0) p1 = q + 1;
  }
  p1 = std::max(p1, p0);
  if (layout_ == Layout::Pairs) sc.changed.assign(total, 0);
  std::uint8_t* dirty = sc.changed.data();
  bool any = false;
  for (std::size_t p = p0; p < p1; ++p) {
    const std::size_t start = p ? ends[p - 1] : 0, len = ends[p] - start;
    const std::size_t rs = p ? ref->ends[p - 1] : 0, rl = ref->ends[p] - rs;
    if (len <= short_bits_) {
      // Compared as the leaf: a part of another length has its closing bit elsewhere.
      if ((get_bits(bytes, start, static_cast<unsigned>(len)) | (std::uint64_t{1} << len)) == ref->short_leaves[p])
        continue;
    } else if (rl == len && ref->short_leaves[p] == 0 && same_bits(bytes, start, ref->bytes, rs, len)) {
      continue;
    }
    const auto id = leaf_id(bytes, p, start, len, insert, sc);
    if (!id) return false;
    ids[p] = layout_ == Layout::Codes ? local_of(*id) : *id;
    any = true;
    if (layout_ == Layout::Pairs)
      for (std::uint32_t x = parent_[p]; x != kNone && !dirty[parts_ + x]; x = parent_[parts_ + x]) dirty[parts_ + x] = 1;
  }
  if (!any) {
    out = ref->entry;
    return true;
  }
  // Children before parents (the shape's order).
  for (std::size_t j = 0; j < root; ++j) {
    if (!dirty[parts_ + j]) continue;
    const auto id = node_id(ids, j, insert);
    if (!id) return false;
    ids[parts_ + j] = *id;
  }
  return finish();
}

bool StateTree::entry(std::string_view bytes, bool insert, std::string& out) {
  std::vector<std::uint32_t> ends(parts_);
  split_(bytes, ends.data());
  PGCD_CHECK((ends.back() + 7) / 8 == bytes.size(), "state tree: parts that do not cover the state");
  Scratch sc;
  return entry(bytes, ends.data(), nullptr, insert, sc, out);
}

void StateTree::unpack(std::string_view entry, Unpacked& out) const {
  const std::size_t total = parts_ + inner_.size();
  out.entry.assign(entry);
  out.ids.resize(total);
  out.ends.resize(parts_);
  out.short_leaves.resize(parts_);
  if (layout_ == Layout::Codes) {
    read_codes(entry, out.ids.data());
  } else if (inner_.empty()) {
    out.ids[0] = static_cast<std::uint32_t>(StateStore::key_of(entry));
  } else {
    const std::uint64_t key = StateStore::key_of(entry);
    const std::size_t root = inner_.size() - 1;
    out.ids[parts_ + root] = 0;  // the root is the key, not a node
    for (std::size_t j = root + 1; j-- > 0;) {
      const std::uint64_t pair = j == root ? key : nodes_.key(out.ids[parts_ + j]);
      out.ids[inner_[j].left] = static_cast<std::uint32_t>(pair >> 32);
      out.ids[inner_[j].right] = static_cast<std::uint32_t>(pair & 0xFFFFFFFFu);
    }
  }
  out.bytes.clear();
  BitAppender w(out.bytes);
  for (std::size_t p = 0; p < parts_; ++p) {
    const std::uint32_t id = layout_ == Layout::Codes ? globals_[p][out.ids[p]] : out.ids[p];
    if (!(id & kLong)) {
      // (In the codes layout the process is above the closing bit: masked off.)
      const std::uint64_t leaf =
          layout_ == Layout::Codes ? short_leaves_.key(id) & ((std::uint64_t{1} << kCodesProcessShift) - 1)
                                   : short_leaves_.key(id);
      PGCD_CHECK(leaf != 0, "state tree: a corrupt leaf");
      const auto len = static_cast<unsigned>(std::bit_width(leaf) - 1);
      w.put(leaf & ~(std::uint64_t{1} << len), len);
      out.ends[p] = static_cast<std::uint32_t>(w.bits());
      out.short_leaves[p] = leaf;
      continue;
    }
    std::string_view leaf = long_leaves_.bytes(id & ~kLong);
    if (layout_ == Layout::Codes) leaf.remove_suffix(2);  // the process
    const std::size_t len = leaf_bits(leaf);
    out.short_leaves[p] = 0;
    for (std::size_t o = 0; o < len; o += kChunk) {
      const auto n = static_cast<unsigned>(std::min<std::size_t>(kChunk, len - o));
      w.put(get_bits(leaf, o, n), n);
    }
    out.ends[p] = static_cast<std::uint32_t>(w.bits());
  }
  w.finish();
}

}  // namespace pgcd::checker
