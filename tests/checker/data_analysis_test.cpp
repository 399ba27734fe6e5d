// Which variables become part of the state (SEMANTICS §3 "Data").
#include "data_analysis.h"

#include <gtest/gtest.h>

#include "cfa.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::checker {
namespace {

struct Parsed {
  std::vector<frontend::Program> programs;
  std::vector<Cfa> cfas;
};

Parsed parse(const std::vector<std::pair<std::string, std::string>>& procs) {
  Parsed p;
  p.programs.reserve(procs.size());
  for (const auto& [name, text] : procs) {
    frontend::Diagnostics diags;
    auto prog = frontend::parse_program_text(text, name + ".pgcd", diags);
    EXPECT_TRUE(prog) << text;
    p.programs.push_back(std::move(*prog));
  }
  for (std::size_t i = 0; i < procs.size(); ++i) p.cfas.push_back(build_cfa(procs[i].first, p.programs[i]));
  return p;
}

TEST(DataAnalysis, OnlyVariablesThatReachAConditionOrMotionAreTracked) {
  const auto p = parse({{"A", "n = 0; k = 0; while (n < 3) { Move(k); n = n + 1; k = k + 2; u = u + 1; print(u); }"}});
  const auto d = analyse_data(p.cfas, DataSemantics::Tracked);
  EXPECT_EQ(d[0].slot_names, (std::vector<std::string>{"k", "n"}));
  EXPECT_LT(d[0].slot("u"), 0);  // grows, but nothing reads it
}

TEST(DataAnalysis, NeverAssignedVariablesAreNotSlots) {
  const auto p = parse({{"C", "while (C_x > 0.1) Move(C_x);"}});
  const auto d = analyse_data(p.cfas, DataSemantics::Tracked);
  EXPECT_TRUE(d[0].slot_names.empty());
}

TEST(DataAnalysis, PayloadsMatterWhenTheReceiverUsesThem) {
  const auto p = parse({{"A", "x = 1; y = 2; send(B, go, x, y);"},
                        {"B", "receive(Idle) { case go(a, b) => Move(a); }"}});
  const auto d = analyse_data(p.cfas, DataSemantics::Tracked);
  EXPECT_EQ(d[0].slot_names, (std::vector<std::string>{"x"}));  // y feeds b, which nothing reads
  EXPECT_EQ(d[1].slot_names, (std::vector<std::string>{"a"}));
}

TEST(DataAnalysis, AbstractDataTracksNothing) {
  const auto p = parse({{"A", "i = 0; while (i < 3) { Move(i); i = i + 1; }"}});
  const auto d = analyse_data(p.cfas, DataSemantics::Abstract);
  EXPECT_TRUE(d[0].slot_names.empty());
}

TEST(DataAnalysis, LastMotionIsLiveOnlyWhereTheProcessMayTerminateBeforeMoving) {
  const auto p = parse({{"A", "Fold; skip; Move(1); exit(0);"}});
  const auto d = analyse_data(p.cfas, DataSemantics::Tracked);
  const auto& locs = p.cfas[0].locs;
  for (std::size_t i = 0; i < locs.size(); ++i) {
    if (locs[i].kind == LocKind::Local) {
      EXPECT_FALSE(d[0].last_live[i]);  // Move comes before the exit
    }
    if (locs[i].kind == LocKind::Exit) {
      EXPECT_TRUE(d[0].last_live[i]);
    }
  }
}

}  // namespace
}  // namespace pgcd::checker
