// Sampling cross-check of every unsat answer in the corpus: 10^5 uniform points of the domain,
// plus its corners and centre, never satisfy the formula, neither in plain double arithmetic (robustly,
// tolerance 1e-12) nor by the interval re-check of check_witness. A hit means an unsound "unsat".
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>
#include <vector>

#include "corpus.h"
#include "pgcd/solver/solver.h"

#ifndef PGCD_SOLVER_SAMPLE_DIVISOR
#define PGCD_SOLVER_SAMPLE_DIVISOR 1
#endif

namespace {

using namespace pgcd::solver;
namespace corpus = pgcd::solver::corpus;

constexpr double kTolerance = 1e-12;

std::string show_point(const Context& c, const std::vector<double>& p) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < p.size(); ++i) out << (i ? ", " : "") << c.variables()[i].name << " = " << p[i];
  return out.str();
}

// The corners (when there are at most 2^12) and the centre of the domain.
std::vector<std::vector<double>> special_points(const Box& d) {
  std::vector<std::vector<double>> pts;
  std::vector<double> centre;
  for (const Interval& x : d) centre.push_back(x.mid());
  pts.push_back(centre);
  if (d.size() > 12) return pts;
  for (std::size_t mask = 0; mask < (std::size_t{1} << d.size()); ++mask) {
    std::vector<double> p;
    for (std::size_t i = 0; i < d.size(); ++i) p.push_back(((mask >> i) & 1) != 0 ? d[i].hi : d[i].lo);
    pts.push_back(p);
  }
  return pts;
}

TEST(SamplingCrossCheck, NoSampledPointSatisfiesAnUnsatAnswer) {
  std::mt19937_64 rng(20261213);
  const long samples = 100000 / PGCD_SOLVER_SAMPLE_DIVISOR;
  std::size_t unsat_cases = 0;
  long total = 0;
  for (const corpus::Case& k : corpus::solver_corpus()) {
    Context c;
    const FormulaId f = k.build(c);
    const Result r = solve(c, f, k.options);
    if (r.verdict != Verdict::Unsat) continue;
    ++unsat_cases;
    const Box d = c.domain();
    std::vector<std::vector<double>> pts = special_points(d);
    std::vector<double> p(d.size());
    long hits = 0;
    auto check = [&](const std::vector<double>& q) {
      ++total;
      if (corpus::satisfied_in_doubles(c, f, q, kTolerance) || check_witness(c, f, q, 1e-9)) {
        if (hits++ < 3) {
          ADD_FAILURE() << "UNSOUND unsat: \"" << k.name << "\" is satisfied at " << show_point(c, q)
                        << "\n  formula: " << c.show_formula(f);
        }
      }
    };
    for (const auto& q : pts) check(q);
    for (long s = 0; s < samples; ++s) {
      for (std::size_t i = 0; i < d.size(); ++i) {
        p[i] = std::uniform_real_distribution<double>(d[i].lo, d[i].hi)(rng);
      }
      check(p);
    }
    const long points = samples + static_cast<long>(pts.size());
    std::printf("%-78s unsat, %ld points, %ld hits\n", k.name.c_str(), points, hits);
    EXPECT_EQ(hits, 0) << k.name;
  }
  std::printf("sampling cross-check: %zu unsat answers, %ld points evaluated\n", unsat_cases, total);
  EXPECT_GE(unsat_cases, 10u);
}

// The double evaluator itself must find points of satisfiable formulas (else the cross-check is vacuous).
TEST(SamplingCrossCheck, TheDoubleEvaluatorSeesSatisfiableFormulas) {
  Context c;
  const TermId x = c.var("x", {-2, 2});
  const TermId y = c.var("y", {-2, 2});
  const FormulaId f = c.conj(c.lt(c.add(c.pow(x, 2), c.pow(y, 2)), c.constant(1)),
                             c.gt(c.sin(x), c.constant(0.5)));
  EXPECT_TRUE(corpus::satisfied_in_doubles(c, f, {0.8, 0.0}, kTolerance));
  EXPECT_FALSE(corpus::satisfied_in_doubles(c, f, {-1.0, 0.0}, kTolerance));
  const FormulaId g = c.ge(c.sqrt(x), c.constant(-1));  // undefined for x < 0
  EXPECT_FALSE(corpus::satisfied_in_doubles(c, g, {-1.0, 0.0}, kTolerance));
  EXPECT_TRUE(corpus::satisfied_in_doubles(c, g, {1.0, 0.0}, kTolerance));
}

}  // namespace
