// The BFS parent links, at about one byte per state.
//
// States are numbered in BFS order and a state's new successors get consecutive ids when it is
// expanded, so the children of state p are the id range [first(p), first(p) + count(p)) and the
// parent of a state is found from the counts alone. Stored: one byte per expanded state (its count;
// 255 and more in a side table) and the first child of every 64th state; parent_of searches those
// checkpoints and then adds at most 63 counts. The step that led from parent to child is not stored:
// traces replay it (trace.cpp) by regenerating the parent's successors.
#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>

#include "seg_vector.h"
#include "state_store.h"

namespace pgcd::checker {

class ParentIndex {
 public:
  // Appends the number of new states (children) of the next expanded state; states are expanded in
  // id order, state 0 first, and its children follow those already recorded.
  void push(std::uint32_t children);
  std::size_t expanded() const { return counts_.size(); }

  // The parent of `child` (> 0), which must be a child of an expanded state.
  StateId parent_of(StateId child) const;

  std::size_t memory_bytes() const;

 private:
  std::uint32_t count(StateId p) const;

  SegVector<std::uint8_t> counts_;
  std::unordered_map<StateId, std::uint32_t> large_;  // counts >= 255
  SegVector<StateId> first_;                          // first child id of states 0, 64, 128, ...
  StateId next_child_ = 1;                            // the initial state is id 0, no parent
};

}  // namespace pgcd::checker
