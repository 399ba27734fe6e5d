// The state encoding (canonical under liveness) and the visited set.
#include "state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "model.h"
#include "state_store.h"
#include "test_support.h"

namespace pgcd::checker {
namespace {

TEST(StateStore, InsertFindAndGrow) {
  StateStore store;
  for (int i = 0; i < 5000; ++i) {
    const std::string s = "state-" + std::to_string(i);
    const auto [id, fresh] = store.insert(s);
    EXPECT_TRUE(fresh);
    EXPECT_EQ(id, static_cast<StateId>(i));
  }
  EXPECT_EQ(store.size(), 5000u);
  for (int i = 0; i < 5000; i += 97) {
    const std::string s = "state-" + std::to_string(i);
    EXPECT_EQ(store.find(s), static_cast<StateId>(i));
    EXPECT_FALSE(store.insert(s).second);
    EXPECT_EQ(store.bytes(static_cast<StateId>(i)), s);
  }
  EXPECT_FALSE(store.find("state-5000"));
  EXPECT_FALSE(store.find(""));
}

// States of 255 bytes and more keep their length in a side table; bytes() must step over them inside
// a group of 16 (and across blocks) to find the states after them.
TEST(StateStore, LongStatesAmongShortOnes) {
  StateStore store;
  std::vector<std::string> states;
  for (int i = 0; i < 3000; ++i) {
    const std::size_t len = i % 7 == 3 ? 255 + static_cast<std::size_t>(i % 300) : static_cast<std::size_t>(i % 20);
    std::string s(len, static_cast<char>('a' + i % 26));
    s += std::to_string(i);
    states.push_back(s);
    ASSERT_TRUE(store.insert(s).second) << i;
  }
  for (int i = 0; i < 3000; ++i) {
    ASSERT_EQ(store.bytes(static_cast<StateId>(i)), states[static_cast<std::size_t>(i)]) << i;
    ASSERT_EQ(store.find(states[static_cast<std::size_t>(i)]), static_cast<StateId>(i)) << i;
  }
}

// shrink_to_fit gives back the end of the last block: every state is still found and read back, and
// the store keeps growing after it (a partial group moves on to the next block).
TEST(StateStore, ShrinkToFitKeepsEveryStateAndAllowsMore) {
  StateStore store;
  auto state = [](int i) {
    std::string r = std::to_string(i);
    r.append(static_cast<std::size_t>(i % 13), 'x');
    return r;
  };
  for (int i = 0; i < 2003; ++i) ASSERT_TRUE(store.insert(state(i)).second);
  const std::size_t before = store.memory_bytes();
  store.shrink_to_fit();
  EXPECT_LT(store.memory_bytes(), before);
  for (int i = 0; i < 2003; ++i) ASSERT_EQ(store.bytes(static_cast<StateId>(i)), state(i)) << i;
  for (int i = 2003; i < 3000; ++i) ASSERT_TRUE(store.insert(state(i)).second);
  store.shrink_to_fit();
  for (int i = 0; i < 3000; ++i) {
    ASSERT_EQ(store.bytes(static_cast<StateId>(i)), state(i)) << i;
    ASSERT_EQ(store.find(state(i)), static_cast<StateId>(i)) << i;
  }
}

// A growth for a batch (prepare_batch) with a parallel runner rehashes on several threads at once,
// compare-and-swap into the new table: every state is found again afterwards, and none twice.
TEST(StateStore, ParallelRehashFindsEveryState) {
  StateStore store;
  const int n = 300'000;  // the parallel rehash starts at 4 pieces of 2^16 states
  auto key = [](int i) {
    std::string r = std::to_string(i);
    r.push_back('p');
    return r;
  };
  for (int i = 0; i < n; ++i) ASSERT_TRUE(store.insert(key(i)).second);
  const StateStore::ParallelFor par = [](std::size_t count, const std::function<void(std::size_t, std::size_t)>& body) {
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < 3; ++t) threads.emplace_back([&, t] { body(count * t / 3, count * (t + 1) / 3); });
    for (auto& th : threads) th.join();
  };
  const std::size_t before = store.memory_bytes();
  ASSERT_TRUE(store.prepare_batch(static_cast<std::size_t>(n), &par));
  EXPECT_GT(store.memory_bytes(), before);  // it grew
  for (int i = 0; i < n; ++i) ASSERT_EQ(store.find(key(i)), static_cast<StateId>(i)) << i;
  for (int i = n; i < n + 1000; ++i) ASSERT_EQ(store.insert(key(i)), std::make_pair(static_cast<StateId>(i), true));
  EXPECT_FALSE(store.find("-1p"));
}

TEST(StateEncoding, RoundTripsAndDropsDeadValues) {
  // i is read by the loop condition and the motion; after the loop it is dead.
  frontend::Diagnostics diags;
  auto p = frontend::parse_program_text("i = 0; while (i < 3) { Step(i); i = i + 1; } Fold;", "enc.pgcd", diags);
  ASSERT_TRUE(p);
  std::vector<Warning> warnings;
  const Model m = build_model({{"A", &*p}}, DataSemantics::Tracked, diags, warnings);
  ASSERT_FALSE(diags.has_errors());
  ASSERT_EQ(m.total_slots, 1u);

  State s = initial_state(m);
  std::string a;
  encode_state(m, s, a);
  State back;
  decode_state(m, a, back);
  EXPECT_EQ(back, s);

  // At the loop head i is live: different values, different states.
  const auto& locs = m.procs[0].cfa.locs;
  std::uint16_t head = 0, fold = 0;
  for (std::size_t k = 0; k < locs.size(); ++k) {
    if (locs[k].kind == LocKind::Branch) head = static_cast<std::uint16_t>(k);
    if (locs[k].kind == LocKind::Motion && locs[k].motion == "Fold") fold = static_cast<std::uint16_t>(k);
  }
  s.loc[0] = head;
  s.slots[0] = Value::number(1);
  std::string h1, h2;
  encode_state(m, s, h1);
  s.slots[0] = Value::number(2);
  encode_state(m, s, h2);
  EXPECT_NE(h1, h2);
  decode_state(m, h2, back);
  EXPECT_EQ(back.slots[0], Value::number(2));

  // At Fold i is dead: the value is not stored, so the two states are one.
  s.loc[0] = fold;
  std::string f1, f2;
  s.slots[0] = Value::number(1);
  encode_state(m, s, f1);
  s.slots[0] = Value::number(2);
  encode_state(m, s, f2);
  EXPECT_EQ(f1, f2);
}

// Numbers that are small integers (loop counters, lap counts) take 1 or 3 bytes instead of 9, and
// every double comes back bit for bit: -0.0 is not 0, and 0.5, 32767.5, 40000, NaN and infinities keep
// their 8 bytes. Two different doubles never share an encoding (the store compares encodings).
TEST(StateEncoding, NumbersRoundTripBitForBitInTheirShortestForm) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const struct {
    double d;
    std::size_t bytes;
  } cases[] = {{0.0, 1},     {1.0, 1},     {31.0, 1},      {-0.0, 9},      {32.0, 3},    {-1.0, 3},
               {-32768.0, 3}, {32767.0, 3}, {32768.0, 9},  {-32769.0, 9},  {0.5, 9},     {32767.5, 9},
               {1e300, 9},   {nan, 9},     {inf, 9},       {-inf, 9},      {4.0e-320, 9}};
  std::vector<std::string> encodings;
  for (const auto& c : cases) {
    std::string enc;
    encode_value(Value::number(c.d), enc);
    EXPECT_EQ(enc.size(), c.bytes) << c.d;
    Value back;
    EXPECT_EQ(decode_value(enc, 0, back), enc.size()) << c.d;
    EXPECT_EQ(back.kind, Value::Kind::Number);
    EXPECT_EQ(std::memcmp(&back.v[0], &c.d, sizeof c.d), 0) << c.d << " came back as " << back.v[0];
    for (const auto& other : encodings) EXPECT_NE(enc, other) << c.d;
    encodings.push_back(enc);
  }
}

