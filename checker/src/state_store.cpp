#include "state_store.h"

#include <cstring>

namespace pgcd::checker {

StateStore::StateStore() : offsets_{0}, table_(1024, 0), mask_(1023) {}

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

std::optional<StateId> StateStore::find(std::string_view b) const {
  for (std::size_t i = hash(b) & mask_;; i = (i + 1) & mask_) {
    const StateId e = table_[i];
    if (e == 0) return std::nullopt;
    if (bytes(e - 1) == b) return e - 1;
  }
}

std::pair<StateId, bool> StateStore::insert(std::string_view b) {
  std::size_t i = hash(b) & mask_;
  for (;; i = (i + 1) & mask_) {
    const StateId e = table_[i];
    if (e == 0) break;
    if (bytes(e - 1) == b) return {e - 1, false};
  }
  const auto id = static_cast<StateId>(size());
  arena_.insert(arena_.end(), b.begin(), b.end());
  offsets_.push_back(arena_.size());
  table_[i] = id + 1;
  if (2 * size() > table_.size()) grow();
  return {id, true};
}

void StateStore::grow() {
  std::vector<StateId> t(table_.size() * 2, 0);
  const std::size_t mask = t.size() - 1;
  for (StateId id = 0; id < size(); ++id) {
    std::size_t i = hash(bytes(id)) & mask;
    while (t[i] != 0) i = (i + 1) & mask;
    t[i] = id + 1;
  }
  table_.swap(t);
  mask_ = mask;
}

std::size_t StateStore::memory_bytes() const {
  return arena_.capacity() + offsets_.capacity() * sizeof(std::uint64_t) +
         table_.capacity() * sizeof(StateId);
}

}  // namespace pgcd::checker
