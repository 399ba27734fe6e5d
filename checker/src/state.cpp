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



double get_double(std::string_view b, std::size_t pos) {
  double d;
  std::memcpy(&d, b.data() + pos, sizeof d);
  return d;
}

// Locations (and last motions) take w = ProcessModel::loc_bits = bit_width(locations) bits; the
// all-ones value, which no location has, stands for kTerminated / kNoMotion.

// Bytes in stream order as a little-endian word (and back: the same swap).
std::uint64_t le64(std::uint64_t x) {
  if constexpr (std::endian::native == std::endian::big) return __builtin_bswap64(x);
  return x;
}

// Writes a bit stream into 64-bit words (not through a char pointer: a char store may alias anything,
// so the compiler reloaded the state and the model after every byte, most of the encoder's time).
class BitWriter {
 public:
  explicit BitWriter(std::uint64_t* words) : w_(words), begin_(words) {}
  // A location of w <= 16 bits; 0xFFFF (kTerminated, kNoMotion) is written as all ones.
  void put(std::uint16_t v, unsigned w) {
    const std::uint32_t mask = (1u << w) - 1;
    bits(v == 0xFFFF ? mask : (v & mask), w);
  }
  // The low w <= 32 bits of v.
  void bits(std::uint64_t v, unsigned w) {
    v &= (std::uint64_t{1} << w) - 1;
    acc_ |= v << bits_;  // bits_ < 64: the bits past the word are carried below
    bits_ += w;
    if (bits_ >= 64) {
      *w_++ = le64(acc_);
      bits_ -= 64;
      acc_ = bits_ ? v >> (w - bits_) : 0;
    }
  }
  void bits64(std::uint64_t v) {
    bits(v & 0xFFFFFFFFu, 32);
    bits(v >> 32, 32);
  }
  std::size_t bit_position() const { return static_cast<std::size_t>(w_ - begin_) * 64 + bits_; }
  // Writes the last partial word (zero padded); returns the length of the stream in bytes.
  std::size_t finish() {
    const std::size_t n = static_cast<std::size_t>(w_ - begin_) * 8 + (bits_ + 7) / 8;
    if (bits_ > 0) *w_++ = le64(acc_);
    acc_ = 0;
    bits_ = 0;
    return n;
  }

 private:
  std::uint64_t* w_;
  std::uint64_t* begin_;
  std::uint64_t acc_ = 0;
  unsigned bits_ = 0;
};

class BitReader {
 public:
  // A short state is copied into a zero-padded buffer first, so that every read is one unaligned
  // 8-byte load (states are about as long as a load: with bounds checks most reads went byte by byte).
  explicit BitReader(std::string_view b) : b_(b) {
    if (b.size() + 8 <= sizeof buf_) {
      if (!b.empty()) std::memcpy(buf_, b.data(), b.size());
      std::memset(buf_ + b.size(), 0, 8);
      padded_ = b.size() + 8;
    }
  }
  // A location of w <= 16 bits (all ones: 0xFFFF).
  std::uint16_t get(unsigned w) {
    const std::uint32_t mask = (1u << w) - 1;
    const auto v = static_cast<std::uint32_t>(bits(w));
    return v == mask ? std::uint16_t{0xFFFF} : static_cast<std::uint16_t>(v);
  }
  // The next w <= 32 bits (zeros past the end: the caller checks the length at the end).
  std::uint64_t bits(unsigned w) {
    const std::size_t i = pos_ >> 3;
    std::uint64_t x = 0;
    if (i + 8 <= padded_) {
      std::memcpy(&x, buf_ + i, 8);
      x = le64(x);
    } else if (i + 8 <= b_.size()) {
      std::memcpy(&x, b_.data() + i, 8);
      x = le64(x);
    } else {
      for (std::size_t k = 0; i + k < b_.size(); ++k)
        x |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b_[i + k])) << (8 * k);
    }
    const std::uint64_t v = (x >> (pos_ & 7)) & ((std::uint64_t{1} << w) - 1);
    pos_ += w;
    return v;
  }
  std::uint64_t bits64() {
    const std::uint64_t lo = bits(32);
    return lo | (bits(32) << 32);
  }
  std::size_t byte_end() const { return (pos_ + 7) >> 3; }

 private:
  std::string_view b_;
  std::size_t pos_ = 0;
  std::size_t padded_ = 0;  // bytes of buf_ that may be read: the state and 8 zeros (0: not copied)
  char buf_[256];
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

