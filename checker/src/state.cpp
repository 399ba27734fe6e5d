#include "state.h"
#include "pgcd/frontend/internal_error.h"

#include <bit>
#include <cstring>

#include "model.h"

namespace pgcd::checker {

namespace {

// Tags: the low 3 bits are the kind; for points bits 3-5 are the known-coordinate mask; for a small
// integer the value itself is bits 3-7.
enum : std::uint8_t {
  kTagUnknown = 0,
  kTagNumber = 1,
  kTagFalse = 2,
  kTagTrue = 3,
  kTagPoint = 4,
  kTagSmallInt = 5,  // a number that is an integer in [0, 31], in the tag's upper 5 bits
  kTagInt16 = 6      // a number that is another integer in [-32768, 32767], in 2 bytes (little-endian)
};

// The integer a number is, when it is one in [-32768, 32767] whose double is exactly `d` (so -0.0,
// which compares equal to 0 but is another double, is not one): the short encodings are lossless, and
// each double has exactly one encoding, so the encoding stays canonical.
bool as_int16(double d, std::int32_t& out) {
  if (!(d >= -32768.0 && d <= 32767.0)) return false;  // NaN too
  const auto i = static_cast<std::int32_t>(d);
  const double back = static_cast<double>(i);
  if (std::memcmp(&back, &d, sizeof d) != 0) return false;
  out = i;
  return true;
}
// Bit 6 of a point's tag: two bytes follow with its sender_frame (value.h); bit 7: after_round.
constexpr std::uint8_t kTagSenderFrame = 1u << 6;
constexpr std::uint8_t kTagAfterRound = 1u << 7;

// The writers below write through a pointer into a buffer the caller made large enough (at most
// kMaxValueBytes per value): appending byte by byte to a std::string was most of the encoder's time.
constexpr std::size_t kMaxValueBytes = 1 + 2 + 3 * sizeof(double);  // a point in a sender's frame

char* put_double(char* out, double d) {
  std::memcpy(out, &d, sizeof d);
  return out + sizeof d;
}

char* put_int(char* out, std::int64_t v) {
  std::memcpy(out, &v, sizeof v);
  return out + sizeof v;
}

std::int64_t get_int(std::string_view b, std::size_t pos) {
  std::int64_t v;
  std::memcpy(&v, b.data() + pos, sizeof v);
  return v;
}

double get_double(std::string_view b, std::size_t pos) {
  double d;
  std::memcpy(&d, b.data() + pos, sizeof d);
  return d;
}

// Locations (and last motions) take w = bit_width(locations) bits; the all-ones value, which no
// location has, stands for kTerminated / kNoMotion.
unsigned loc_bits(const ProcessModel& pm) { return static_cast<unsigned>(std::bit_width(pm.locs.size())); }

class BitWriter {
 public:
  explicit BitWriter(char* out) : out_(out) {}
  void put(std::uint16_t v, unsigned w) {
    const std::uint32_t mask = (1u << w) - 1;
    acc_ |= static_cast<std::uint64_t>(v == 0xFFFF ? mask : (v & mask)) << bits_;
    bits_ += w;
    for (; bits_ >= 8; bits_ -= 8, acc_ >>= 8) *out_++ = static_cast<char>(acc_ & 0xFF);
  }
  // Writes the last partial byte; returns the end of the header.
  char* flush() {
    if (bits_ > 0) *out_++ = static_cast<char>(acc_ & 0xFF);
    acc_ = 0;
    bits_ = 0;
    return out_;
  }

 private:
  char* out_;
  std::uint64_t acc_ = 0;
  unsigned bits_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::string_view b) : b_(b) {}
  std::uint16_t get(unsigned w) {
    const std::size_t i = pos_ >> 3;
    std::uint32_t x = 0;
    for (std::size_t k = 0; k < 3 && i + k < b_.size(); ++k)
      x |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b_[i + k])) << (8 * k);
    const std::uint32_t mask = (1u << w) - 1;
    const std::uint32_t v = (x >> (pos_ & 7)) & mask;
    pos_ += w;
    return v == mask ? std::uint16_t{0xFFFF} : static_cast<std::uint16_t>(v);
  }
  std::size_t byte_end() const { return (pos_ + 7) >> 3; }

 private:
  std::string_view b_;
  std::size_t pos_ = 0;
};

