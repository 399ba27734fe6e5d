// Outward-rounded interval arithmetic; see interval.h for the soundness argument.
#include "pgcd/solver/interval.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

// The error-free products need fma; without -mfma GCC calls libm's fma() for every one. Functions using
// it get a clone for CPUs with FMA (chosen once at load time); the results are the same on both (fma is
// exact either way).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__FMA__)
#define PGCD_FMA_CLONES __attribute__((target_clones("fma", "default")))
#else
#define PGCD_FMA_CLONES
#endif

namespace pgcd::solver {
namespace {

using interval_detail::next_up;
using interval_detail::next_down;
using interval_detail::fallback_down;
using interval_detail::fallback_up;
using interval_detail::directed;
using interval_detail::add_error_sign;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMax = std::numeric_limits<double>::max();
// Below this magnitude the error-free transformations may lose exactness (underflow): widen both ways.
constexpr double kTiny = 0x1p-960;
// Ulps added per side to a libm value of sin, cos, atan2 (glibc measured <= 0.52 ulp) and tan.
constexpr int kTrigUlps = 2;
constexpr int kTanUlps = 4;

double widen_down(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = next_down(x);
  return x;
}
double widen_up(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = next_up(x);
  return x;
}

[[gnu::always_inline]] inline int mul_error_sign(double a, double b, double p) {
  if (!std::isfinite(p) || std::fabs(p) < kTiny) return 2;
  const double e = std::fma(a, b, -p);  // exact when the product does not underflow
  return e > 0 ? 1 : (e < 0 ? -1 : 0);
}

[[gnu::always_inline]] inline int div_error_sign(double a, double b, double q) {
  if (!std::isfinite(q) || !std::isfinite(a) || !std::isfinite(b)) return 2;
  if (std::fabs(q) < kTiny || std::fabs(a) < kTiny || std::fabs(b) < kTiny) return 2;
  const double r = std::fma(-q, b, a);  // a - q b, exact for q = RN(a / b) without underflow
  if (r == 0) return 0;
  return ((r > 0) == (b > 0)) ? 1 : -1;  // a / b - q = r / b
}

double pow_up_nonneg(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r = mul_up(r, x);
  return r;
}
double pow_down_nonneg(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r = mul_down(r, x);
  return r;
}

// A double r >= v^(1/n) (v >= 0), verified by r^n >= v with downward-rounded powers.
double root_up(double v, int n) {
  if (v <= 0) return 0.0;
  if (std::isinf(v)) return kInf;
  double r = next_up(std::pow(v, 1.0 / n));
  for (int i = 0; i < 200; ++i) {
    if (pow_down_nonneg(r, n) >= v) return r;
    r = r + std::fabs(r) * 0x1p-50 + std::numeric_limits<double>::denorm_min();
  }
  return kInf;
}
// A double r <= v^(1/n) (v >= 0), verified by r^n <= v with upward-rounded powers.
double root_down(double v, int n) {
  if (v <= 0) return 0.0;
  if (std::isinf(v)) return kMax;
  double r = next_down(std::pow(v, 1.0 / n));
  for (int i = 0; i < 200 && r > 0; ++i) {
    if (pow_up_nonneg(r, n) <= v) return r;
    r = r - std::fabs(r) * 0x1p-50;
  }
  return 0.0;
}

enum class Trig { Sin, Cos };

// Integers k that may satisfy k pi/2 in [a, b] (a superset): [kmin, kmax]. False when they cannot be
// resolved (huge arguments).
bool quarter_period_range(double a, double b, double& kmin, double& kmax) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  const double qa = a * kTwoOverPi;
  const double qb = b * kTwoOverPi;
  // q is within a few ulps of exact a 2/pi; the slack is far larger and only adds critical points.
  const double sa = std::fabs(qa) * 1e-13 + 1e-9;
  const double sb = std::fabs(qb) * 1e-13 + 1e-9;
  kmin = std::ceil(qa - sa);
  kmax = std::floor(qb + sb);
  return std::fabs(kmin) < 0x1p50 && std::fabs(kmax) < 0x1p50;
}

int mod4(double k) {
  double m = std::fmod(k, 4.0);
  if (m < 0) m += 4.0;
  return static_cast<int>(m);
}

Interval sin_cos(const Interval& x, Trig kind) {
  if (x.is_empty()) return Interval::empty();
  // Exact at zero (sin 0 = 0, cos 0 = 1): headings pinned to 0 then give exact rotations, so that a
  // pose reached through a frame shift can satisfy an exact equality.
  if (x.lo == 0.0 && x.hi == 0.0) return kind == Trig::Sin ? Interval{0.0, 0.0} : Interval{1.0, 1.0};
  const Interval full{-1.0, 1.0};
  if (!std::isfinite(x.lo) || !std::isfinite(x.hi) || x.hi - x.lo >= 6.3) return full;
  double kmin = 0;
  double kmax = 0;
  if (!quarter_period_range(x.lo, x.hi, kmin, kmax) || kmax - kmin >= 4) return full;
  const double fa = kind == Trig::Sin ? std::sin(x.lo) : std::cos(x.lo);
  const double fb = kind == Trig::Sin ? std::sin(x.hi) : std::cos(x.hi);
  double lo = widen_down(std::min(fa, fb), kTrigUlps);
  double hi = widen_up(std::max(fa, fb), kTrigUlps);
  for (double k = kmin; k <= kmax; k += 1.0) {
    const int m = mod4(k);
    const int max_at = kind == Trig::Sin ? 1 : 0;
    const int min_at = kind == Trig::Sin ? 3 : 2;
    if (m == max_at) hi = 1.0;
    if (m == min_at) lo = -1.0;
  }
  return {std::max(lo, -1.0), std::min(hi, 1.0)};
}

}  // namespace

