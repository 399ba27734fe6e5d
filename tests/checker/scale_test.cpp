// The explorer's scale features: the concurrent visited set (claim / commit), the compact
// parent links, hash compaction (same answers on small models, and labelled as not exhaustive), and
// the memory budget (exit 3, never an out-of-memory crash). -j 1 against -j N on the random corpus is
// in por_test.cpp (ParallelSearch).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "parent_index.h"
#include "state_store.h"
#include "test_support.h"

namespace pgcd::checker::testing {
namespace {

// Strings built with a stream: concatenation here trips GCC 12's -Wrestrict false positive.
template <typename... T>
std::string cat(const T&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

// Claims from several threads, in any interleaving, give the ids of a sequential insertion.
TEST(ConcurrentStore, ClaimAndCommitNumberLikeSequentialInsertion) {
  for (auto mode : {StateStore::Mode::Lossless, StateStore::Mode::HashCompact}) {
    StateStore seq(mode), par(mode);
    for (int i = 0; i < 300; ++i) {
      const std::string s = cat("old-", i);
      seq.insert(s);
      par.insert(s);
    }
    // Candidates with many duplicates, of stored states and of each other.
    std::vector<std::string> cands;
    for (int i = 0; i < 20000; ++i) cands.push_back(cat(i % 3 ? "new-" : "old-", (i * 7919) % 1500));
    std::vector<std::uint64_t> hashes;
    for (const auto& c : cands) hashes.push_back(StateStore::hash(c));
    ASSERT_TRUE(par.prepare_batch(cands.size()));
    std::vector<StateStore::Claim> claims(cands.size());
    const std::function<std::string_view(std::uint32_t)> cb = [&](std::uint32_t k) { return std::string_view(cands[k]); };
    const std::function<std::uint64_t(std::uint32_t)> ch = [&](std::uint32_t k) { return hashes[k]; };
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        // Each thread takes every fourth candidate, from the back, to mix the order of the claims.
        for (std::size_t k = cands.size() - 1 - static_cast<std::size_t>(t); k < cands.size(); k -= 4) {
          claims[k] = par.claim(cands[k], hashes[k], static_cast<std::uint32_t>(k), cb, ch);
          if (k < 4) break;
        }
      });
    for (auto& th : threads) th.join();
    // Before any commit, owns() tells the new states (the parallel explorer commits only those).
    std::vector<std::pair<StateId, bool>> wants;
    for (const auto& c : cands) wants.push_back(seq.insert(c));
    for (std::size_t k = 0; k < cands.size(); ++k)
      ASSERT_EQ(claims[k].kind == StateStore::Claim::Marked &&
                    par.owns(claims[k].value, static_cast<std::uint32_t>(k), hashes[k]),
                wants[k].second)
          << k;
    for (std::size_t k = 0; k < cands.size(); ++k) {
      const auto want = wants[k];
      std::pair<StateId, bool> got;
      if (claims[k].kind == StateStore::Claim::Found) got = {claims[k].value, false};
      else got = par.commit(claims[k].value, static_cast<std::uint32_t>(k), cands[k], hashes[k]);
      ASSERT_EQ(got, want) << k;
    }
    EXPECT_EQ(par.size(), seq.size());
    for (const auto& c : cands) EXPECT_EQ(par.find(c), seq.find(c));
    if (mode == StateStore::Mode::Lossless) {
      for (StateId id = 0; id < seq.size(); id += 37) EXPECT_EQ(par.bytes(id), seq.bytes(id));
    }
  }
}

TEST(ConcurrentStore, LongStatesAndManyBlocks) {
  StateStore store;
  std::vector<std::string> states;
  for (int i = 0; i < 40000; ++i) states.push_back(cat(std::string(static_cast<std::size_t>(i % 400), 'x'), i));
  for (std::size_t i = 0; i < states.size(); ++i) ASSERT_EQ(store.insert(states[i]), std::make_pair(static_cast<StateId>(i), true));
  for (std::size_t i = 0; i < states.size(); i += 13) {
    EXPECT_EQ(store.bytes(static_cast<StateId>(i)), states[i]);
    EXPECT_EQ(store.find(states[i]), static_cast<StateId>(i));
  }
}

TEST(ParentIndexTest, ParentsFromChildCounts) {
  // State p has p % 5 children (and states 7, 8, 64 and 2999 have 300, 15, 16 and 14: the four-bit
  // count's escape at 15 and the side list, at even and odd states and at a checkpoint).
  ParentIndex idx;
  std::vector<StateId> parent{0};
  for (StateId p = 0; p < 3000; ++p) {
    const std::uint32_t n =
        p == 7 ? 300 : p == 8 ? 15 : p == 64 ? 16 : p == 2999 ? 14 : (p == 0 ? 2 : p % 5);
    idx.push(n);
    for (std::uint32_t k = 0; k < n; ++k) parent.push_back(p);
  }
  for (StateId c = 1; c < parent.size(); ++c) ASSERT_EQ(idx.parent_of(c), parent[c]) << c;
}

Loaded hand_made(const std::vector<std::string>& specs) {
  std::vector<std::pair<std::string, std::string>> procs;
  for (const auto& s : specs) procs.push_back({s.substr(0, s.find('=')), program_path(s.substr(s.find('=') + 1))});
  return load(procs);
}

CheckResult run(const Loaded& l, bool hash_compact, unsigned jobs = 1, bool por = true) {
  CheckOptions o;
  o.hash_compact = hash_compact;
  o.jobs = jobs;
  o.partial_order_reduction = por;
  frontend::Diagnostics diags;
  return check_communication(l.system, o, diags);
}

// On small models a 64-bit hash collision is practically impossible: the same states, verdict,
// combinations and trace length as the lossless store, and the result says it is not exhaustive.
TEST(HashCompact, SameAnswersOnSmallModelsAndLabelled) {
  const std::vector<std::vector<std::string>> systems = {
      {"A=blocked-in-motion-a.pgcd", "B=blocked-in-motion-b.pgcd"},
      {"A=crossed-sends-a.pgcd", "B=crossed-sends-b.pgcd"},
      {"A=idle-forever-a.pgcd", "B=idle-forever-b.pgcd"},
      {"A=send-to-terminated-a.pgcd", "B=send-to-terminated-b.pgcd"},
      {"A=third-iteration-a.pgcd", "B=third-iteration-b.pgcd"},
      {"A=wrong-sender-a.pgcd", "B=wrong-sender-b.pgcd", "C=wrong-sender-c.pgcd"},
      {"A=zeno-ping-pong-a.pgcd", "B=zeno-ping-pong-b.pgcd"},
  };
  int deadlocks = 0, zenos = 0;
  for (const auto& specs : systems) {
    const Loaded l = hand_made(specs);
    for (bool por : {true, false})
      for (unsigned jobs : {1u, 2u}) {
        const CheckResult full = run(l, false, 1, por);
        const CheckResult hc = run(l, true, jobs, por);
        EXPECT_TRUE(full.exhaustive);
        EXPECT_EQ(full.omission_probability, 0.0);
        EXPECT_FALSE(hc.exhaustive) << specs[0];
        EXPECT_GT(hc.omission_probability, 0.0) << specs[0];
        EXPECT_LT(hc.omission_probability, 1e-12) << specs[0];
        EXPECT_EQ(hc.verdict, full.verdict) << specs[0];
        EXPECT_EQ(hc.stats.states, full.stats.states) << specs[0];
        EXPECT_EQ(hc.stats.transitions, full.stats.transitions) << specs[0];
        EXPECT_EQ(hc.deadlock_states, full.deadlock_states) << specs[0];
        EXPECT_TRUE(hc.combinations == full.combinations) << specs[0];
        ASSERT_EQ(hc.trace.size(), full.trace.size()) << specs[0];
        for (std::size_t i = 0; i < hc.trace.size(); ++i) EXPECT_EQ(hc.trace[i].text, full.trace[i].text) << specs[0];
        EXPECT_EQ(hc.lasso_start, full.lasso_start) << specs[0];
        EXPECT_EQ(hc.final_state.size(), full.final_state.size()) << specs[0];
        bool labelled = false;
        for (const auto& w : hc.warnings) labelled |= w.kind == "not-exhaustive";
        EXPECT_TRUE(labelled) << specs[0];
        deadlocks += full.verdict == Verdict::Deadlock;
        zenos += full.verdict == Verdict::Zeno;
      }
  }
  EXPECT_GT(deadlocks, 0);
  EXPECT_GT(zenos, 0);
}

struct Cli {
  int status = -1;
  std::string out;
};

Cli pgcd_mc(const std::string& args) {
  static int call = 0;
  const std::string out = cat(::testing::TempDir(), "/pgcd_scale_", ::getpid(), "_", ++call, ".txt");
  const std::string cmd = cat("cd '", PGCD_SOURCE_ROOT, "' && '", PGCD_MC_BINARY, "' ", args, " >'", out, "' 2>/dev/null");
  const int rc = std::system(cmd.c_str());
  Cli r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(out);
  std::ostringstream s;
  s << in.rdbuf();
  r.out = s.str();
  std::remove(out.c_str());
  return r;
}

const std::string kFetch = "A=models/fetch/arm.pgcd C=models/fetch/cart.pgcd";

TEST(HashCompact, CliSaysNotExhaustive) {
  const Cli text = pgcd_mc(cat("--deadlock ", kFetch, " --hash-compact"));
  EXPECT_EQ(text.status, 0);  // documented: no violation found, probabilistically
  EXPECT_NE(text.out.find("probabilistic: not exhaustive, hash compaction; omission probability <= "), std::string::npos)
      << text.out;
  EXPECT_EQ(text.out.find("(ok)"), std::string::npos) << text.out;
  const Cli json = pgcd_mc(cat("--deadlock ", kFetch, " --hash-compact --json"));
  EXPECT_EQ(json.status, 0);
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j.at("exhaustive"), false);
  EXPECT_GT(j.at("omission_probability").get<double>(), 0.0);
  EXPECT_EQ(j.at("combinations").size(), 5u);
  const auto full = nlohmann::json::parse(pgcd_mc(cat("--deadlock ", kFetch, " --json")).out);
  EXPECT_EQ(full.at("exhaustive"), true);
  EXPECT_EQ(full.at("omission_probability").get<double>(), 0.0);
  EXPECT_EQ(full.at("combinations"), j.at("combinations"));
}

