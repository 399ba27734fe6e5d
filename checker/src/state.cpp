#include "state.h"

#include <cassert>
#include <cstring>

#include "model.h"

namespace pgcd::checker {

namespace {

// Tags: the low 3 bits are the kind; for points bits 3-5 are the known-coordinate mask.
enum : std::uint8_t { kTagUnknown = 0, kTagNumber = 1, kTagFalse = 2, kTagTrue = 3, kTagPoint = 4 };

void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xFF));
  out.push_back(static_cast<char>(v >> 8));
}

std::uint16_t get_u16(std::string_view b, std::size_t pos) {
  return static_cast<std::uint16_t>(static_cast<std::uint8_t>(b[pos]) |
                                    (static_cast<std::uint8_t>(b[pos + 1]) << 8));
}

void put_double(std::string& out, double d) {
  char buf[sizeof(double)];
  std::memcpy(buf, &d, sizeof d);
  out.append(buf, sizeof buf);
}

double get_double(std::string_view b, std::size_t pos) {
  double d;
  std::memcpy(&d, b.data() + pos, sizeof d);
  return d;
}

// Locations (and last motions) of a process with fewer than 255 CFA locations take one byte, 0xFF
// standing for kTerminated / kNoMotion; larger processes take two.
bool narrow(const ProcessModel& pm) { return pm.locs.size() < 0xFF; }

void put_loc(std::string& out, std::uint16_t v, bool one_byte) {
  if (one_byte) out.push_back(static_cast<char>(v == 0xFFFF ? 0xFF : v));
  else put_u16(out, v);
}

std::uint16_t get_loc(std::string_view b, std::size_t& pos, bool one_byte) {
  if (one_byte) {
    const auto v = static_cast<std::uint8_t>(b[pos++]);
    return v == 0xFF ? std::uint16_t{0xFFFF} : v;
  }
  const std::uint16_t v = get_u16(b, pos);
  pos += 2;
  return v;
}

}  // namespace

void encode_value(const Value& v, std::string& out) {
  switch (v.kind) {
    case Value::Kind::Unknown: out.push_back(static_cast<char>(kTagUnknown)); break;
    case Value::Kind::Number:
      out.push_back(static_cast<char>(kTagNumber));
      put_double(out, v.v[0]);
      break;
    case Value::Kind::Bool: out.push_back(static_cast<char>(v.boolean ? kTagTrue : kTagFalse)); break;
    case Value::Kind::Point:
      out.push_back(static_cast<char>(kTagPoint | (v.known << 3)));
      for (int i = 0; i < 3; ++i)
        if (v.known & (1u << i)) put_double(out, v.v[i]);
      break;
  }
}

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
    case kTagFalse:
    case kTagTrue:
      out.kind = Value::Kind::Bool;
      out.boolean = (tag & 7) == kTagTrue;
      break;
    case kTagPoint:
      out.kind = Value::Kind::Point;
      out.known = static_cast<std::uint8_t>(tag >> 3);
      for (int i = 0; i < 3; ++i) {
        if (out.known & (1u << i)) {
          out.v[i] = get_double(b, pos);
          pos += 8;
        }
      }
      break;
    default: assert(false && "corrupt state encoding");
  }
  return pos;
}

State initial_state(const Model& m) {
  State s;
  for (const auto& p : m.procs) {
    s.loc.push_back(static_cast<std::uint16_t>(p.cfa.entry));
    s.last.push_back(kNoMotion);
  }
  s.slots.assign(m.total_slots, Value::unknown());
  return s;
}

void encode_state(const Model& m, const State& s, std::string& out) {
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    const bool one = narrow(pm);
    const std::uint16_t loc = s.loc[p];
    put_loc(out, loc, one);
    if (loc == kTerminated) {
      put_loc(out, s.last[p], one);  // parked: the last motion is all that remains of the process
      continue;
    }
    if (pm.data.last_live[loc]) put_loc(out, s.last[p], one);
    const auto& live = pm.data.live[loc];
    for (std::size_t i = 0; i < live.size(); ++i)
      if (live[i]) encode_value(s.slots[pm.slot_base + i], out);
  }
}

void decode_state(const Model& m, std::string_view b, State& out) {
  const std::size_t n = m.procs.size();
  out.loc.resize(n);
  out.last.resize(n);
  out.slots.assign(m.total_slots, Value::unknown());
  std::size_t pos = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const auto& pm = m.procs[p];
    const bool one = narrow(pm);
    const std::uint16_t loc = get_loc(b, pos, one);
    out.loc[p] = loc;
    out.last[p] = kNoMotion;
    if (loc == kTerminated) {
      out.last[p] = get_loc(b, pos, one);
      continue;
    }
    if (pm.data.last_live[loc]) out.last[p] = get_loc(b, pos, one);
    const auto& live = pm.data.live[loc];
    for (std::size_t i = 0; i < live.size(); ++i)
      if (live[i]) pos = decode_value(b, pos, out.slots[pm.slot_base + i]);
  }
  assert(pos == b.size());
}

}  // namespace pgcd::checker