// In a state the values are prefix codes in one bit stream with the locations (state.h): Unknown and
// booleans take 3 bits, integers 0..7 four, anything else 3 bits and its byte encoding. Every kind comes
// back exactly (a double bit for bit, a point with its known coordinates and its sender's frame), two
// values never share an encoding, and the short codes make a state of four small counters 3 bytes long.
TEST(StateEncoding, ValuesInTheBitStreamRoundTripAndStayDistinct) {
  frontend::Diagnostics diags;
  auto p = frontend::parse_program_text("a = 0; b = 0; c = 0; d = 0; while (true) { Step(a, b, c, d); }", "bits.pgcd",
                                        diags);
  ASSERT_TRUE(p);
  std::vector<Warning> warnings;
  const Model m = build_model({{"A", &*p}}, DataSemantics::Tracked, diags, warnings);
  ASSERT_FALSE(diags.has_errors());
  ASSERT_EQ(m.total_slots, 4u);
  std::uint16_t step = 0;
  const auto& locs = m.procs[0].cfa.locs;
  for (std::size_t k = 0; k < locs.size(); ++k)
    if (locs[k].kind == LocKind::Motion) step = static_cast<std::uint16_t>(k);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(m.procs[0].data.live[step][i]) << i;

  Value far = Value::point({1.5, std::nullopt, -0.0});
  far.sender_frame = 2;
  far.after_round = true;
  const std::vector<Value> values = {Value::unknown(),       Value::from_bool(false), Value::from_bool(true),
                                     Value::number(0),       Value::number(7),        Value::number(8),
                                     Value::number(31),      Value::number(-1),       Value::number(-0.0),
                                     Value::number(1e300),   Value::number(0.25),     Value::point({0, 1, 2}),
                                     Value::point({std::nullopt, std::nullopt, std::nullopt}), far};
  State s = initial_state(m);
  s.loc[0] = step;
  std::vector<std::string> seen;
  for (std::size_t k = 0; k < values.size(); ++k) {
    // The value under test in slot 1, between neighbours that shift it to every bit offset.
    s.slots = {Value::number(static_cast<double>(k % 8)), values[k], Value::from_bool(k % 2 == 0),
               values[(k + 5) % values.size()]};
    std::string enc;
    encode_state(m, s, enc);
    State back;
    decode_state(m, enc, back);
    ASSERT_EQ(back, s) << k;
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_EQ(std::memcmp(&back.slots[i].v, &s.slots[i].v, sizeof s.slots[i].v), 0) << k << " " << i;
    for (const auto& other : seen) EXPECT_NE(enc, other) << k;
    seen.push_back(enc);
  }
  // Four small counters and a location of 3 bits: 3 + 16 bits.
  s.slots = {Value::number(1), Value::number(2), Value::number(3), Value::number(4)};
  std::string small;
  encode_state(m, s, small);
  EXPECT_EQ(small.size(), 3u);
}

}  // namespace
}  // namespace pgcd::checker