double Interval::mid() const {
  if (is_empty()) return 0.0;
  if (std::isinf(lo) && std::isinf(hi)) return 0.0;
  if (std::isinf(lo)) return std::max(-kMax, hi >= 0 ? -1.0 : 2 * hi - 1);
  if (std::isinf(hi)) return std::min(kMax, lo <= 0 ? 1.0 : 2 * lo + 1);
  const double m = lo / 2 + hi / 2;
  return std::clamp(m, lo, hi);
}

std::string Interval::str() const {
  if (is_empty()) return "[empty]";
  char buf[80];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g]", lo, hi);
  return buf;
}

Interval intersect(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  Interval r{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
  return r.is_empty() ? Interval::empty() : r;
}

Interval hull(const Interval& a, const Interval& b) {
  if (a.is_empty()) return b;
  if (b.is_empty()) return a;
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

PGCD_FMA_CLONES double mul_down(double a, double b) {
  if (a == 0 || b == 0) return 0.0;  // 0 times any real (an infinite bound is a limit) is 0
  const double p = a * b;
  return directed(p, mul_error_sign(a, b, p), true, std::isfinite(a) && std::isfinite(b));
}
PGCD_FMA_CLONES double mul_up(double a, double b) {
  if (a == 0 || b == 0) return 0.0;
  const double p = a * b;
  return directed(p, mul_error_sign(a, b, p), false, std::isfinite(a) && std::isfinite(b));
}
PGCD_FMA_CLONES double div_down(double a, double b) {
  if (a == 0) return 0.0;
  const double q = a / b;
  return directed(q, div_error_sign(a, b, q), true, std::isfinite(a) && std::isfinite(b));
}
PGCD_FMA_CLONES double div_up(double a, double b) {
  if (a == 0) return 0.0;
  const double q = a / b;
  return directed(q, div_error_sign(a, b, q), false, std::isfinite(a) && std::isfinite(b));
}

// mul_down(a, b) and mul_up(a, b) at once (one product, one error term): the same two values.
[[gnu::always_inline]] static inline void mul_both(double a, double b, double& down, double& up) {
  if (a == 0 || b == 0) {
    down = up = 0.0;
    return;
  }
  const double p = a * b;
  const int sign = mul_error_sign(a, b, p);
  const bool finite = std::isfinite(a) && std::isfinite(b);
  down = directed(p, sign, true, finite);
  up = directed(p, sign, false, finite);
}

// The minimum of the down-rounded and the maximum of the up-rounded products of the bounds, as before;
// a point operand (a constant, a fixed variable) has one bound, so its two products are computed once.
PGCD_FMA_CLONES Interval operator*(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  double lo = 0, hi = 0, l = 0, h = 0;
  mul_both(a.lo, b.lo, lo, hi);
  const bool ap = a.lo == a.hi, bp = b.lo == b.hi;
  if (!bp) {
    mul_both(a.lo, b.hi, l, h);
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  }
  if (!ap) {
    mul_both(a.hi, b.lo, l, h);
    lo = std::min(lo, l);
    hi = std::max(hi, h);
    if (!bp) {
      mul_both(a.hi, b.hi, l, h);
      lo = std::min(lo, l);
      hi = std::max(hi, h);
    }
  }
  return {lo, hi};
}

PGCD_FMA_CLONES Interval operator/(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  if (b.lo == 0 && b.hi == 0) return Interval::empty();
  if (b.contains(0.0)) return Interval::entire();
  const double lo = std::min({div_down(a.lo, b.lo), div_down(a.lo, b.hi), div_down(a.hi, b.lo),
                              div_down(a.hi, b.hi)});
  const double hi =
      std::max({div_up(a.lo, b.lo), div_up(a.lo, b.hi), div_up(a.hi, b.lo), div_up(a.hi, b.hi)});
  return {lo, hi};
}

// pow(a, 2) without its loops: the same bounds (pow_down_nonneg(m, 2) is mul_down(m, m), 1 * m being
// exact); the ball and ring tests square thousands of intervals per box.
Interval sqr(const Interval& a) {
  if (a.is_empty()) return a;
  const double m = a.contains(0.0) ? 0.0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
  const double M = std::max(std::fabs(a.lo), std::fabs(a.hi));
  return {mul_down(m, m), mul_up(M, M)};
}

Interval pow(const Interval& a, int n) {
  if (a.is_empty()) return a;
  if (n == 0) return Interval::point(1.0);
  if (n < 0) return Interval::point(1.0) / pow(a, -n);
  if (n == 1) return a;
  if (n % 2 == 0) {
    const double m = a.contains(0.0) ? 0.0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
    const double M = std::max(std::fabs(a.lo), std::fabs(a.hi));
    return {pow_down_nonneg(m, n), pow_up_nonneg(M, n)};
  }
  const double lo = a.lo >= 0 ? pow_down_nonneg(a.lo, n) : -pow_up_nonneg(-a.lo, n);
  const double hi = a.hi >= 0 ? pow_up_nonneg(a.hi, n) : -pow_down_nonneg(-a.hi, n);
  return {lo, hi};
}

Interval pow_inverse(const Interval& z, const Interval& x, int n) {
  if (z.is_empty() || x.is_empty()) return Interval::empty();
  if (n % 2 == 1) {
    const double lo = z.lo >= 0 ? root_down(z.lo, n) : -root_up(-z.lo, n);
    const double hi = z.hi >= 0 ? root_up(z.hi, n) : -root_down(-z.hi, n);
    return intersect(x, {lo, hi});
  }
  const Interval zp = intersect(z, {0.0, kInf});
  if (zp.is_empty()) return Interval::empty();
  const double R = root_up(zp.hi, n);
  const double r = root_down(zp.lo, n);
  return hull(intersect(x, {r, R}), intersect(x, {-R, -r}));
}

PGCD_FMA_CLONES Interval sqrt(const Interval& a) {
  const Interval d = intersect(a, {0.0, kInf});
  if (d.is_empty()) return d;
  auto bound = [](double v, bool down) {
    if (v == 0 || std::isinf(v)) return v;
    const double s = std::sqrt(v);
    if (v < kTiny) return down ? std::max(0.0, next_down(s)) : next_up(s);
    const double r = std::fma(-s, s, v);  // v - s^2, exact
    if (down) return r < 0 ? std::max(0.0, next_down(s)) : s;
    return r > 0 ? next_up(s) : s;
  };
  return {bound(d.lo, true), bound(d.hi, false)};
}

Interval abs(const Interval& a) {
  if (a.is_empty()) return a;
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return -a;
  return {0.0, std::max(-a.lo, a.hi)};
}

Interval min(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
}

Interval max(const Interval& a, const Interval& b) {
  if (a.is_empty() || b.is_empty()) return Interval::empty();
  return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval sin(const Interval& a) { return sin_cos(a, Trig::Sin); }
Interval cos(const Interval& a) { return sin_cos(a, Trig::Cos); }

Interval tan(const Interval& a) {
  if (a.is_empty()) return a;
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.hi - a.lo >= 3.1) return Interval::entire();
  double kmin = 0;
  double kmax = 0;
  if (!quarter_period_range(a.lo, a.hi, kmin, kmax) || kmax - kmin >= 2) return Interval::entire();
  for (double k = kmin; k <= kmax; k += 1.0) {
    if (mod4(k) % 2 == 1) return Interval::entire();  // a pole may lie in a
  }
  return {widen_down(std::tan(a.lo), kTanUlps), widen_up(std::tan(a.hi), kTanUlps)};
}

Interval pi_interval() {
  constexpr double kPi = 3.141592653589793116;  // RN(pi) < pi
  return {kPi, next_up(kPi)};
}

Interval atan2(const Interval& y, const Interval& x) {
  if (y.is_empty() || x.is_empty()) return Interval::empty();
  const double pi_hi = pi_interval().hi;
  // A box in the closed upper half-plane without the origin touches the cut only from above, where the
  // angle tends to its value pi on the cut (atan2(0, x < 0) = pi for the real 0): it stays continuous.
  const bool upper = y.lo >= 0 && !(y.lo <= 0 && x.lo <= 0 && x.hi >= 0);
  if (y.lo <= 0 && y.hi >= 0 && x.lo <= 0 && !upper) return {-pi_hi, pi_hi};
  // The box misses the origin and the cut (or meets the cut from above): the angle is continuous and
  // monotone along every segment of the box, so its extremes are at corners.
  double lo = kInf;
  double hi = -kInf;
  for (double yy : {y.lo, y.hi}) {
    for (double xx : {x.lo, x.hi}) {
      const double v = std::atan2(upper && yy == 0 ? +0.0 : yy, xx);  // -0.0 is the real 0: pi
      lo = std::min(lo, widen_down(v, kTrigUlps));
      hi = std::max(hi, widen_up(v, kTrigUlps));
    }
  }
  return {std::max(lo, -pi_hi), std::min(hi, pi_hi)};
}

}  // namespace pgcd::solver
