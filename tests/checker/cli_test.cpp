// The pgcd-mc binary: exit codes, --json schema, usage errors, diagnostics.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pgcd/cli/run.h"

namespace {

struct Run {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs the built binary from the source root (so model paths are relative), capturing both streams.
Run pgcd_mc(const std::string& args) {
  // ctest runs the tests of this file as parallel processes: the capture files must be per process.
  static int call = 0;
  const std::string stem = ::testing::TempDir() + "/pgcd_mc_" + std::to_string(::getpid()) + "_" +
                           std::to_string(++call);
  const std::string out = stem + "_out.txt", err = stem + "_err.txt";
  const std::string cmd = std::string("cd '") + PGCD_SOURCE_ROOT + "' && '" + PGCD_MC_BINARY + "' " + args +
                          " >'" + out + "' 2>'" + err + "'";
  const int rc = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

const std::string kFetch = "A=models/fetch/arm.pgcd C=models/fetch/cart.pgcd";
const std::string kProgs = "tests/checker/programs/";

TEST(Cli, HelpAndVersion) {
  const auto h = pgcd_mc("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("--deadlock"), std::string::npos);
  EXPECT_NE(h.out.find("--abstract-data"), std::string::npos);
  const auto v = pgcd_mc("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.out, "pgcd-mc 0.1.0\n");
}

TEST(Cli, FetchIsOk) {
  const auto r = pgcd_mc("--deadlock " + kFetch);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("verdict: no deadlock, no Zeno cycle (ok)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("combinations: 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("A1: Fold [models/fetch/arm.pgcd:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("C0: Idle (waiting)"), std::string::npos) << r.out;
}

TEST(Cli, JsonHasTheSchema) {
  const auto r = pgcd_mc("--deadlock --json " + kFetch);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // throws (fails the test) unless exactly one value
  EXPECT_EQ(j.at("verdict"), "ok");
  EXPECT_GT(j.at("states").get<int>(), 0);
  EXPECT_GT(j.at("transitions").get<int>(), 0);
  ASSERT_EQ(j.at("combinations").size(), 5u);
  for (const auto& c : j.at("combinations")) {
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].at("process"), "A");
    EXPECT_EQ(c[1].at("process"), "C");
    for (const auto& e : c) {
      EXPECT_TRUE(e.at("motion").is_string());
      EXPECT_TRUE(e.at("label").is_string());
      EXPECT_TRUE(e.at("file").is_string());
      EXPECT_GT(e.at("line").get<int>(), 0);
      EXPECT_GT(e.at("col").get<int>(), 0);
      EXPECT_TRUE(e.at("args").is_array());
    }
  }
  EXPECT_TRUE(j.at("trace").is_array());
  EXPECT_TRUE(j.at("trace").empty());
  EXPECT_TRUE(j.at("warnings").is_array());
  EXPECT_TRUE(j.at("stats").is_object());
  EXPECT_TRUE(j.at("lasso_start").is_null());
}

TEST(Cli, DeadlockExitsOneWithATrace) {
  const auto r = pgcd_mc("--deadlock --json A=" + kProgs + "send-to-terminated-a.pgcd B=" + kProgs +
                         "send-to-terminated-b.pgcd");
  EXPECT_EQ(r.status, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("verdict"), "deadlock");
  ASSERT_EQ(j.at("trace").size(), 2u);
  const auto& round = j.at("trace")[0];
  EXPECT_EQ(round.at("kind"), "round");
  EXPECT_TRUE(round.at("process").is_null());
  EXPECT_EQ(round.at("motions").size(), 2u);
  const auto& end = j.at("trace")[1];
  EXPECT_EQ(end.at("kind"), "end");
  EXPECT_EQ(end.at("process"), "B");
  EXPECT_EQ(end.at("file"), kProgs + "send-to-terminated-b.pgcd");
  EXPECT_EQ(j.at("final_state")[0].at("status"), "send-blocked");
  ASSERT_FALSE(j.at("warnings").empty());
  EXPECT_EQ(j.at("warnings")[0].at("kind"), "unreceivable-label");
  EXPECT_EQ(j.at("warnings")[0].at("line"), 3);
  // The human form shows the trace table and the deadlocked state.
  const auto t = pgcd_mc("--deadlock A=" + kProgs + "send-to-terminated-a.pgcd B=" + kProgs +
                         "send-to-terminated-b.pgcd");
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.out.find("trace:"), std::string::npos);
  EXPECT_NE(t.out.find("deadlocked state:"), std::string::npos);
  EXPECT_NE(t.out.find("B has terminated"), std::string::npos);
}

TEST(Cli, ZenoExitsOneWithALasso) {
  const auto r = pgcd_mc("--deadlock --json A=" + kProgs + "zeno-ping-pong-a.pgcd B=" + kProgs +
                         "zeno-ping-pong-b.pgcd");
  EXPECT_EQ(r.status, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("verdict"), "zeno");
  ASSERT_TRUE(j.at("lasso_start").is_number());
  EXPECT_LT(j.at("lasso_start").get<std::size_t>(), j.at("trace").size());
}

TEST(Cli, UnboundedCounterExitsThreeWithAHint) {
  const auto r = pgcd_mc("--deadlock --max-states 500 A=" + kProgs + "unbounded-counter.pgcd");
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find("verdict: unknown"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("'A.i'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--abstract-data"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states: 500"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(
      pgcd_mc("--deadlock --json --max-states 500 A=" + kProgs + "unbounded-counter.pgcd").out);
  EXPECT_EQ(j.at("verdict"), "unknown");
  EXPECT_TRUE(j.at("reason").is_string());
  EXPECT_EQ(j.at("complete"), false);
}

TEST(Cli, UsageErrorsExitTwo) {
  for (const std::string& args : std::vector<std::string>{"--frob", "--deadlock A", "--deadlock =x.pgcd", "--deadlock A=no/such/file.pgcd",
                                 "", "--deadlock", "--deadlock --max-states -1 " + kFetch,
                                 "--parse --deadlock " + kFetch}) {
    const auto r = pgcd_mc(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find("try 'pgcd-mc --help'"), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST(Cli, UnknownProcessInSendIsADiagnostic) {
  const auto r = pgcd_mc("--deadlock A=" + kProgs + "unknown-process.pgcd");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(kProgs + "unknown-process.pgcd:3:1: error: send to unknown process 'Nobody'"),
            std::string::npos)
      << r.err;
  // With --json, stdout still holds exactly one object, naming the diagnostic.
  const auto j = pgcd_mc("--deadlock --json A=" + kProgs + "unknown-process.pgcd");
  EXPECT_EQ(j.status, 2);
  const auto o = nlohmann::json::parse(j.out);
  EXPECT_EQ(o.at("verdict"), "unknown");
  ASSERT_EQ(o.at("diagnostics").size(), 1u);
  EXPECT_EQ(o.at("diagnostics")[0].at("line"), 3);
  EXPECT_EQ(o.at("diagnostics")[0].at("severity"), "error");
  // Two processes with one name are an input error too.
  EXPECT_EQ(pgcd_mc("--deadlock " + kFetch + " A=models/fetch/arm.pgcd").status, 2);
}

TEST(Cli, SyntaxErrorsExitTwo) {
  const auto r = pgcd_mc("--deadlock A=" + kProgs + "syntax-error.pgcd");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("syntax-error.pgcd:1:"), std::string::npos) << r.err;
  EXPECT_EQ(pgcd_mc("--parse " + kProgs + "syntax-error.pgcd").status, 2);
}

TEST(Cli, ParsePrintsTheCanonicalForm) {
  const auto r = pgcd_mc("--parse models/fetch/cart.pgcd");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("C1: MoveFromTo(Pnt(0, 0, 0), Pnt(2, 0, 0));"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("m_"), std::string::npos);
}

// --collisions needs a model; a program file or a missing command is an input or usage error, and no
// verdict is printed for it.
TEST(Cli, CollisionsRejectsWhatIsNotAModel) {
  for (const std::string& args : std::vector<std::string>{"--collisions models/fetch/arm.pgcd", "some-model.pgcdm",
                                                          "--collisions", "--eps 1e-6 --deadlock models/fetch/as-published.pgcdm"}) {
    const auto r = pgcd_mc(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out << r.err;
    EXPECT_EQ(r.out.find("verdict"), std::string::npos) << args;
  }
}

TEST(Cli, AbstractDataChangesTheVerdictOfASpuriousDeadlock) {
  const std::string sys = "A=" + kProgs + "spurious-abstract-a.pgcd B=" + kProgs + "spurious-abstract-b.pgcd";
  EXPECT_EQ(pgcd_mc("--deadlock " + sys).status, 0);
  EXPECT_EQ(pgcd_mc("--deadlock --abstract-data " + sys).status, 1);
}

TEST(Cli, InProcessRunMatchesTheBinary) {
  std::ostringstream out, err;
  const int rc = pgcd::cli::run({"--version"}, out, err, false);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(out.str(), "pgcd-mc 0.1.0\n");
}

TEST(Cli, NoPorAndJobsGiveTheSameResult) {
  // Partial-order reduction is on by default; --no-por turns it off. Same verdict and combinations;
  // -j N the same states.
  const auto on = pgcd_mc("--deadlock " + kFetch + " --json");
  const auto off = pgcd_mc("--deadlock " + kFetch + " --json --no-por");
  ASSERT_EQ(on.status, 0) << on.err;
  ASSERT_EQ(off.status, 0) << off.err;
  const auto jon = nlohmann::json::parse(on.out);
  const auto joff = nlohmann::json::parse(off.out);
  EXPECT_EQ(jon.at("verdict"), joff.at("verdict"));
  EXPECT_EQ(jon.at("combinations").size(), joff.at("combinations").size());
  EXPECT_LT(jon.at("states").get<std::uint64_t>(), joff.at("states").get<std::uint64_t>());
  EXPECT_GT(jon.at("stats").at("bytes_per_state").get<double>(), 0.0);
  EXPECT_TRUE(jon.at("stats").contains("states_per_second"));
  const auto par = pgcd_mc("--deadlock " + kFetch + " --json -j 2");
  ASSERT_EQ(par.status, 0) << par.err;
  EXPECT_EQ(nlohmann::json::parse(par.out).at("states"), jon.at("states"));
  EXPECT_EQ(pgcd_mc("--deadlock " + kFetch + " -j 0").status, 2);
  const auto text = pgcd_mc("--deadlock " + kFetch);
  EXPECT_NE(text.out.find("bytes/state"), std::string::npos);
  EXPECT_NE(text.out.find("states/s"), std::string::npos);
}

// --store picks how states are kept: the same result for each, the store used in stats.store and
// the one asked for in options.store; a bad kind, or a store with --hash-compact, is a usage error.
TEST(Cli, StoreKindsGiveTheSameResult) {
  const auto flat = pgcd_mc("--deadlock " + kFetch + " --json --no-por --store flat");
  ASSERT_EQ(flat.status, 0) << flat.err;
  const auto jf = nlohmann::json::parse(flat.out);
  EXPECT_EQ(jf.at("stats").at("store"), "flat");
  EXPECT_EQ(jf.at("options").at("store"), "flat");
  for (const std::string kind : {"codes", "tree", "auto"}) {
    const auto r = pgcd_mc("--deadlock " + kFetch + " --json --no-por --store " + kind);
    ASSERT_EQ(r.status, 0) << kind << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("options").at("store"), kind);
    if (kind != "auto") {
      EXPECT_EQ(j.at("stats").at("store"), kind);
    }
    EXPECT_EQ(j.at("verdict"), jf.at("verdict")) << kind;
    EXPECT_EQ(j.at("states"), jf.at("states")) << kind;
    EXPECT_EQ(j.at("transitions"), jf.at("transitions")) << kind;
    EXPECT_EQ(j.at("combinations"), jf.at("combinations")) << kind;
  }
  for (const std::string args : {"--store zip", "--store", "--store tree --hash-compact"}) {
    const auto r = pgcd_mc("--deadlock " + kFetch + " " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find("--store"), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(nlohmann::json::parse(pgcd_mc("--deadlock " + kFetch + " --json --hash-compact").out)
                .at("stats")
                .at("store"),
            "hashes");
}

}  // namespace

// --time-limit bounds the VCs too: those not started by then are unknown, and so is the verdict.
// The limit also stops a VC under way: Fetch's abstraction VC of the arm takes thousands of state boxes,
// more than fit in 0.3 s, and it ends unknown where the limit found it (before, it ran to its budget).
// Twist and Turn as intended, one VC at a time (-j 1): its VCs take some 0.3 s in all, most of it in the
// Arm/Carrier VC (0.05 s to 0.25 s into the run), so that at 0.1 s a VC is under way.
TEST(Cli, TimeLimitStopsAVcUnderWay) {
  const auto r = pgcd_mc("--collisions models/twist-and-turn/as-intended.pgcdm -j 1 --time-limit 0.1 --json --quiet");
  EXPECT_EQ(r.status, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::size_t stopped = 0;
  for (const auto& vc : j.at("vcs")) {
    const std::string how = vc.at("how");
    stopped += how.find("the time limit was reached after") != std::string::npos;
    EXPECT_NE(vc.at("verdict"), "refuted") << how;
  }
  EXPECT_GT(stopped, 0u) << r.out;
  EXPECT_EQ(j.at("verdict"), "unknown");
}

TEST(Cli, TimeLimitBoundsTheVcs) {
  const auto r = pgcd_mc("--collisions models/twist-and-turn/as-intended.pgcdm --time-limit 0.05 --json --quiet");
  EXPECT_EQ(r.status, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::size_t late = 0;
  for (const auto& vc : j.at("vcs"))
    late += vc.at("how").get<std::string>().find("the time limit was reached") != std::string::npos;
  EXPECT_GT(late, 0u);
  EXPECT_EQ(j.at("verdict"), "unknown");
  const auto bad = pgcd_mc("--collisions --time-limit -1 models/fetch/as-intended.pgcdm");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--time-limit"), std::string::npos) << bad.err;
}