// Writes the encoding of `v` (at most kMaxValueBytes) at `out`; returns its end.
char* put_value(const Value& v, char* out) {
  switch (v.kind) {
    case Value::Kind::Unknown: *out++ = static_cast<char>(kTagUnknown); break;
    case Value::Kind::Number: {
      std::int32_t i = 0;
      if (!as_int16(v.v[0], i)) {
        *out++ = static_cast<char>(kTagNumber);
        out = put_double(out, v.v[0]);
      } else if (i >= 0 && i <= 31) {
        *out++ = static_cast<char>(kTagSmallInt | (i << 3));
      } else {
        *out++ = static_cast<char>(kTagInt16);
        const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(i));
        *out++ = static_cast<char>(u & 0xFF);
        *out++ = static_cast<char>(u >> 8);
      }
      break;
    }
    case Value::Kind::Bool: *out++ = static_cast<char>(v.boolean ? kTagTrue : kTagFalse); break;
    case Value::Kind::Point:
      *out++ = static_cast<char>(kTagPoint | (v.known << 3) | (v.in_sender_frame() ? kTagSenderFrame : 0) |
                                 (v.after_round ? kTagAfterRound : 0));
      if (v.in_sender_frame()) {
        *out++ = static_cast<char>(v.sender_frame & 0xFF);
        *out++ = static_cast<char>(v.sender_frame >> 8);
      }
      for (int i = 0; i < 3; ++i)
        if (v.known & (1u << i)) out = put_double(out, v.v[i]);
      break;
  }
  return out;
}

}  // namespace

void encode_value(const Value& v, std::string& out) {
  char buf[kMaxValueBytes];
  out.append(buf, static_cast<std::size_t>(put_value(v, buf) - buf));
}

namespace {

// Writes the encoding of `s` at `out`, which has room for max_encoded_bytes(m); returns its end.
char* put_state(const Model& m, const State& s, char* out) {
  BitWriter header(out);
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    const unsigned w = loc_bits(pm);
    const std::uint16_t loc = s.loc[p];
    header.put(loc, w);
    // Parked: the last motion is all that remains of the process.
    if (loc == kTerminated || pm.data.last_live[loc]) header.put(s.last[p], w);
    if (loc != kTerminated && pm.locs[loc].kind == LocKind::Receive) header.put(s.waited[p] ? 1 : 0, 1);
    if (m.timed && loc != kTerminated && pm.locs[loc].kind == LocKind::Motion)
      header.put(s.remaining[p].is_zero() ? 0 : 1, 1);
  }
  out = header.flush();
  if (m.timed) {
    for (std::size_t p = 0; p < m.procs.size(); ++p) {
      const std::uint16_t loc = s.loc[p];
      if (loc == kTerminated || m.procs[p].locs[loc].kind != LocKind::Motion || s.remaining[p].is_zero()) continue;
      out = put_int(out, s.remaining[p].num);
      out = put_int(out, s.remaining[p].den);
    }
  }
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    const std::uint16_t loc = s.loc[p];
    if (loc == kTerminated) continue;
    const auto& live = pm.data.live[loc];
    const Value* slots = s.slots.data() + pm.slot_base;
    for (std::size_t i = 0; i < live.size(); ++i)
      if (live[i]) out = put_value(slots[i], out);
  }
  return out;
}

// An upper bound on the length of any state's encoding: per process a location and a last motion
// of up to 16 bits each and two flag bits (5 bytes), its remaining time, and every slot's largest value.
std::size_t max_encoded_bytes(const Model& m) {
  return m.procs.size() * (5 + (m.timed ? 2 * sizeof(std::int64_t) : 0)) + m.total_slots * kMaxValueBytes;
}

}  // namespace