// A budget far below what the search needs: Unknown with the memory reason, exit 3, for every -j.
TEST(MemoryBudget, SmallLimitEndsUnknown) {
  std::string procs;
  const std::string dir = cat(::testing::TempDir(), "/pgcd_scale_pairs_", ::getpid());
  ASSERT_EQ(std::system(cat("mkdir -p '", dir, "'").c_str()), 0);
  for (int i = 0; i < 6; ++i) {
    const std::string a = cat("A", i), b = cat("B", i);
    std::ofstream(cat(dir, "/", a, ".pgcd")) << "while (true) {\n  send(" << b
                                              << ", ping, 1);\n  receive(Idle) {\n    case pong() => skip;\n  }\n  Work();\n}\n";
    std::ofstream(cat(dir, "/", b, ".pgcd")) << "while (true) {\n  receive(Idle) {\n    case ping(x) => skip;\n  }\n  skip;\n  Step();\n  send("
                                              << a << ", pong);\n}\n";
    procs += cat(" ", a, "='", dir, "/", a, ".pgcd' ", b, "='", dir, "/", b, ".pgcd'");
  }
  for (const std::string jobs : {"1", "2"}) {
    for (const std::string mode : {"", " --hash-compact"}) {
      const Cli r = pgcd_mc(cat("--deadlock", procs, " --no-por --max-memory 1 --json -j ", jobs, mode));
      EXPECT_EQ(r.status, 3) << jobs << mode;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j.at("verdict"), "unknown");
      EXPECT_EQ(j.at("complete"), false);
      EXPECT_NE(j.at("reason").get<std::string>().find("memory limit"), std::string::npos);
      // The estimate is checked between chunks: it may exceed the budget by one chunk at most.
      EXPECT_LT(j.at("stats").at("peak_memory_bytes").get<double>(), 8.0 * 1048576);
    }
  }
  EXPECT_EQ(std::system(cat("rm -rf '", dir, "'").c_str()), 0);
}

}  // namespace
}  // namespace pgcd::checker::testing
