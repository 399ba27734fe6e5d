#include "parent_index.h"
#include "pgcd/frontend/internal_error.h"

#include <algorithm>

namespace pgcd::checker {

void ParentIndex::push(std::uint32_t children) {
  const auto p = static_cast<StateId>(counts_.size());
  if ((p & 63) == 0) first_.push_back(next_child_);
  counts_.push_back(static_cast<std::uint8_t>(std::min<std::uint32_t>(children, 255)));
  if (children >= 255) large_.emplace(p, children);
  next_child_ += children;
}

std::uint32_t ParentIndex::count(StateId p) const {
  const std::uint8_t c = counts_[p];
  return c == 255 ? large_.at(p) : c;
}

StateId ParentIndex::parent_of(StateId child) const {
  PGCD_CHECK(child > 0 && child < next_child_, "a parent link to a state that was not stored");
  // The last checkpoint whose first child is <= child.
  std::size_t lo = 0, hi = first_.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (first_[mid] <= child) lo = mid;
    else hi = mid;
  }
  auto p = static_cast<StateId>(lo * 64);
  StateId first = first_[lo];
  for (;; ++p) {
    const std::uint32_t c = count(p);
    if (child < first + c) return p;
    first += c;
  }
}

std::size_t ParentIndex::memory_bytes() const {
  return counts_.memory_bytes() + first_.memory_bytes() + large_.size() * 32;
}

}  // namespace pgcd::checker
