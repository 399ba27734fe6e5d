// An append-only array in fixed segments: no reallocation of a full segment (so no copy and no doubled
// capacity when it grows, which keeps the explorer's bytes per state close to the payload). The first
// segment starts small and grows by a quarter (in multiples of 16 elements) up to the full segment
// size, so that a small search holds neither a whole segment per array nor up to twice its elements
// (the copies are of at most one segment); elements keep their addresses once the array is past its
// first segment.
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
  static constexpr std::size_t kFirst = std::min<std::size_t>(kSegment, 64);  // the first segment's start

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
  std::size_t capacity() const { return segs_.size() <= 1 ? first_ : segs_.size() * kSegment; }
  void grow() {
    if (segs_.empty()) {
      first_ = kFirst;
      segs_.push_back(std::make_unique<T[]>(first_));
    } else if (first_ < kSegment) {
      const std::size_t cap = std::min(kSegment, (first_ + first_ / 4 + 15) / 16 * 16);
      auto seg = std::make_unique<T[]>(cap);
      std::copy(segs_[0].get(), segs_[0].get() + size_, seg.get());
      segs_[0] = std::move(seg);
      first_ = cap;
    } else {
      segs_.push_back(std::make_unique<T[]>(kSegment));
    }
  }

  std::vector<std::unique_ptr<T[]>> segs_;
  std::size_t first_ = 0;  // the first segment's capacity (kSegment once a second one exists)
  std::size_t size_ = 0;
};

}  // namespace pgcd::checker
