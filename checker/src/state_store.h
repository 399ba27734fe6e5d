// The visited set: every stored state's canonical bytes, numbered densely in insertion order.
//
// Bytes live back to back in one arena; an open-addressing table of ids (linear probing, load <= 1/2)
// finds them. Ids are dense, so callers keep per-state data (parent links, colours) in plain vectors
// indexed by id. The interface (insert / find / bytes / size / memory_bytes) is what a concurrent or
// compressed store must offer later (issue 5); nothing outside this file knows the layout.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace pgcd::checker {

using StateId = std::uint32_t;

class StateStore {
 public:
  StateStore();

  // Inserts `bytes` unless an equal state is stored; returns its id and whether it was new.
  std::pair<StateId, bool> insert(std::string_view bytes);
  std::optional<StateId> find(std::string_view bytes) const;

  std::string_view bytes(StateId id) const {
    return {arena_.data() + offsets_[id], static_cast<std::size_t>(offsets_[id + 1] - offsets_[id])};
  }
  std::size_t size() const { return offsets_.size() - 1; }

  // Bytes held by the store (arena, offsets and table capacities).
  std::size_t memory_bytes() const;

 private:
  static std::uint64_t hash(std::string_view bytes);
  void grow();

  std::vector<char> arena_;
  std::vector<std::uint64_t> offsets_;  // state i is arena_[offsets_[i], offsets_[i+1])
  std::vector<StateId> table_;          // id + 1; 0 is empty
  std::size_t mask_ = 0;
};

}  // namespace pgcd::checker
