// A global state (SEMANTICS.md §3): per process its control location, its last motion (for parked
// entries), whether it has waited at its receive, and the values of its tracked variables; and its
// canonical byte encoding.
//
// The encoding is the identity of a state in the visited set, so it is canonical: values that are
// dead at a process's location, and a last motion that can no longer be reported, are not written
// (data_analysis.h), and decoding restores them as Unknown / none. The encoding is one bit stream
// (bits in order from the least significant bit of each byte), zero padded to a byte at the end, and
// made of one contiguous part per process, in system order (the tree store, state_tree.h, interns each
// part on its own). A process's part:
//   its location in w bits, w = bit_width(number of CFA locations) (all ones: kTerminated); then its last
//     motion location (all ones: kNoMotion) in w bits when the process has terminated (and nothing
//     else follows) or the last motion is live at its location; one bit `waited` when it stands at a
//     receive; in a timed model one bit "in progress" when it stands at a motion statement, and when it
//     is set the remaining time (two 64-bit integers, num and den);
//   then each live slot of the process in slot order as a prefix code: 0 and 3 bits for a number
//     that is exactly an integer in [0, 7]; 100 Unknown, 110 false, 101 true (in stream order); 111 and
//     then, 8 bits each, the bytes of encode_value for anything else: a tag byte, then 8 bytes per known
//     double (little-endian host order), where a number that is exactly an integer in [0, 31] is the tag
//     byte alone and one that is exactly another integer in [-32768, 32767] the tag and 2 bytes. This is
//     lossless (the double is restored bit for bit) and each value has one code (a short one is never
//     written in the long form), so equal states encode alike and distinct ones differently.
// (Values took whole bytes until issue 16: four lap counters were 4 bytes, now 2. Until the tree store
// the headers of all processes came first, then the remaining times, then the values: the same bits in
// another order.)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "exact_time.h"
#include "value.h"

namespace pgcd::checker {

struct Model;

inline constexpr std::uint16_t kTerminated = 0xFFFF;
inline constexpr std::uint16_t kNoMotion = 0xFFFF;

struct State {
  std::vector<std::uint16_t> loc;   // per process
  std::vector<std::uint16_t> last;  // per process: location of the last motion executed, or kNoMotion
  // Per process: 1 when it stands at a receive and has run at least one round of its waiting motion
  // there. A receive that fires with 0 took its message in the zero-time phase in which the process
  // arrived, so the path from the previous motion point goes on through the receive without a round
  // (the VCs must follow it: CheckResult::receives_before_round).
  std::vector<std::uint8_t> waited;
  // Per process (timed models only, Model::timed): the time its motion still runs, when it stands at a
  // motion statement whose motion started in an earlier step; zero otherwise (SEMANTICS §3 Durations).
  std::vector<ExactTime> remaining;
  std::vector<Value> slots;         // all processes' slots, process p from Model::procs[p].slot_base

  friend bool operator==(const State&, const State&) = default;
};

State initial_state(const Model& m);

// Appends the canonical encoding of `s` to `out`. With `ends` (one entry per process), ends[p] is the
// bit, counted from the start of this encoding, where process p's part ends.
void encode_state(const Model& m, const State& s, std::string& out, std::uint32_t* ends = nullptr);

// Decodes bytes produced by encode_state; `out` is overwritten.
void decode_state(const Model& m, std::string_view bytes, State& out);

// Encodes one value (tag + payload) and decodes it; shared with the combination keys.
void encode_value(const Value& v, std::string& out);
std::size_t decode_value(std::string_view bytes, std::size_t pos, Value& out);

}  // namespace pgcd::checker
