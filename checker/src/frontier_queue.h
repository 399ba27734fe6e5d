// The bytes of the states stored but not yet expanded, for the hash-compact store, which keeps no
// state bytes: ids [first, first + size()) in BFS order. Expanded states are dropped from the front,
// so the memory held is that of the frontier, not of the whole search.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace pgcd::checker {

class FrontierQueue {
 public:
  void push(std::string_view b) {
    data_.insert(data_.end(), b.begin(), b.end());
    ends_.push_back(data_.size());
  }
  // The k-th pending state (k = id - first id pending).
  std::string_view at(std::size_t k) const {
    const std::size_t i = head_ + k;
    const std::size_t begin = i == 0 ? 0 : ends_[i - 1];
    return {data_.data() + begin, static_cast<std::size_t>(ends_[i] - begin)};
  }
  std::size_t size() const { return ends_.size() - head_; }

  // Drops the first `n` pending states; compacts once the dropped part is the larger.
  void pop(std::size_t n) {
    head_ += n;
    if (head_ > 4096 && head_ * 2 > ends_.size()) {
      const std::uint64_t cut = ends_[head_ - 1];
      data_.erase(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(cut));
      ends_.erase(ends_.begin(), ends_.begin() + static_cast<std::ptrdiff_t>(head_));
      for (auto& e : ends_) e -= cut;
      head_ = 0;
    }
  }

  std::size_t memory_bytes() const { return data_.capacity() + ends_.capacity() * sizeof(std::uint64_t); }

 private:
  std::vector<char> data_;
  std::vector<std::uint64_t> ends_;  // state i ends at data_[ends_[i]]
  std::size_t head_ = 0;
};

}  // namespace pgcd::checker
