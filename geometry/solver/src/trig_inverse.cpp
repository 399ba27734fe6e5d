// Inverse images of sin, cos, tan and atan2: guessed pieces, certified cuts (see trig_inverse.h).
#include "trig_inverse.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgcd::solver::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.141592653589793;  // only for guesses; cuts are certified
// Beyond this magnitude or width the guess loop is skipped (k pi loses precision, many periods).
constexpr double kMaxGuessMagnitude = 1e6;
constexpr double kMaxGuessWidth = 8 * kPi;

// `misses(s)` certifies that no point of the slice s maps into z (by default: f(s) ∩ z = ∅ for a rigorous
// enclosure f).
template <class F>
auto misses_via(F f, const Interval& z) {
  return [f, z](const Interval& s) { return intersect(f(s), z).is_empty(); };
}

// Removes end slices of x certified by `misses` (sides: bit 0 low end, bit 1 high end). Sound for any
// sound predicate; as tight as it and the slice schedule.
template <class M>
Interval shave(Interval x, M misses, int sides = 3) {
  for (int side = 0; side < 2; ++side) {
    if ((sides & (1 << side)) == 0) continue;
    double frac = 0.5;
    for (int it = 0; it < 16 && !x.is_empty(); ++it) {
      const double w = x.hi - x.lo;
      if (!(w > 0) || !std::isfinite(w)) return x;
      const double c = side == 0 ? x.lo + w * frac : x.hi - w * frac;
      if (!(x.lo < c && c < x.hi)) break;
      const Interval slice = side == 0 ? Interval(x.lo, c) : Interval(c, x.hi);
      if (misses(slice)) {
        (side == 0 ? x.lo : x.hi) = c;  // [lo, c] (or [c, hi]) holds no solution, c included
      } else {
        frac /= 4;
        if (frac < 1.0 / 256) break;
      }
    }
  }
  return x;
}

// Moves the bounds of x to just outside the guessed hull g of the inverse image, each move certified by
// misses(cut slice); margins grow when a certification fails (the guess may be a few ulps inside, or
// ill-conditioned near an extremum). Sides that cannot be certified fall back to shaving.
template <class M>
Interval certify(const Interval& x, const Interval& g, M misses) {
  if (g.is_empty()) {
    if (misses(x)) return Interval::empty();
    return shave(x, misses);
  }
  Interval r = x;
  int failed = 0;
  static constexpr double kMargins[] = {1e-15, 1e-12, 1e-9, 1e-6, 1e-3};
  if (g.lo > x.lo) {
    bool ok = false;
    for (double m : kMargins) {
      const double c = g.lo - m * (1 + std::fabs(g.lo));
      if (!(c > x.lo)) {  // nothing worth cutting (not cutting is sound)
        ok = true;
        break;
      }
      if (misses(Interval(x.lo, c))) {
        r.lo = c;
        ok = true;
        break;
      }
    }
    if (!ok) failed |= 1;
  }
  if (g.hi < x.hi) {
    bool ok = false;
    for (double m : kMargins) {
      const double c = g.hi + m * (1 + std::fabs(g.hi));
      if (!(c < x.hi)) {
        ok = true;
        break;
      }
      if (misses(Interval(c, x.hi))) {
        r.hi = c;
        ok = true;
        break;
      }
    }
    if (!ok) failed |= 2;
  }
  return failed != 0 ? shave(r, misses, failed) : r;
}

bool guessable(const Interval& x) {
  return std::isfinite(x.lo) && std::isfinite(x.hi) && x.hi - x.lo <= kMaxGuessWidth &&
         std::fabs(x.lo) <= kMaxGuessMagnitude && std::fabs(x.hi) <= kMaxGuessMagnitude;
}

// Hull of x ∩ [base + k period + lo, base + k period + hi] over the k whose piece may meet x.
void add_pieces(const Interval& x, double period, double lo, double hi, Interval& g) {
  const double k0 = std::floor((x.lo - hi) / period) - 1;
  const double k1 = std::ceil((x.hi - lo) / period) + 1;
  for (double k = k0; k <= k1; k += 1) {
    const Interval piece = intersect(x, {k * period + lo, k * period + hi});
    if (!piece.is_empty()) g = hull(g, piece);
  }
}

}  // namespace