// In a state's bit stream a value is a prefix code (bits in stream order): 0 then 3 bits, a number
// that is exactly an integer in [0, 7]; 1 00 Unknown; 1 10 false; 1 01 true; 1 11 then the bytes of
// put_value (its tag and payload, 8 bits each) for anything else. Each value has one code (the long
// form is never used for what has a short one), so the encoding stays canonical.
enum : std::uint64_t { kCodeUnknown = 0b001, kCodeFalse = 0b011, kCodeTrue = 0b101, kCodeLong = 0b111 };

void put_value_bits(const Value& v, BitWriter& w) {
  std::int32_t i = 0;
  switch (v.kind) {
    case Value::Kind::Unknown: w.bits(kCodeUnknown, 3); return;
    case Value::Kind::Bool: w.bits(v.boolean ? kCodeTrue : kCodeFalse, 3); return;
    case Value::Kind::Number:
      if (as_int16(v.v[0], i) && i >= 0 && i <= 7) {
        w.bits(static_cast<std::uint64_t>(i) << 1, 4);
        return;
      }
      break;
    case Value::Kind::Point: break;
  }
  char buf[kMaxValueBytes];
  const char* end = put_value(v, buf);
  w.bits(kCodeLong, 3);
  for (const char* c = buf; c != end; ++c) w.bits(static_cast<std::uint8_t>(*c), 8);
}

// The payload bytes after a long-form tag byte.
std::size_t payload_bytes(std::uint8_t tag) {
  switch (tag & 7) {
    case kTagNumber: return sizeof(double);
    case kTagSmallInt: return 0;
    case kTagInt16: return 2;
    case kTagPoint:
      return ((tag & kTagSenderFrame) ? 2 : 0) +
             sizeof(double) * static_cast<std::size_t>(std::popcount(static_cast<unsigned>((tag >> 3) & 7)));
    default: internal_error("a corrupt state encoding (a value with a short code in long form)", __FILE__, __LINE__);
  }
}

void get_value_bits(BitReader& r, Value& out) {
  if ((r.bits(1) & 1) == 0) {
    out = Value{};
    out.kind = Value::Kind::Number;
    out.v[0] = static_cast<double>(r.bits(3));
    return;
  }
  switch (r.bits(2)) {
    case 0: out = Value{}; return;
    case 1: out = Value::from_bool(false); return;
    case 2: out = Value::from_bool(true); return;
    default: break;
  }
  char buf[kMaxValueBytes];
  buf[0] = static_cast<char>(r.bits(8));
  const std::size_t n = payload_bytes(static_cast<std::uint8_t>(buf[0]));
  for (std::size_t k = 0; k < n; ++k) buf[1 + k] = static_cast<char>(r.bits(8));
  decode_value(std::string_view(buf, 1 + n), 0, out);
  PGCD_CHECK(out.kind != Value::Kind::Number || (buf[0] & 7) != kTagSmallInt || (static_cast<std::uint8_t>(buf[0]) >> 3) > 7,
             "a corrupt state encoding (a small number in long form)");
}

