// VCs that are the same up to the names of a process's variables are decided once (issue 15): the
// abstraction VC of processes of one type with the same parameters. A proof is shared; a refutation or
// an unknown is not (each process's VC is decided on its own, so its witness is its own).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "collisions_support.h"

namespace pgcd::geometry {
namespace {

namespace fs = std::filesystem;

// P1 and P2: a block whose own box (half-width s) is inside its abstract sphere (radius r). P3 and P4
// have a larger s: outside, so their abstraction VCs are refuted.
const char* const kModel = R"(
type Block {
  param s = 0.2;
  param r = 0.5;
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, s), vector(s, s, s));
  footprint abstract = sphere(root * translate(x, 0, s), r);
  motion Stay() { modifies; }
}
process P1 : Block on world program { Stay; }
process P2 : Block on world.m2 program { Stay; }
process P3 : Block(s = 0.4) on world.m3 program { Stay; }
process P4 : Block(s = 0.4) on world.m4 program { Stay; }
world { mount m2 = translate(0, 5, 0); mount m3 = translate(0, 10, 0); mount m4 = translate(0, 15, 0); }
initial P1 { x = 0; }
initial P2 { x = 0; }
initial P3 { x = 0; }
initial P4 { x = 0; }
)";

TEST(SharedVcs, AnAbstractionProofIsSharedAndARefutationIsNot) {
  const fs::path dir = fs::temp_directory_path() / ("pgcd-shared-vcs-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "model.pgcdm") << kModel;
  const auto run = testing::run_collisions((dir / "model.pgcdm").string());
  fs::remove_all(dir);
  ASSERT_TRUE(run->report);
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < run->report->set.vcs.size(); ++i) at[run->report->set.vcs[i].id] = i;
  for (const char* p : {"P1", "P2", "P3", "P4"}) ASSERT_TRUE(at.count(std::string("abstraction/") + p)) << p;
  const auto& results = run->report->results;
  const VcResult& p1 = results[at["abstraction/P1"]];
  const VcResult& p2 = results[at["abstraction/P2"]];
  const VcResult& p3 = results[at["abstraction/P3"]];
  const VcResult& p4 = results[at["abstraction/P4"]];
  EXPECT_EQ(p1.verdict, VcVerdict::Proved) << p1.how;
  EXPECT_EQ(p1.how.rfind("as abstraction/", 0), std::string::npos) << p1.how;
  EXPECT_EQ(p2.verdict, VcVerdict::Proved) << p2.how;
  EXPECT_EQ(p2.how.rfind("as abstraction/P1 ", 0), 0u) << p2.how;
  // Other parameters: a VC of its own, refuted.
  EXPECT_EQ(p3.verdict, VcVerdict::Refuted) << p3.how;
  EXPECT_EQ(p3.how.find("as abstraction/"), std::string::npos) << p3.how;
  // Same as P3, but a refutation is never copied: P4's witness is about P4's variables.
  EXPECT_EQ(p4.verdict, VcVerdict::Refuted) << p4.how;
  EXPECT_EQ(p4.how.find("as abstraction/"), std::string::npos) << p4.how;
  ASSERT_TRUE(p4.witness);
  bool names_p4 = false;
  for (const auto& [name, value] : p4.witness->state) names_p4 = names_p4 || name.rfind("P4.", 0) == 0;
  EXPECT_TRUE(names_p4);
  // Which VCs share is recorded in the set: P2 on P1, P4 on P3.
  EXPECT_EQ(run->report->set.vcs[at["abstraction/P2"]].same_as, at["abstraction/P1"]);
  EXPECT_EQ(run->report->set.vcs[at["abstraction/P4"]].same_as, at["abstraction/P3"]);
  EXPECT_FALSE(run->report->set.vcs[at["abstraction/P3"]].same_as);
}

}  // namespace
}  // namespace pgcd::geometry