Interval sin_preimage(const Interval& z, const Interval& x) {
  const auto f = [](const Interval& s) { return sin(s); };
  if (x.is_empty()) return x;
  const Interval zc = intersect(z, {-1.0, 1.0});  // sin is within [-1, 1] exactly
  if (zc.is_empty()) return Interval::empty();
  const auto misses = misses_via(f, z);
  if (!guessable(x)) return shave(x, misses);
  const double al = std::asin(zc.lo);
  const double ah = std::asin(zc.hi);
  Interval g = Interval::empty();
  add_pieces(x, 2 * kPi, al, ah, g);             // rising branches around 2k pi
  add_pieces(x, 2 * kPi, kPi - ah, kPi - al, g);  // falling branches around (2k + 1) pi
  return certify(x, g, misses);
}

Interval cos_preimage(const Interval& z, const Interval& x) {
  const auto f = [](const Interval& s) { return cos(s); };
  if (x.is_empty()) return x;
  const Interval zc = intersect(z, {-1.0, 1.0});
  if (zc.is_empty()) return Interval::empty();
  const auto misses = misses_via(f, z);
  if (!guessable(x)) return shave(x, misses);
  const double cl = std::acos(zc.hi);  // acos is decreasing
  const double ch = std::acos(zc.lo);
  Interval g = Interval::empty();
  add_pieces(x, 2 * kPi, cl, ch, g);    // falling branches on [2k pi, (2k + 1) pi]
  add_pieces(x, 2 * kPi, -ch, -cl, g);  // rising branches on [(2k - 1) pi, 2k pi]
  return certify(x, g, misses);
}

Interval tan_preimage(const Interval& z, const Interval& x) {
  const auto f = [](const Interval& s) { return tan(s); };
  if (x.is_empty() || z.is_empty()) return Interval::empty();
  // A slice s narrower than pi holds at most one pole. If tan(s.lo) > z.hi and tan(s.hi) < z.lo then
  // tan(s.lo) > tan(s.hi), so it holds exactly one, and tan(s minus the pole) is
  // [tan s.lo, inf) ∪ (-inf, tan s.hi], which misses z (the pole itself is undefined: no solution).
  const auto misses = [f, z](const Interval& s) {
    if (intersect(f(s), z).is_empty()) return true;
    if (!(s.hi - s.lo < 3.0)) return false;
    const Interval tl = tan(Interval::point(s.lo));
    const Interval th = tan(Interval::point(s.hi));
    return std::isfinite(tl.lo) && std::isfinite(th.hi) && tl.lo > z.hi && th.hi < z.lo;
  };
  if (!guessable(x)) return shave(x, misses);
  const double tl = z.lo == -kInf ? -kPi / 2 : std::atan(z.lo);
  const double th = z.hi == kInf ? kPi / 2 : std::atan(z.hi);
  Interval g = Interval::empty();
  add_pieces(x, kPi, tl, th, g);
  return certify(x, g, misses);
}

bool atan2_preimage(const Interval& z, Interval& y, Interval& x) {
  if (z.is_empty() || y.is_empty() || x.is_empty()) return false;
  // Every point with atan2(y, x) = theta is r (cos theta, sin theta) with r > 0, theta in (-pi, pi].
  // Signs from theta alone (half pi enclosed by the exact halving of pi's enclosure):
  const Interval pi = pi_interval();
  if (z.lo > 0) y = intersect(y, {0.0, kInf});   // theta in (0, pi]
  if (z.hi < 0) y = intersect(y, {-kInf, 0.0});  // theta in (-pi, 0)
  if (z.lo > -pi.lo / 2 && z.hi < pi.lo / 2) x = intersect(x, {0.0, kInf});
  if (z.lo > pi.hi / 2 || z.hi < -pi.hi / 2) x = intersect(x, {-kInf, 0.0});
  // ... and from sin(theta), cos(theta):
  const Interval s = sin(z);
  const Interval c = cos(z);
  if (s.lo > 0) y = intersect(y, {0.0, kInf});
  if (s.hi < 0) y = intersect(y, {-kInf, 0.0});
  if (c.lo > 0) x = intersect(x, {0.0, kInf});
  if (c.hi < 0) x = intersect(x, {-kInf, 0.0});
  if (y.is_empty() || x.is_empty()) return false;
  if (!c.contains(0.0)) y = intersect(y, x * (s / c));  // y = x tan(theta)
  if (y.is_empty()) return false;
  if (!s.contains(0.0)) x = intersect(x, y * (c / s));  // x = y cot(theta)
  if (x.is_empty()) return false;
  const Interval xs = x;
  y = shave(y, misses_via([&xs](const Interval& v) { return atan2(v, xs); }, z));
  if (y.is_empty()) return false;
  const Interval ys = y;
  x = shave(x, misses_via([&ys](const Interval& u) { return atan2(ys, u); }, z));
  return !x.is_empty();
}

}  // namespace pgcd::solver::detail
