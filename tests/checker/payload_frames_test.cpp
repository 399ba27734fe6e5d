// Payloads between processes attached at different places (SEMANTICS §3): a point keeps the sender's
// coordinates and names the sender's frame until the next round, is unknown to the receiver's conditions,
// and reaches the combinations with that frame; scalars and same-place points pass unchanged.
#include <gtest/gtest.h>

#include <deque>
#include <string>
#include <vector>

#include "pgcd/checker/check.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::checker {
namespace {

struct Inline {
  std::deque<frontend::Program> programs;
  SystemSpec system;
};

// (name, place, program text) per process.
Inline parse(const std::vector<std::tuple<std::string, std::string, std::string>>& procs) {
  Inline s;
  for (const auto& [name, place, text] : procs) {
    frontend::Diagnostics diags;
    auto p = frontend::parse_program(frontend::make_source_file(name + ".pgcd", text), diags);
    EXPECT_TRUE(p) << name << " does not parse";
    if (!p) continue;
    s.programs.push_back(std::move(*p));
    s.system.push_back({name, &s.programs.back(), place});
  }
  return s;
}

CheckResult check(const Inline& s) {
  frontend::Diagnostics diags;
  CheckResult r = check_communication(s.system, CheckOptions{}, diags);
  EXPECT_FALSE(diags.has_errors());
  return r;
}

// The entry of `process` at the motion labelled `label` in any combination.
std::vector<ComboEntry> entries_at(const CheckResult& r, const std::string& process, const std::string& label) {
  std::vector<ComboEntry> out;
  for (const Combination& c : r.combinations)
    for (const ComboEntry& e : c)
      if (e.process == process && e.label == label) out.push_back(e);
  return out;
}

const char* kSender = "send(B, go, Pnt(1, 2, 3));\nA0: m_Wait;\n";
const char* kUser = "B0: receive(m_Wait) { case go(p) => skip; }\nB1: m_Grab(p);\n";

TEST(PayloadFrames, APointFromAnotherPlaceNamesTheSendersFrame) {
  const auto s = parse({{"A", "world", kSender}, {"B", "A.bed", kUser}});
  const CheckResult r = check(s);
  ASSERT_EQ(r.verdict, Verdict::Ok);
  const auto b1 = entries_at(r, "B", "B1");
  ASSERT_EQ(b1.size(), 1u);
  EXPECT_EQ(b1[0].args, (std::vector<std::optional<double>>{1.0, 2.0, 3.0}));
  ASSERT_EQ(b1[0].arg_frames.size(), 1u);
  EXPECT_EQ(b1[0].arg_frames[0].width, 3u);
  EXPECT_EQ(b1[0].arg_frames[0].process, "A");
  EXPECT_EQ(describe_args(b1[0]), "Pnt(1, 2, 3) from A");
}

TEST(PayloadFrames, APointFromTheSamePlaceIsTheReceiversOwn) {
  const auto s = parse({{"A", "world", kSender}, {"B", "world", kUser}});
  const auto b1 = entries_at(check(s), "B", "B1");
  ASSERT_EQ(b1.size(), 1u);
  EXPECT_EQ(b1[0].args, (std::vector<std::optional<double>>{1.0, 2.0, 3.0}));
  ASSERT_EQ(b1[0].arg_frames.size(), 1u);
  EXPECT_EQ(b1[0].arg_frames[0].process, "B");
}

TEST(PayloadFrames, APointWrittenInTheCallIsReadInTheParametersFrame) {
  const auto s = parse({{"A", "world", "A0: m_Grab(Pnt(1, 0, 0));\n"}});
  const auto a0 = entries_at(check(s), "A", "A0");
  ASSERT_EQ(a0.size(), 1u);
  ASSERT_EQ(a0[0].arg_frames.size(), 1u);
  EXPECT_EQ(a0[0].arg_frames[0].width, 3u);
  EXPECT_TRUE(a0[0].arg_frames[0].process.empty());
}

TEST(PayloadFrames, ARoundMarksAShiftedPoint) {
  // The sender's frame may move in the round between the receive and the use.
  const auto s = parse({{"A", "world", "send(B, go, Pnt(1, 2, 3));\nA0: m_Wait;\nA1: m_Wait;\n"},
                        {"B", "A.bed", "B0: receive(m_Wait) { case go(p) => skip; }\nB1: m_Wait;\nB2: m_Grab(p);\n"}});
  const auto b2 = entries_at(check(s), "B", "B2");
  ASSERT_EQ(b2.size(), 1u);
  EXPECT_EQ(b2[0].args, (std::vector<std::optional<double>>{1.0, 2.0, 3.0}));
  ASSERT_EQ(b2[0].arg_frames.size(), 1u);
  EXPECT_EQ(b2[0].arg_frames[0].process, "A");
  EXPECT_TRUE(b2[0].arg_frames[0].after_round);
  EXPECT_EQ(describe_args(b2[0]), "Pnt(1, 2, 3) from A before a round");
}

TEST(PayloadFrames, ShiftedCoordinatesAreUnknownToConditions) {
  // From another place both branches are possible; from the same place only the true one.
  const char* branching = "B0: receive(m_Wait) { case go(p) => skip; }\nif (p.x == 1) { B1: m_Wait; } else { B2: m_Wait; }\n";
  const auto elsewhere = parse({{"A", "world", kSender}, {"B", "A.bed", branching}});
  const CheckResult r1 = check(elsewhere);
  EXPECT_EQ(entries_at(r1, "B", "B1").size(), 1u);
  EXPECT_EQ(entries_at(r1, "B", "B2").size(), 1u);
  const auto here = parse({{"A", "world", kSender}, {"B", "world", branching}});
  const CheckResult r2 = check(here);
  EXPECT_EQ(entries_at(r2, "B", "B1").size(), 1u);
  EXPECT_EQ(entries_at(r2, "B", "B2").size(), 0u);
}

TEST(PayloadFrames, ForwardingKeepsTheFirstSendersFrame) {
  const auto s = parse({{"A", "world", "send(B, go, Pnt(1, 2, 3));\nA0: m_Wait;\n"},
                        {"B", "A.bed", "B0: receive(m_Wait) { case go(p) => skip; }\nsend(C, go, p);\nB1: m_Wait;\n"},
                        {"C", "B.tip", "C0: receive(m_Wait) { case go(p) => skip; }\nC1: m_Grab(p);\n"}});
  const auto c1 = entries_at(check(s), "C", "C1");
  ASSERT_EQ(c1.size(), 1u);
  ASSERT_EQ(c1[0].arg_frames.size(), 1u);
  EXPECT_EQ(c1[0].arg_frames[0].process, "A");
  EXPECT_EQ(c1[0].args, (std::vector<std::optional<double>>{1.0, 2.0, 3.0}));
}

}  // namespace
}  // namespace pgcd::checker
