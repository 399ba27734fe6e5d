#include "parent_index.h"
#include "pgcd/frontend/internal_error.h"

#include <algorithm>

namespace pgcd::checker {

void ParentIndex::push(std::uint32_t children) {
  const auto p = static_cast<StateId>(expanded_++);
  if ((p & 63) == 0) first_.push_back(next_child_);
  const auto nibble = static_cast<std::uint8_t>(std::min(children, kEscape));
  if ((p & 1) == 0) counts_.push_back(nibble);
  else counts_[p >> 1] = static_cast<std::uint8_t>(counts_[p >> 1] | (nibble << 4));
  if (children >= kEscape) large_.emplace_back(p, children);
  next_child_ += children;
}

std::uint32_t ParentIndex::count(StateId p) const {
  const std::uint32_t c = (counts_[p >> 1] >> ((p & 1) * 4)) & 15;
  if (c != kEscape) return c;
  const auto it = std::lower_bound(large_.begin(), large_.end(), std::make_pair(p, std::uint32_t{0}));
  PGCD_CHECK(it != large_.end() && it->first == p, "a parent index count without its side entry");
  return it->second;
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
  return counts_.memory_bytes() + first_.memory_bytes() + large_.capacity() * sizeof(large_[0]);
}

}  // namespace pgcd::checker
