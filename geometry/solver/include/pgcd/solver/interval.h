// Closed real intervals [lo, hi] of doubles with outward rounding, and rigorous enclosures of the
// elementary functions. Soundness contract: for every real x in X, f(x) lies in F(X).
//
// Field operations compute the round-to-nearest result and then the exact sign of its error with an
// error-free transformation (TwoSum for + and -, fma for *, / and sqrt); the bound on the side of the
// true value moves one ulp outward (std::nextafter), the other stays. Results are therefore exact when the
// operation is exact (x - 0.3 at x = 0.3 is [0, 0]) and otherwise one ulp wide. Near underflow or overflow,
// where the transformations are not error-free, both bounds move outward. This needs the dynamic rounding
// mode to be round-to-nearest (checked by solve()) and no value-changing optimisation: every TU is
// compiled with -frounding-math, which also stops GCC from folding rounded operations at compile time.
// sin, cos, tan and atan2 use glibc's values widened by 2 ulp per side (glibc: <= 0.52 ulp measured; the
// MPFR test in tests/solver checks >= 10^6 samples); sqrt is correctly rounded by IEEE 754.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

namespace pgcd::solver {

struct Interval {
  double lo = 1.0;  // empty when lo > hi (the default is empty)
  double hi = 0.0;

  Interval() = default;
  constexpr Interval(double l, double h) : lo(l), hi(h) {}
  static constexpr Interval point(double v) { return {v, v}; }
  static constexpr Interval entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  static constexpr Interval empty() { return {1.0, 0.0}; }

  [[nodiscard]] bool is_empty() const { return !(lo <= hi); }
  [[nodiscard]] bool contains(double v) const { return lo <= v && v <= hi; }
  [[nodiscard]] bool is_point() const { return lo == hi; }
  [[nodiscard]] double width() const { return is_empty() ? 0.0 : hi - lo; }
  // A point inside (the midpoint when both bounds are finite).
  [[nodiscard]] double mid() const;
  [[nodiscard]] std::string str() const;
  friend bool operator==(const Interval&, const Interval&) = default;
};

Interval intersect(const Interval& a, const Interval& b);
Interval hull(const Interval& a, const Interval& b);

// The rounding machinery of + and -, inline: they are most of the arithmetic of every enclosure, and a
// call per bound cost as much as the arithmetic (geometry_benchmark's BM_IntervalRotateVertex).
namespace interval_detail {

// std::nextafter(x, +-inf) without the libm call: the same values for every input, NaN included, by
// stepping the IEEE 754 bit pattern.
inline double next_up(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;  // NaN, +inf
  if (x == 0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  u = x > 0 ? u + 1 : u - 1;
  std::memcpy(&x, &u, sizeof u);
  return x;
}
inline double next_down(double x) { return -next_up(-x); }

// Result of a rounded operation whose error could not be determined: move both ways.
[[gnu::always_inline]] inline double fallback_down(double r, bool operands_finite) {
  if (std::isnan(r)) return -std::numeric_limits<double>::infinity();
  if (std::isinf(r) && !operands_finite) return r;
  return next_down(r);
}
[[gnu::always_inline]] inline double fallback_up(double r, bool operands_finite) {
  if (std::isnan(r)) return std::numeric_limits<double>::infinity();
  if (std::isinf(r) && !operands_finite) return r;
  return next_up(r);
}

// Sign of (exact a + b) - fl(a + b): -1, 0, +1, or 2 when unknown.
[[gnu::always_inline]] inline int add_error_sign(double a, double b, double s) {
  if (!std::isfinite(s) || !std::isfinite(a) || !std::isfinite(b)) return 2;
  const double bb = s - a;
  const double err = (a - (s - bb)) + (b - bb);  // TwoSum (Knuth): exact in round-to-nearest
  return err > 0 ? 1 : (err < 0 ? -1 : 0);
}

[[gnu::always_inline]] inline double directed(double r, int sign, bool down, bool operands_finite) {
  if (sign == 2) return down ? fallback_down(r, operands_finite) : fallback_up(r, operands_finite);
  if (down) return sign < 0 ? next_down(r) : r;
  return sign > 0 ? next_up(r) : r;
}

}  // namespace interval_detail

// Outward-rounded scalar operations: down_*(a, b) <= exact <= up_*(a, b).
inline double add_down(double a, double b) {
  const double s = a + b;
  return interval_detail::directed(s, interval_detail::add_error_sign(a, b, s), true, std::isfinite(a) && std::isfinite(b));
}
inline double add_up(double a, double b) {
  const double s = a + b;
  return interval_detail::directed(s, interval_detail::add_error_sign(a, b, s), false, std::isfinite(a) && std::isfinite(b));
}
double mul_down(double a, double b);
double mul_up(double a, double b);
double div_down(double a, double b);
double div_up(double a, double b);

inline Interval operator-(const Interval& a) {
  if (a.is_empty()) return a;
  return {-a.hi, -a.lo};
}
inline Interval operator+(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  // x + 0 is x exactly (also for an infinite x): the value add_down / add_up give.
  if (b.lo == 0 && b.hi == 0) return a;
  if (a.lo == 0 && a.hi == 0) return b;
  return {add_down(a.lo, b.lo), add_up(a.hi, b.hi)};
}
inline Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }
Interval operator*(const Interval& a, const Interval& b);
// Division by an interval containing 0 gives the entire line (or empty when b is [0, 0]: undefined).
Interval operator/(const Interval& a, const Interval& b);

Interval sqr(const Interval& a);
Interval pow(const Interval& a, int n);  // integer power; negative n is 1 / a^-n
Interval sqrt(const Interval& a);        // of a ∩ [0, inf); empty when a < 0
Interval abs(const Interval& a);
Interval min(const Interval& a, const Interval& b);
Interval max(const Interval& a, const Interval& b);
Interval sin(const Interval& a);
Interval cos(const Interval& a);
Interval tan(const Interval& a);  // entire when a pole pi/2 + k pi may lie in a
// atan2(y, x) in (-pi, pi] (atan2(0, x < 0) = pi, also for -0.0); the whole [-pi, pi] when the box may
// touch the origin, or the cut x <= 0, y = 0 other than from above (y >= 0).
Interval atan2(const Interval& y, const Interval& x);

// Inverse images used by the contractor: every x in `x` with x^n in z (n >= 1).
Interval pow_inverse(const Interval& z, const Interval& x, int n);

// Enclosure of pi.
Interval pi_interval();

}  // namespace pgcd::solver
