#include "exact_time.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace pgcd::checker {

namespace {

__extension__ typedef __int128 Wide;  // GCC and Clang; -Wpedantic accepts it so

std::optional<ExactTime> reduced(Wide num, Wide den) {
  if (den <= 0 || num < 0) return std::nullopt;
  Wide a = num, b = den;
  while (b != 0) {
    const Wide r = a % b;
    a = b;
    b = r;
  }
  const Wide g = a == 0 ? 1 : a;
  num /= g;
  den /= g;
  constexpr Wide kMax = std::numeric_limits<std::int64_t>::max();
  if (num > kMax || den > kMax) return std::nullopt;
  return ExactTime{static_cast<std::int64_t>(num), static_cast<std::int64_t>(den)};
}

}  // namespace

std::strong_ordering operator<=>(const ExactTime& a, const ExactTime& b) {
  return static_cast<Wide>(a.num) * b.den <=> static_cast<Wide>(b.num) * a.den;
}

namespace {

// A double as the exact fraction num/den (den a power of two); nullopt where 128 bits do not hold it.
struct Fraction {
  Wide num = 0, den = 1;
};

std::optional<Fraction> exact_fraction(double d) {
  int exponent = 0;
  const double mantissa = std::frexp(d, &exponent);  // d = mantissa * 2^exponent, mantissa in [0.5, 1)
  Wide num = static_cast<Wide>(std::ldexp(mantissa, 53));  // exact: 53 significant bits
  exponent -= 53;
  Wide den = 1;
  for (; exponent > 0; --exponent) {
    if (num > (static_cast<Wide>(1) << 120)) return std::nullopt;
    num *= 2;
  }
  for (; exponent < 0; ++exponent) {
    if (num % 2 == 0) {
      num /= 2;
    } else {
      if (den > (static_cast<Wide>(1) << 120)) return std::nullopt;
      den *= 2;
    }
  }
  return Fraction{num, den};
}

// The simplest fraction (smallest denominator, then smallest numerator) in the closed interval
// [lo, hi], 0 <= lo <= hi, by the continued fraction of the two ends: where their integer parts
// differ an integer lies between them, else the common part is taken and the rest inverted.
std::optional<ExactTime> simplest_between(Fraction lo, Fraction hi) {
  // Continued-fraction terms of the result, and the convergents built from them at the end.
  std::vector<Wide> terms;
  for (int depth = 0; depth < 200; ++depth) {
    const Wide lo_floor = lo.num / lo.den;
    if (lo_floor * lo.den == lo.num) {  // lo is an integer: it is the simplest
      terms.push_back(lo_floor);
      break;
    }
    const Wide hi_floor = hi.num / hi.den;
    if (hi_floor > lo_floor) {  // lo_floor + 1 <= hi
      terms.push_back(lo_floor + 1);
      break;
    }
    terms.push_back(lo_floor);
    // x = lo_floor + 1/y with y in [1/(hi - lo_floor), 1/(lo - lo_floor)]
    const Fraction next_lo{hi.den, hi.num - lo_floor * hi.den};
    const Fraction next_hi{lo.den, lo.num - lo_floor * lo.den};
    lo = next_lo;
    hi = next_hi;
  }
  Wide p = 1, q = 0, p_prev = 0, q_prev = 1;  // convergents h(n-1)/k(n-1), h(n-2)/k(n-2)
  constexpr Wide kMax = std::numeric_limits<std::int64_t>::max();
  for (const Wide a : terms) {
    if (a > kMax) return std::nullopt;  // p or q is at least 1, so the product would not fit
    const Wide p_next = a * p + p_prev, q_next = a * q + q_prev;
    if (p_next > kMax || q_next > kMax) return std::nullopt;
    p_prev = p;
    q_prev = q;
    p = p_next;
    q = q_next;
  }
  if (q == 0) return std::nullopt;
  return reduced(p, q);
}

bool is_decimal_denominator(std::int64_t den) {
  while (den % 2 == 0) den /= 2;
  while (den % 5 == 0) den /= 5;
  return den == 1;
}

}  // namespace

std::optional<ExactTime> exact_time_of(double d) {
  if (!std::isfinite(d) || d < 0) return std::nullopt;
  if (d == 0) return ExactTime::zero();
  double lo = d, hi = d;
  for (int i = 0; i < kDurationUlps; ++i) {
    lo = std::nextafter(lo, 0.0);
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
  }
  const auto lo_exact = exact_fraction(lo), hi_exact = exact_fraction(hi);
  if (!lo_exact || !hi_exact) return std::nullopt;
  const auto t = simplest_between(*lo_exact, *hi_exact);
  if (!t || t->is_zero()) return std::nullopt;  // a positive duration never becomes 0
  if (t->den <= kSimpleDenominator || is_decimal_denominator(t->den)) return t;
  // No simple form (pi / 2): the double's own binary value, so that halves add up to the whole.
  const auto exact = exact_fraction(d);
  if (!exact) return std::nullopt;
  return reduced(exact->num, exact->den);
}

std::optional<ExactTime> add(const ExactTime& a, const ExactTime& b) {
  return reduced(static_cast<Wide>(a.num) * b.den + static_cast<Wide>(b.num) * a.den,
                 static_cast<Wide>(a.den) * b.den);
}

std::optional<ExactTime> subtract(const ExactTime& a, const ExactTime& b) {
  return reduced(static_cast<Wide>(a.num) * b.den - static_cast<Wide>(b.num) * a.den,
                 static_cast<Wide>(a.den) * b.den);
}

std::string to_text(const ExactTime& t) {
  // A finite decimal exactly when the denominator has no prime factor but 2 and 5.
  std::int64_t rest = t.den;
  int twos = 0, fives = 0;
  while (rest % 2 == 0) {
    rest /= 2;
    ++twos;
  }
  while (rest % 5 == 0) {
    rest /= 5;
    ++fives;
  }
  if (rest != 1) return std::to_string(t.num) + "/" + std::to_string(t.den);
  const int places = std::max(twos, fives);
  // num/den = num * (10^places / den) / 10^places
  Wide scaled = static_cast<Wide>(t.num);
  Wide factor = 1;
  for (int i = 0; i < places; ++i) factor *= 10;
  scaled = scaled * (factor / t.den);
  std::string digits;
  Wide v = scaled;
  do {
    digits.insert(digits.begin(), static_cast<char>('0' + static_cast<int>(v % 10)));
    v /= 10;
  } while (v != 0);
  if (places == 0) return digits;
  while (static_cast<int>(digits.size()) <= places) digits.insert(digits.begin(), '0');
  digits.insert(digits.end() - places, '.');
  return digits;
}

}  // namespace pgcd::checker
