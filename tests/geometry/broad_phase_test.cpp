// The broad phase's sweep (geometry/src/broad_phase.h): the pairs it leaves as VCs are exactly those a
// check of every pair would leave, on random groups with members lacking bounds, obstacles (never
// paired with each other), touching and nested boxes, and degenerate (flat) boxes.
#include <gtest/gtest.h>

#include <random>

#include "broad_phase.h"

namespace pgcd::geometry {
namespace {

std::vector<std::pair<std::size_t, std::size_t>> every_pair(const FootprintGroup& g, const std::vector<std::optional<Bounds3>>& b) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < g.members.size(); ++i)
    for (std::size_t j = i + 1; j < g.members.size(); ++j)
      if (g.pairs(i, j) && !(b[i] && b[j] && apart(*b[i], *b[j]))) out.emplace_back(i, j);
  return out;
}

TEST(BroadPhase, TheSweepLeavesExactlyThePairsWhoseBoundsMeet) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-10, 10), size(0, 3);
  std::size_t checked = 0, apart_pairs = 0;
  for (int round = 0; round < 400; ++round) {
    FootprintGroup g;
    const std::size_t m = 1 + rng() % 30;
    std::vector<std::optional<Bounds3>> bounds(m);
    for (std::size_t i = 0; i < m; ++i) {
      FootprintGroup::Member member;
      member.name = "m";  // appended: GCC 12 warns falsely on "m" + std::to_string()
      member.name += std::to_string(i);
      member.obstacle = rng() % 4 == 0;
      g.members.push_back(member);
      if (rng() % 8 == 0) continue;  // no bounds: meets every other
      Bounds3 b;
      for (std::size_t k = 0; k < 3; ++k) {
        // Snapped to a grid, so that boxes often touch exactly (closed boxes that touch are not apart).
        const double lo = std::round(coord(rng)), extent = rng() % 5 == 0 ? 0.0 : std::round(size(rng));
        b[0][k] = lo;
        b[1][k] = lo + extent;
      }
      bounds[i] = b;
    }
    const auto expected = every_pair(g, bounds);
    EXPECT_EQ(meeting_pairs(g, bounds), expected) << "round " << round;
    checked += g.pair_count();
    apart_pairs += g.pair_count() - expected.size();
  }
  // Not vacuous: many pairs were apart, and many were not.
  EXPECT_GT(apart_pairs, checked / 4);
  EXPECT_LT(apart_pairs, checked);
}

TEST(BroadPhase, ObstaclesAreNotPairedWithEachOtherAndPairCountSaysSo) {
  FootprintGroup g;
  for (const bool obstacle : {false, false, false, true, true}) {
    FootprintGroup::Member m;
    m.obstacle = obstacle;
    g.members.push_back(m);
  }
  EXPECT_EQ(g.pair_count(), 3u + 3u * 2u);  // three processes among themselves, each with two obstacles
  const std::vector<std::optional<Bounds3>> none(g.members.size());
  EXPECT_EQ(meeting_pairs(g, none).size(), g.pair_count());
}

}  // namespace
}  // namespace pgcd::geometry
