// Every enclosure contains MPFR's correctly rounded value: >= 10^6 random intervals with points
// inside them, including huge arguments and the doubles nearest multiples of pi/2.
//
// MPFR computes f(x) at 53 bits in round-to-nearest with its ternary value, which says on which side of the
// exact value the rounded one lies; from it we get d <= f(x) <= u with d, u adjacent 53-bit numbers, and
// require lo <= d and u <= hi (equivalent to lo <= f(x) <= hi for doubles lo, hi).
#include <gtest/gtest.h>
#include <mpfr.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pgcd/solver/interval.h"

#ifndef PGCD_SOLVER_SAMPLE_DIVISOR
#define PGCD_SOLVER_SAMPLE_DIVISOR 1
#endif

namespace {

using pgcd::solver::Interval;
namespace s = pgcd::solver;

constexpr long kDivisor = PGCD_SOLVER_SAMPLE_DIVISOR;

class Mpfr {
 public:
  Mpfr() {
    mpfr_inits2(53, x_, y_, r_, d_, u_, static_cast<mpfr_ptr>(nullptr));
  }
  ~Mpfr() { mpfr_clears(x_, y_, r_, d_, u_, static_cast<mpfr_ptr>(nullptr)); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;

  enum class F { Sin, Cos, Tan, Sqrt, Atan2, Add, Sub, Mul, Div };

  // True when enclosure e contains f(x[, y]).
  bool contains(F f, const Interval& e, double x, double y = 0) {
    mpfr_set_d(x_, x, MPFR_RNDN);
    mpfr_set_d(y_, y, MPFR_RNDN);
    int t = 0;
    switch (f) {
      case F::Sin: t = mpfr_sin(r_, x_, MPFR_RNDN); break;
      case F::Cos: t = mpfr_cos(r_, x_, MPFR_RNDN); break;
      case F::Tan: t = mpfr_tan(r_, x_, MPFR_RNDN); break;
      case F::Sqrt: t = mpfr_sqrt(r_, x_, MPFR_RNDN); break;
      case F::Atan2: t = mpfr_atan2(r_, x_, y_, MPFR_RNDN); break;  // atan2(x, y): x is the ordinate
      case F::Add: t = mpfr_add(r_, x_, y_, MPFR_RNDN); break;
      case F::Sub: t = mpfr_sub(r_, x_, y_, MPFR_RNDN); break;
      case F::Mul: t = mpfr_mul(r_, x_, y_, MPFR_RNDN); break;
      case F::Div: t = mpfr_div(r_, x_, y_, MPFR_RNDN); break;
    }
    mpfr_set(d_, r_, MPFR_RNDN);
    mpfr_set(u_, r_, MPFR_RNDN);
    if (t > 0) mpfr_nextbelow(d_);
    if (t < 0) mpfr_nextabove(u_);
    ++checks;
    return mpfr_cmp_d(d_, e.lo) >= 0 && mpfr_cmp_d(u_, e.hi) <= 0;
  }

  long checks = 0;

 private:
  mpfr_t x_, y_, r_, d_, u_;
};

double log_uniform(std::mt19937_64& rng, double lo_exp, double hi_exp) {
  return std::pow(10.0, std::uniform_real_distribution<double>(lo_exp, hi_exp)(rng));
}

// A random interval for the trig functions: ordinary, near k pi/2, huge, or a point.
Interval trig_interval(std::mt19937_64& rng) {
  const int kind = static_cast<int>(rng() % 10);
  const double sign = (rng() & 1) ? 1.0 : -1.0;
  double a = 0;
  double w = 0;
  if (kind < 4) {
    a = std::uniform_real_distribution<double>(-100.0, 100.0)(rng);
    w = log_uniform(rng, -16, 1);
  } else if (kind < 7) {  // near k pi/2, a few ulps to either side
    const double k = static_cast<double>(static_cast<long>(rng() % 2000001) - 1000000);
    a = k * 1.5707963267948966;
    const int steps = static_cast<int>(rng() % 9) - 4;
    for (int i = 0; i < std::abs(steps); ++i) a = std::nextafter(a, steps > 0 ? 1e308 : -1e308);
    w = (rng() & 1) ? 0.0 : log_uniform(rng, -16, -1) * std::max(1.0, std::fabs(a));
    if (rng() & 1) a -= w / 2;
  } else if (kind < 9) {  // huge
    a = sign * log_uniform(rng, 5, 300);
    w = (rng() & 1) ? 0.0 : std::fabs(a) * log_uniform(rng, -16, -13);
  } else {
    a = sign * log_uniform(rng, -300, 2);
  }
  const double b = a + w;
  return {a, std::max(a, b)};
}

// Points to check inside x: both ends, a random interior point, and the doubles nearest a multiple of
// pi/2 that lies inside.
std::vector<double> points_in(const Interval& x, std::mt19937_64& rng) {
  std::vector<double> p{x.lo, x.hi};
  p.push_back(std::clamp(x.lo + (x.hi - x.lo) * std::uniform_real_distribution<double>(0, 1)(rng),
                         x.lo, x.hi));
  const double k = std::round(x.mid() / 1.5707963267948966);
  if (std::fabs(k) < 1e15) {
    const double c = k * 1.5707963267948966;
    if (x.contains(c)) p.push_back(c);
  }
  return p;
}

TEST(EnclosureMpfrTest, TrigOverOneMillionIntervalsAndPoints) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(20261213);
  Mpfr m;
  const long n = 450000 / kDivisor;
  long misses = 0;
  for (long i = 0; i < n; ++i) {
    const Interval x = trig_interval(rng);
    const Interval es = s::sin(x);
    const Interval ec = s::cos(x);
    const Interval et = s::tan(x);
    for (double p : points_in(x, rng)) {
      if (!m.contains(Mpfr::F::Sin, es, p)) {
        if (++misses < 10) ADD_FAILURE() << "sin" << x.str() << " = " << es.str() << " misses x = " << p;
      }
      if (!m.contains(Mpfr::F::Cos, ec, p)) {
        if (++misses < 10) ADD_FAILURE() << "cos" << x.str() << " = " << ec.str() << " misses x = " << p;
      }
      if (!m.contains(Mpfr::F::Tan, et, p)) {
        if (++misses < 10) ADD_FAILURE() << "tan" << x.str() << " = " << et.str() << " misses x = " << p;
      }
    }
  }
  EXPECT_EQ(misses, 0);
  std::printf("trig: %ld intervals, %ld MPFR checks, %.2f s\n", n, m.checks,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

TEST(EnclosureMpfrTest, SqrtAtan2AndFieldOperations) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(7);
  Mpfr m;
  const long n = 550000 / kDivisor;
  long misses = 0;
  auto random_interval = [&rng]() {
    const int kind = static_cast<int>(rng() % 4);
    const double sign = (rng() & 1) ? 1.0 : -1.0;
    const double a = kind == 0 ? std::uniform_real_distribution<double>(-10, 10)(rng)
                               : sign * log_uniform(rng, kind == 1 ? -300 : -20, kind == 3 ? 300 : 20);
    const double w = (rng() % 4 == 0) ? 0.0 : std::fabs(a) * log_uniform(rng, -16, 0);
    return Interval(a, a + w >= a ? a + w : a);
  };
  auto pick = [&rng](const Interval& x) {
    switch (rng() % 3) {
      case 0: return x.lo;
      case 1: return x.hi;
      default:
        return std::clamp(x.lo + (x.hi - x.lo) * std::uniform_real_distribution<double>(0, 1)(rng), x.lo,
                          x.hi);
    }
  };
  auto check = [&](Mpfr::F f, const char* name, const Interval& e, double p, double q,
                   const Interval& x, const Interval& y) {
    if (std::isinf(e.lo) && std::isinf(e.hi)) return;  // the entire line contains everything
    if (!m.contains(f, e, p, q)) {
      if (++misses < 10) {
        ADD_FAILURE() << name << " " << x.str() << " " << y.str() << " = " << e.str() << " misses " << p
                      << ", " << q;
      }
    }
  };
  for (long i = 0; i < n; ++i) {
    const Interval x = random_interval();
    const Interval y = random_interval();
    const double p = pick(x);
    const double q = pick(y);
    const Interval ax = s::abs(x);
    check(Mpfr::F::Sqrt, "sqrt", s::sqrt(ax), std::fabs(p), 0, ax, ax);
    check(Mpfr::F::Atan2, "atan2", s::atan2(x, y), p, q, x, y);
    const Interval sum = x + y;
    const Interval diff = x - y;
    const Interval prod = x * y;
    const double pq = p * q;
    if (std::isfinite(p + q)) check(Mpfr::F::Add, "add", sum, p, q, x, y);
    if (std::isfinite(p - q)) check(Mpfr::F::Sub, "sub", diff, p, q, x, y);
    if (std::isfinite(pq)) check(Mpfr::F::Mul, "mul", prod, p, q, x, y);
    if (!y.contains(0.0) && std::isfinite(p / q)) check(Mpfr::F::Div, "div", x / y, p, q, x, y);
  }
  EXPECT_EQ(misses, 0);
  std::printf("sqrt/atan2/field: %ld interval pairs, %ld MPFR checks, %.2f s\n", n, m.checks,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

// atan2 on boxes that touch the cut x <= 0, y = 0 from above: y = [0, h] with 0 the real zero (also
// -0.0), where the angle is pi on the cut and continuous.
TEST(EnclosureMpfrTest, Atan2TouchingTheCutFromAbove) {
  std::mt19937_64 rng(11);
  Mpfr m;
  long misses = 0;
  const long n = 100000 / kDivisor;
  for (long i = 0; i < n; ++i) {
    const double h = log_uniform(rng, -12, 1);
    const double xl = -log_uniform(rng, -6, 2);
    const double xh = (rng() % 2) ? xl * std::uniform_real_distribution<double>(0, 1)(rng) : xl;
    const Interval y((rng() % 2) ? 0.0 : -0.0, (rng() % 4) ? h : 0.0);
    const Interval x(xl, xh);
    const Interval e = s::atan2(y, x);
    const double p = (rng() % 3) ? 0.0 : std::uniform_real_distribution<double>(0, y.hi)(rng);
    const double q = std::uniform_real_distribution<double>(xl, xh)(rng);
    if (!m.contains(Mpfr::F::Atan2, e, p, q) && misses++ < 5) {
      ADD_FAILURE() << "atan2(" << p << ", " << q << ") not in " << e.str();
    }
    EXPECT_LT(e.hi - e.lo, 6.0);  // not the whole circle
  }
  EXPECT_EQ(misses, 0);
}

}  // namespace
