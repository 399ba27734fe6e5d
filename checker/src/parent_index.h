// The BFS parent links, at about half a byte per state.
//
// States are numbered in BFS order and a state's new successors get consecutive ids when it is
// expanded, so the children of state p are the id range [first(p), first(p) + count(p)) and the
// parent of a state is found from the counts alone. Stored: four bits per expanded state (its count;
// 15 and more in a side list, in id order) and the first child of every 64th state; parent_of
// searches those checkpoints and then adds at most 63 counts. (One byte per count until issue 16:
// most states have fewer than 15 new successors.) The step that led from parent to child is not stored:
// traces replay it (trace.cpp) by regenerating the parent's successors.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "seg_vector.h"
#include "state_store.h"

namespace pgcd::checker {

class ParentIndex {
 public:
  // Appends the number of new states (children) of the next expanded state; states are expanded in
  // id order, state 0 first, and its children follow those already recorded.
  void push(std::uint32_t children);
  std::size_t expanded() const { return expanded_; }

  // The parent of `child` (> 0), which must be a child of an expanded state.
  StateId parent_of(StateId child) const;

  std::size_t memory_bytes() const;

 private:
  std::uint32_t count(StateId p) const;

  static constexpr std::uint32_t kEscape = 15;
  SegVector<std::uint8_t> counts_;  // state p in the low (p even) or high (p odd) half of byte p / 2
  std::vector<std::pair<StateId, std::uint32_t>> large_;  // counts >= kEscape, by state
  std::size_t expanded_ = 0;
  SegVector<StateId> first_;                          // first child id of states 0, 64, 128, ...
  StateId next_child_ = 1;                            // the initial state is id 0, no parent
};

}  // namespace pgcd::checker
