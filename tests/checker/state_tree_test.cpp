// The tree and codes stores (checker/src/state_tree.h, both layouts): lookups, inserts of equal and
// different states, the bytes rebuilt from an entry, the entries made incrementally from another
// state, and the parts of every width (short and long leaves, one process, codes of every length).
// Whole searches against the flat store, for -j 1, 2, 3, are in por_test.cpp
// (TreeStore and CodesStore.SearchesGiveTheFlatStoresResultsForEveryJobs).
#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "explorer.h"
#include "model.h"
#include "state.h"
#include "state_store.h"
#include "state_tree.h"
#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

struct Built {
  std::deque<frontend::Program> programs;
  SystemSpec system;
  Model model;
};

void build(const std::vector<std::pair<std::string, std::string>>& texts, Built& b) {
  for (const auto& [name, text] : texts) {
    frontend::Diagnostics diags;
    auto p = frontend::parse_program_text(text, name + ".pgcd", diags);
    ASSERT_TRUE(p) << name;
    b.programs.push_back(std::move(*p));
    b.system.push_back({name, &b.programs.back()});
  }
  frontend::Diagnostics diags;
  std::vector<Warning> warnings;
  b.model = build_model(b.system, DataSemantics::Tracked, diags, warnings);
  ASSERT_FALSE(diags.has_errors());
}

// Five processes: counters (short parts), a process holding doubles (a part of more than 56 bits: a long
// leaf), and ping-pong partners.
std::vector<std::pair<std::string, std::string>> five() {
  return {{"A", "k = 0; while (true) { k = k + 1; if (k > 5) { k = 0; } send(B, ping, k); Work(k); }"},
          {"B", "while (true) { receive(Idle) { case ping(x) => { Step(x); } } }"},
          {"C", "x = 0.25; while (true) { if (more) { x = x + 0.5; } else { x = 0.25; } if (x > 3) { x = 0.125; } Move(x); }"},
          {"D", "n = 0; while (n < 3) { Turn(n); n = n + 1; } send(E, done);"},
          {"E", "receive(Idle) { case done() => skip; } Fold;"}};
}

std::vector<std::string> all_states(const Model& m, ExploreLimits limits) {
  limits.store = ExploreLimits::Store::Flat;
  const Exploration x = explore(m, limits);
  std::vector<std::string> out;
  for (StateId id = 0; id < x.store.size(); ++id) out.emplace_back(x.store.bytes(id));
  return out;
}

std::function<void(std::string_view, std::uint32_t*)> splitter(const Model& m) {
  return [&m](std::string_view b, std::uint32_t* ends) {
    State s;
    decode_state(m, b, s);
    std::string again;
    encode_state(m, s, again, ends);
  };
}

// Both layouts of the tree: the stores of Mode::Tree and Mode::Codes.
class Layouts : public ::testing::TestWithParam<StateStore::Mode> {};
INSTANTIATE_TEST_SUITE_P(TreeStore, Layouts, ::testing::Values(StateStore::Mode::Tree, StateStore::Mode::Codes),
                         [](const auto& info) { return info.param == StateStore::Mode::Tree ? "Pairs" : "Codes"; });