// Writes the encoding of `s` into `words`, which have room for max_encoded_bytes(m) plus a word;
// returns its length in bytes (the stream is the words' bytes in memory order). With `ends`, ends[p] is
// the bit where process p's part of the stream ends (the parts are contiguous, in process order).
std::size_t put_state(const Model& m, const State& s, std::uint64_t* words, std::uint32_t* ends) {
  using Code = ProcessModel::LocCode;
  BitWriter w(words);
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    const unsigned lw = pm.loc_bits;
    const std::uint16_t loc = s.loc[p];
    w.put(loc, lw);
    if (loc == kTerminated) {
      // Parked: the last motion is all that remains of the process.
      w.put(s.last[p], lw);
    } else {
      const Code& c = pm.codes[loc];
      const std::uint8_t f = c.flags;
      if (f & Code::kLastLive) w.put(s.last[p], lw);
      if (f & Code::kReceive) w.bits(s.waited[p] ? 1 : 0, 1);
      if (m.timed && (f & Code::kMotion)) {
        const bool running = !s.remaining[p].is_zero();
        w.bits(running ? 1 : 0, 1);
        if (running) {
          w.bits64(static_cast<std::uint64_t>(s.remaining[p].num));
          w.bits64(static_cast<std::uint64_t>(s.remaining[p].den));
        }
      }
      const Value* slots = s.slots.data() + pm.slot_base;
      for (std::uint32_t k = c.live_begin; k < c.live_end; ++k) put_value_bits(slots[pm.live_slots[k]], w);
    }
    if (ends) ends[p] = static_cast<std::uint32_t>(w.bit_position());
  }
  return w.finish();
}

// An upper bound on the length of any state's encoding: per process a location and a last motion
// of up to 16 bits each and two flag bits (5 bytes), its remaining time, and every slot's largest value.
std::size_t max_encoded_bytes(const Model& m) {
  return m.procs.size() * (5 + (m.timed ? 2 * sizeof(std::int64_t) : 0)) + m.total_slots * (kMaxValueBytes + 1);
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

void encode_state(const Model& m, const State& s, std::string& out, std::uint32_t* ends) {
  const std::size_t words = max_encoded_bytes(m) / 8 + 2;
  constexpr std::size_t kStack = 128;
  if (words <= kStack) {
    std::uint64_t buf[kStack];
    out.append(reinterpret_cast<const char*>(buf), put_state(m, s, buf, ends));
  } else {
    std::vector<std::uint64_t> big(words);
    out.append(reinterpret_cast<const char*>(big.data()), put_state(m, s, big.data(), ends));
  }
}

void decode_state(const Model& m, std::string_view b, State& out) {
  const std::size_t n = m.procs.size();
  out.loc.resize(n);
  out.last.resize(n);
  out.waited.resize(n);
  out.remaining.assign(n, ExactTime::zero());
  out.slots.resize(m.total_slots);  // every slot is written below: decoded, or Unknown when dead
  BitReader r(b);
  for (std::size_t p = 0; p < n; ++p) {
    const auto& pm = m.procs[p];
    const unsigned w = pm.loc_bits;
    const std::uint16_t loc = r.get(w);
    out.loc[p] = loc;
    out.last[p] = kNoMotion;
    out.waited[p] = 0;
    Value* slots = out.slots.data() + pm.slot_base;
    const std::size_t end = pm.data.slot_names.size();
    for (std::size_t i = 0; i < end; ++i) slots[i] = Value::unknown();
    if (loc == kTerminated) {
      out.last[p] = r.get(w);
      continue;
    }
    PGCD_CHECK(loc < pm.codes.size(), "a corrupt state encoding (a location)");
    const ProcessModel::LocCode& c = pm.codes[loc];
    const std::uint8_t f = c.flags;
    if (f & ProcessModel::LocCode::kLastLive) out.last[p] = r.get(w);
    if (f & ProcessModel::LocCode::kReceive) out.waited[p] = r.bits(1) != 0;
    if (m.timed && (f & ProcessModel::LocCode::kMotion) && r.bits(1) != 0) {
      out.remaining[p].num = static_cast<std::int64_t>(r.bits64());
      out.remaining[p].den = static_cast<std::int64_t>(r.bits64());
    }
    for (std::uint32_t k = c.live_begin; k < c.live_end; ++k) get_value_bits(r, slots[pm.live_slots[k]]);
  }
  PGCD_CHECK(r.byte_end() == b.size(), "a corrupt state encoding (its length)");
}

}  // namespace pgcd::checker