std::size_t decode_value(std::string_view b, std::size_t pos, Value& out) {
  const auto tag = static_cast<std::uint8_t>(b[pos++]);
  out = Value{};
  switch (tag & 7) {
    case kTagUnknown: break;
    case kTagNumber:
      out.kind = Value::Kind::Number;
      out.v[0] = get_double(b, pos);
      pos += 8;
      break;
    case kTagSmallInt:
      out.kind = Value::Kind::Number;
      out.v[0] = static_cast<double>(tag >> 3);
      break;
    case kTagInt16: {
      out.kind = Value::Kind::Number;
      const auto u = static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[pos]) |
                                                (static_cast<std::uint8_t>(b[pos + 1]) << 8));
      out.v[0] = static_cast<double>(static_cast<std::int16_t>(u));
      pos += 2;
      break;
    }
    case kTagFalse:
    case kTagTrue:
      out.kind = Value::Kind::Bool;
      out.boolean = (tag & 7) == kTagTrue;
      break;
    case kTagPoint:
      out.kind = Value::Kind::Point;
      out.known = static_cast<std::uint8_t>((tag >> 3) & 7);
      if (tag & kTagSenderFrame) {
        out.sender_frame = static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[pos]) |
                                                      (static_cast<std::uint8_t>(b[pos + 1]) << 8));
        pos += 2;
        out.after_round = (tag & kTagAfterRound) != 0;
      }
      for (int i = 0; i < 3; ++i) {
        if (out.known & (1u << i)) {
          out.v[i] = get_double(b, pos);
          pos += 8;
        }
      }
      break;
    default: internal_error("a corrupt state encoding (unknown value tag)", __FILE__, __LINE__);
  }
  return pos;
}

State initial_state(const Model& m) {
  State s;
  for (const auto& p : m.procs) {
    s.loc.push_back(static_cast<std::uint16_t>(p.cfa.entry));
    s.last.push_back(kNoMotion);
    s.waited.push_back(0);
    s.remaining.push_back(ExactTime::zero());
  }
  s.slots.assign(m.total_slots, Value::unknown());
  return s;
}

void encode_state(const Model& m, const State& s, std::string& out) {
  const std::size_t bound = max_encoded_bytes(m);
  constexpr std::size_t kStack = 1024;
  if (bound <= kStack) {
    char buf[kStack];
    out.append(buf, static_cast<std::size_t>(put_state(m, s, buf) - buf));
  } else {
    std::string big(bound, '\0');
    out.append(big.data(), static_cast<std::size_t>(put_state(m, s, big.data()) - big.data()));
  }
}

void decode_state(const Model& m, std::string_view b, State& out) {
  const std::size_t n = m.procs.size();
  out.loc.resize(n);
  out.last.resize(n);
  out.waited.resize(n);
  out.remaining.assign(n, ExactTime::zero());
  // Per process, whether its motion is in progress (timed models only: no allocation otherwise).
  std::vector<std::uint8_t> in_progress(m.timed ? n : 0, 0);
  out.slots.resize(m.total_slots);  // every slot is written below: decoded, or Unknown when dead
  BitReader header(b);
  for (std::size_t p = 0; p < n; ++p) {
    const auto& pm = m.procs[p];
    const unsigned w = loc_bits(pm);
    const std::uint16_t loc = header.get(w);
    out.loc[p] = loc;
    out.last[p] = kNoMotion;
    if (loc == kTerminated || pm.data.last_live[loc]) out.last[p] = header.get(w);
    out.waited[p] = 0;
    // One bit: the reader returns all ones (0xFFFF) for 1.
    if (loc != kTerminated && pm.locs[loc].kind == LocKind::Receive) out.waited[p] = header.get(1) != 0;
    if (m.timed && loc != kTerminated && pm.locs[loc].kind == LocKind::Motion) in_progress[p] = header.get(1) != 0;
  }
  std::size_t pos = header.byte_end();
  for (std::size_t p = 0; p < in_progress.size(); ++p) {
    if (!in_progress[p]) continue;
    out.remaining[p].num = get_int(b, pos);
    out.remaining[p].den = get_int(b, pos + 8);
    pos += 16;
  }
  for (std::size_t p = 0; p < n; ++p) {
    const auto& pm = m.procs[p];
    const std::uint16_t loc = out.loc[p];
    Value* slots = out.slots.data() + pm.slot_base;
    const std::size_t end = pm.data.slot_names.size();
    if (loc == kTerminated) {
      for (std::size_t i = 0; i < end; ++i) slots[i] = Value::unknown();
      continue;
    }
    const auto& live = pm.data.live[loc];
    for (std::size_t i = 0; i < end; ++i) {
      if (i < live.size() && live[i]) pos = decode_value(b, pos, slots[i]);
      else slots[i] = Value::unknown();
    }
  }
  PGCD_CHECK(pos == b.size(), "a corrupt state encoding (its length)");
}

}  // namespace pgcd::checker