TEST_P(Layouts, LookupsInsertsAndBytesRoundTrip) {
  Built b;
  build(five(), b);
  const Model& m = b.model;
  ExploreLimits limits;
  limits.max_states = 20'000;
  const std::vector<std::string> states = all_states(m, limits);
  ASSERT_GT(states.size(), 2'000u);
  bool long_part = false;
  for (const auto& s : states) {
    std::vector<std::uint32_t> ends(m.procs.size());
    splitter(m)(s, ends.data());
    for (std::size_t p = 0; p < ends.size(); ++p) long_part |= ends[p] - (p ? ends[p - 1] : 0) > 56;
  }
  EXPECT_TRUE(long_part) << "no part long enough for a long leaf";

  StateStore store(GetParam(), 1'000'000, m.procs.size(), splitter(m));
  const std::size_t half = states.size() / 2;
  for (std::size_t i = 0; i < half; ++i) {
    const auto [id, fresh] = store.insert(states[i]);
    ASSERT_EQ(id, i);
    ASSERT_TRUE(fresh);
  }
  // The other half is not stored: no key, or a key that is not in the table.
  for (std::size_t i = half; i < states.size(); ++i) ASSERT_FALSE(store.find(states[i])) << i;
  for (std::size_t i = half; i < states.size(); ++i) ASSERT_EQ(store.insert(states[i]), std::make_pair(StateId(i), true));
  // Equal states: found, not inserted again.
  for (std::size_t i = 0; i < states.size(); i += 7) {
    ASSERT_EQ(store.insert(states[i]), std::make_pair(StateId(i), false)) << i;
    ASSERT_EQ(store.find(states[i]), std::optional<StateId>(StateId(i))) << i;
  }
  EXPECT_EQ(store.size(), states.size());
  // The bytes come back exactly, and match only their own state.
  std::string buf;
  for (std::size_t i = 0; i < states.size(); ++i) {
    ASSERT_EQ(store.bytes(static_cast<StateId>(i), buf), states[i]) << i;
    ASSERT_TRUE(store.matches(static_cast<StateId>(i), states[i])) << i;
    ASSERT_FALSE(store.matches(static_cast<StateId>(i), states[(i + 1) % states.size()])) << i;
  }
  // Entries made from any other state's unpacked tree (the incremental lookup) are the plain entries.
  StateTree& tree = *store.tree();
  std::mt19937 rng(16);
  StateTree::Unpacked ref;
  StateTree::Scratch scratch;
  std::vector<std::uint32_t> ends(m.procs.size());
  std::string entry, plain;
  for (int k = 0; k < 5'000; ++k) {
    const auto a = static_cast<StateId>(rng() % states.size()), c = static_cast<StateId>(rng() % states.size());
    tree.unpack(store.entry(a), ref);
    ASSERT_EQ(ref.bytes, states[a]);
    splitter(m)(states[c], ends.data());
    ASSERT_TRUE(tree.find_entry(states[c], ends.data(), &ref, scratch, entry)) << a << " " << c;
    EXPECT_EQ(entry, store.entry(c)) << a << " " << c;
    ASSERT_TRUE(tree.entry(states[c], false, plain));
    EXPECT_EQ(plain, store.entry(c));
  }
  // Sharing: far fewer leaves and nodes than states, and fewer bytes than the states' own.
  std::size_t raw = 0;
  for (const auto& s : states) raw += s.size();
  EXPECT_LT(tree.leaf_count() + tree.node_count(), states.size());
  if (GetParam() == StateStore::Mode::Codes) {
    EXPECT_LT(store.memory_bytes(), raw);
  }
  std::printf("%zu states of %.2f bytes: %zu leaves, %zu nodes, %.2f bytes per state in the store\n",
              states.size(), static_cast<double>(raw) / static_cast<double>(states.size()), tree.leaf_count(),
              tree.node_count(), static_cast<double>(store.memory_bytes()) / static_cast<double>(states.size()));
}

// A state that is not stored but whose parts all are (a new combination of known parts): lookups find
// every leaf, and the key (or a node) is missing.
TEST_P(Layouts, NewCombinationsOfKnownPartsAreNew) {
  Built b;
  build({{"P", "i = 0; while (true) { if (more) { i = i + 1; } if (i > 3) { i = 0; } Work(i); }"},
         {"Q", "j = 0; while (true) { if (more) { j = j + 1; } if (j > 3) { j = 0; } Work(j); }"},
         {"R", "while (true) { Rest; }"}},
        b);
  const Model& m = b.model;
  ExploreLimits limits;
  const std::vector<std::string> states = all_states(m, limits);
  ASSERT_GT(states.size(), 16u);
  for (std::size_t leave_out = 0; leave_out < states.size(); leave_out += 5) {
    StateStore store(GetParam(), 100'000, m.procs.size(), splitter(m));
    for (std::size_t i = 0; i < states.size(); ++i)
      if (i != leave_out) store.insert(states[i]);
    EXPECT_FALSE(store.find(states[leave_out])) << leave_out;
    const auto [id, fresh] = store.insert(states[leave_out]);
    EXPECT_TRUE(fresh);
    EXPECT_EQ(id, states.size() - 1);
    std::string buf;
    EXPECT_EQ(store.bytes(id, buf), states[leave_out]);
  }
}

// One process: the key is the leaf id (no nodes); the tree store still gives the flat store's search.
TEST(TreeStore, OneProcessAndWholeSearches) {
  Built b;
  build({{"A", "x = 0.5; i = 0; while (i < 40) { if (more) { x = x + 0.25; } Step(x); i = i + 1; }"}}, b);
  for (const bool por : {false, true}) {
    ExploreLimits flat_limits, tree_limits;
    flat_limits.partial_order_reduction = tree_limits.partial_order_reduction = por;
    flat_limits.merge_local_chains = tree_limits.merge_local_chains = por;
    flat_limits.store = ExploreLimits::Store::Flat;
    tree_limits.store = ExploreLimits::Store::Tree;
    const Exploration f = explore(b.model, flat_limits), t = explore(b.model, tree_limits);
    EXPECT_EQ(t.store.mode(), StateStore::Mode::Tree);
    ASSERT_EQ(f.store.size(), t.store.size());
    EXPECT_EQ(f.transitions, t.transitions);
    EXPECT_EQ(f.rounds, t.rounds);
    std::string buf;
    for (StateId id = 0; id < f.store.size(); ++id) ASSERT_EQ(t.store.bytes(id, buf), f.store.bytes(id)) << id;
    EXPECT_EQ(t.store.tree()->node_count(), 0u);
  }
}

// Store::Auto on `texts` (up to `max_states` states, past `past` of them) ends in `mode`, keeping every
// id: the result is the flat store's, with fewer bytes.
void expect_auto_moves_to(const std::vector<std::pair<std::string, std::string>>& texts, std::uint64_t max_states,
                          std::size_t past, StateStore::Mode mode, const char* what) {
  Built b;
  build(texts, b);
  ExploreLimits flat_limits, auto_limits;
  flat_limits.store = ExploreLimits::Store::Flat;
  flat_limits.max_states = auto_limits.max_states = max_states;
  const Exploration f = explore(b.model, flat_limits), a = explore(b.model, auto_limits);
  ASSERT_GT(f.store.size(), past);
  EXPECT_EQ(a.store.mode(), mode);
  ASSERT_EQ(f.store.size(), a.store.size());
  EXPECT_EQ(f.transitions, a.transitions);
  EXPECT_EQ(f.combos.size(), a.combos.size());
  std::string buf;
  for (StateId id = 0; id < f.store.size(); id += 7) ASSERT_EQ(a.store.bytes(id, buf), f.store.bytes(id)) << id;
  EXPECT_LT(a.store.memory_bytes(), f.store.memory_bytes());
  std::printf("%s, %zu states: %.2f bytes per state flat, %.2f in the store moved to\n", what, f.store.size(),
              static_cast<double>(f.store.memory_bytes() + f.parents.memory_bytes()) / static_cast<double>(f.store.size()),
              static_cast<double>(a.store.memory_bytes() + a.parents.memory_bytes()) / static_cast<double>(a.store.size()));
}

// Store::Auto moves a search of wide states to the tree once 65,536 states are stored. (40 processes: at
// least 40 codes of 3 bits in the codes store, more than a key and a share of the tree.)
TEST(TreeStore, AutoMovesWideSearchesToTheTree) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (int i = 0; i < 40; ++i) {
    std::string name = "W";  // (not "W" + ...: GCC 12's -Wrestrict false positive)
    name.append(std::to_string(i));
    texts.push_back({name, "k = 9; while (true) { if (more) { k = k + 1; } if (k > 12) { k = 9; } Work(k); }"});
  }
  expect_auto_moves_to(texts, 300'000, 65'536, StateStore::Mode::Tree, "40 processes");
}

// The codes layout: a process with hundreds of distinct parts takes codes of every length (3, 5, 8, 12
// and 36 bits, state_tree.cpp's write_codes); every state comes back from its entry, and entries of
// different states differ.
TEST(CodesStore, CodesOfEveryLengthRoundTrip) {
  Built b;
  build({{"A", "i = 0; while (i < 700) { Step(i); i = i + 1; }"},
         {"B", "j = 0; while (true) { if (more) { j = j + 1; } if (j > 2) { j = 0; } Work(j); }"}},
        b);
  const Model& m = b.model;
  ExploreLimits limits;
  limits.partial_order_reduction = false;
  limits.merge_local_chains = false;
  const std::vector<std::string> states = all_states(m, limits);
  ASSERT_GT(states.size(), 2'000u);
  StateStore store(StateStore::Mode::Codes, 100'000, m.procs.size(), splitter(m));
  for (std::size_t i = 0; i < states.size(); ++i) ASSERT_EQ(store.insert(states[i]), std::make_pair(StateId(i), true));
  std::set<std::size_t> lengths;
  std::set<std::string> entries;
  std::string buf;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto id = static_cast<StateId>(i);
    lengths.insert(store.entry(id).size());
    entries.emplace(store.entry(id));
    ASSERT_EQ(store.bytes(id, buf), states[i]) << i;
    ASSERT_EQ(store.insert(states[i]), std::make_pair(id, false)) << i;
  }
  EXPECT_EQ(entries.size(), states.size());
  // Two 3-bit codes fit in 1 byte; a 36-bit code with another takes 5 to 6.
  EXPECT_EQ(*lengths.begin(), 1u);
  EXPECT_GE(*lengths.rbegin(), 5u);
  EXPECT_EQ(store.tree()->node_count(), 0u);
}

// Store::Auto moves a search whose processes have few distinct parts next to their bits to the codes
// store once 1,024 states are stored, and it stays there past the tree's trial.
TEST(CodesStore, AutoMovesSearchesWithFewPartsToCodes) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (int i = 0; i < 4; ++i) {
    std::string name = "V";
    name.append(std::to_string(i));
    texts.push_back({name, "x = 0.5; while (true) { if (more) { x = x + 0.25; } if (x > 1.5) { x = 0.5; } Work(x); }"});
  }
  expect_auto_moves_to(texts, 100'000, 65'536, StateStore::Mode::Codes, "4 processes");
}

}  // namespace
}  // namespace pgcd::checker::testing
