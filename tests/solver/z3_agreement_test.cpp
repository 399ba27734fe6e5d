// Agreement with Z3 on random polynomial formulas: our unsat must not be Z3's sat, our sat must
// not be Z3's unsat, and every witness of ours, substituted exactly (as a rational) into Z3, must satisfy
// the formula. Unknowns (ours: budget; Z3: timeout) are counted and reported.
#include <gtest/gtest.h>
#include <z3++.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "pgcd/solver/smt2.h"
#include "pgcd/solver/solver.h"

#ifndef PGCD_SOLVER_SAMPLE_DIVISOR
#define PGCD_SOLVER_SAMPLE_DIVISOR 1
#endif

namespace {

using namespace pgcd::solver;

struct Pair {
  TermId ours;
  z3::expr theirs;
};

class Generator {
 public:
  Generator(Context& c, z3::context& z, std::mt19937_64& rng, int nvars) : c_(c), z_(z), rng_(rng) {
    for (int i = 0; i < nvars; ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "v%d", i);
      vars_.push_back({c_.var(name, {-2, 2}), z_.real_const(name)});
    }
  }

  Pair polynomial() {
    const int monomials = 1 + static_cast<int>(rng_() % 4);
    Pair p = constant(static_cast<int>(rng_() % 11) - 5);
    for (int m = 0; m < monomials; ++m) {
      Pair mono = constant(static_cast<int>(rng_() % 9) - 4);
      const int degree = 1 + static_cast<int>(rng_() % 3);
      for (int d = 0; d < degree; ++d) {
        const Pair& v = vars_[rng_() % vars_.size()];
        mono = {c_.mul(mono.ours, v.ours), mono.theirs * v.theirs};
      }
      p = {c_.add(p.ours, mono.ours), p.theirs + mono.theirs};
    }
    return p;
  }

  std::pair<FormulaId, z3::expr> atom() {
    const Pair p = polynomial();
    const Pair zero = constant(0);
    switch (rng_() % 4) {
      case 0: return {c_.lt(p.ours, zero.ours), p.theirs < zero.theirs};
      case 1: return {c_.le(p.ours, zero.ours), p.theirs <= zero.theirs};
      case 2: return {c_.gt(p.ours, zero.ours), p.theirs > zero.theirs};
      default: return {c_.ge(p.ours, zero.ours), p.theirs >= zero.theirs};
    }
  }

  std::pair<FormulaId, z3::expr> formula() {
    const int conjuncts = 1 + static_cast<int>(rng_() % 3);
    std::vector<FormulaId> ours;
    z3::expr theirs = z_.bool_val(true);
    for (int i = 0; i < conjuncts; ++i) {
      auto a = atom();
      if (rng_() % 4 == 0) {
        auto b = atom();
        a = {c_.disj(a.first, b.first), a.second || b.second};
      }
      ours.push_back(a.first);
      theirs = theirs && a.second;
    }
    return {c_.conj(ours), theirs};
  }

  z3::expr domain() {
    z3::expr d = z_.bool_val(true);
    for (const Pair& v : vars_) d = d && v.theirs >= z_.real_val(-2) && v.theirs <= z_.real_val(2);
    return d;
  }

  const std::vector<Pair>& vars() const { return vars_; }

 private:
  Pair constant(int k) { return {c_.constant(k), z_.real_val(k)}; }

  Context& c_;
  z3::context& z_;
  std::mt19937_64& rng_;
  std::vector<Pair> vars_;
};

z3::expr rational(z3::context& z, double v) {
  int e = 0;
  const double m = std::frexp(v, &e);
  const auto mant = static_cast<std::int64_t>(std::ldexp(m, 53));
  e -= 53;
  z3::expr r = z.real_val(static_cast<int64_t>(mant));
  z3::expr scale = z.real_val(1);
  for (int k = std::abs(e); k > 0; k -= std::min(k, 60)) {
    scale = scale * z.real_val(static_cast<int64_t>(std::int64_t{1} << std::min(k, 60)));
  }
  return e >= 0 ? r * scale : r / scale;
}

TEST(Z3AgreementTest, RandomPolynomialFormulas) {
  std::mt19937_64 rng(2026);
  int agree_sat = 0;
  int agree_unsat = 0;
  int ours_unknown = 0;
  int z3_unknown = 0;
  int contradictions = 0;
  int smt2_mismatches = 0;
  double ours_s = 0;
  double z3_s = 0;
  const int n = 500 / PGCD_SOLVER_SAMPLE_DIVISOR;  // >= 500 in Release
  z3::context z;
  for (int i = 0; i < n; ++i) {
    Context c;
    Generator g(c, z, rng, 1 + static_cast<int>(rng() % 3));
    auto [f, zf] = g.formula();
    Options o;
    o.max_boxes = 5000;
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = solve(c, f, o);
    ours_s += r.stats.seconds;

    z3::solver s(z);
    z3::params p(z);
    p.set("timeout", 2000u);
    s.set(p);
    s.add(g.domain());
    s.add(zf);
    const auto t1 = std::chrono::steady_clock::now();
    const z3::check_result zr = s.check();
    z3_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    (void)t0;

    // The SMT-LIB2 text we emit, read back by Z3, must get Z3's verdict on the formula built directly.
    {
      z3::solver t(z);
      t.set(p);
      const z3::expr_vector asserted = z.parse_string(to_smt2(c, f, c.domain()).c_str());
      for (unsigned k = 0; k < asserted.size(); ++k) t.add(asserted[k]);
      const z3::check_result tr = t.check();
      if (tr != z3::unknown && zr != z3::unknown && tr != zr) {
        ++smt2_mismatches;
        ADD_FAILURE() << "emitted SMT-LIB2 disagrees with the direct Z3 formula:\n" << to_smt2(c, f, c.domain());
      }
    }
    if (r.verdict == Verdict::Unknown) ++ours_unknown;
    if (zr == z3::unknown) ++z3_unknown;
    if (r.verdict == Verdict::Unsat && zr == z3::sat) {
      ++contradictions;
      ADD_FAILURE() << "we say unsat, Z3 says sat: " << c.show_formula(f);
    }
    if (r.verdict == Verdict::Sat) {
      if (zr == z3::unsat) {
        ++contradictions;
        ADD_FAILURE() << "we say sat, Z3 says unsat: " << c.show_formula(f);
      }
      // Our witness, substituted exactly, must satisfy the formula in Z3's exact arithmetic.
      z3::solver w(z);
      w.add(zf);
      for (std::size_t k = 0; k < g.vars().size(); ++k) {
        w.add(g.vars()[k].theirs == rational(z, r.witness.point[k]));
      }
      if (w.check() != z3::sat) {
        ++contradictions;
        ADD_FAILURE() << "our witness fails in Z3: " << c.show_formula(f);
      }
      if (zr == z3::sat) ++agree_sat;
    }
    if (r.verdict == Verdict::Unsat && zr == z3::unsat) ++agree_unsat;
  }
  std::printf("Z3 agreement on %d formulas: %d sat, %d unsat agree; our unknowns %d, Z3 unknowns %d, "
              "contradictions %d; time ours %.2f s, Z3 %.2f s\n",
              n, agree_sat, agree_unsat, ours_unknown, z3_unknown, contradictions, ours_s, z3_s);
  EXPECT_EQ(contradictions, 0);
  EXPECT_EQ(smt2_mismatches, 0);
  EXPECT_GE(agree_sat + agree_unsat, n * 8 / 10);
}

}  // namespace
