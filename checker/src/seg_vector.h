// An append-only array in fixed segments: no reallocation of a full segment (so no copy of the whole
// array and no doubled capacity when it grows, which keeps the explorer's bytes per state close to the
// payload). Every segment starts small and grows by a quarter (in multiples of 16 elements) up to the
// full segment size, so that an array holds at most about a quarter more than its elements plus 16, and a
// small search holds neither a whole segment per array nor a mostly empty last one (the copies are of at
// most one segment each). Elements of full segments keep their addresses; those of the last segment
// move when it grows (no caller keeps one across an append).
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

namespace pgcd::checker {

template <typename T, std::size_t kSegmentBits = 12>
class SegVector {
 public:
  static constexpr std::size_t kSegment = std::size_t{1} << kSegmentBits;
  static constexpr std::size_t kFirst = std::min<std::size_t>(kSegment, 64);  // a segment's start

  T& operator[](std::size_t i) { return segs_[i >> kSegmentBits][i & (kSegment - 1)]; }
  const T& operator[](std::size_t i) const { return segs_[i >> kSegmentBits][i & (kSegment - 1)]; }
  std::size_t size() const { return size_; }

  void push_back(const T& v) {
    if (size_ == capacity()) grow();
    (*this)[size_++] = v;
  }
  // Makes room for `n` elements in total (their values are T{} until assigned) without growing later.
  void resize(std::size_t n) {
    while (capacity() < n) grow();
    size_ = n;
  }

  std::size_t memory_bytes() const {
    return capacity() * sizeof(T) + segs_.capacity() * sizeof(std::unique_ptr<T[]>);
  }

 private:
  // Every segment but the last is full.
  std::size_t capacity() const { return segs_.empty() ? 0 : (segs_.size() - 1) * kSegment + last_; }
  void grow() {
    if (segs_.empty() || last_ == kSegment) {
      last_ = kFirst;
      segs_.push_back(std::make_unique<T[]>(last_));
      return;
    }
    const std::size_t cap = std::min(kSegment, (last_ + last_ / 4 + 15) / 16 * 16);
    auto seg = std::make_unique<T[]>(cap);
    std::copy(segs_.back().get(), segs_.back().get() + last_, seg.get());
    segs_.back() = std::move(seg);
    last_ = cap;
  }

  std::vector<std::unique_ptr<T[]>> segs_;
  std::size_t last_ = 0;  // the last segment's capacity
  std::size_t size_ = 0;
};

}  // namespace pgcd::checker
