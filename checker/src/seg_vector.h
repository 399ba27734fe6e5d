// An append-only array in fixed segments: no reallocation (so no copy and no doubled capacity when it
// grows, which keeps the explorer's bytes per state close to the payload) and stable element addresses.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace pgcd::checker {

template <typename T, std::size_t kSegmentBits = 12>
class SegVector {
 public:
  static constexpr std::size_t kSegment = std::size_t{1} << kSegmentBits;

  T& operator[](std::size_t i) { return segs_[i >> kSegmentBits][i & (kSegment - 1)]; }
  const T& operator[](std::size_t i) const { return segs_[i >> kSegmentBits][i & (kSegment - 1)]; }
  std::size_t size() const { return size_; }

  void push_back(const T& v) {
    if (size_ == segs_.size() * kSegment) segs_.push_back(std::make_unique<T[]>(kSegment));
    (*this)[size_++] = v;
  }
  // Makes room for `n` elements in total (their values are T{} until assigned) without growing later.
  void resize(std::size_t n) {
    while (segs_.size() * kSegment < n) segs_.push_back(std::make_unique<T[]>(kSegment));
    size_ = n;
  }

  std::size_t memory_bytes() const {
    return segs_.size() * kSegment * sizeof(T) + segs_.capacity() * sizeof(std::unique_ptr<T[]>);
  }

 private:
  std::vector<std::unique_ptr<T[]>> segs_;
  std::size_t size_ = 0;
};

}  // namespace pgcd::checker
