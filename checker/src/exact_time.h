// Exact time for motion durations (SEMANTICS §3 "Durations"): a non-negative rational num/den in
// lowest terms. A duration is computed in doubles; it enters as the simplest rational (smallest
// denominator) within kDurationUlps units in the last place of the double when that rational is a
// decimal or has a denominator of at most kSimpleDenominator: 0.1 is 1/10, 0.1 + 0.2 is 3/10, 1/3 is
// 1/3 (three `1/3` end exactly when `1` does). Otherwise (pi / 2) it is the double's exact binary
// value, so halves and quarters of one irrational add up to it; thirds of pi need not. Arithmetic that
// would overflow 64 bits gives nullopt; the caller reports it.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>

namespace pgcd::checker {

struct ExactTime {
  std::int64_t num = 0;
  std::int64_t den = 1;

  static ExactTime zero() { return {}; }
  static ExactTime one() { return {1, 1}; }
  bool is_zero() const { return num == 0; }

  friend bool operator==(const ExactTime&, const ExactTime&) = default;
  friend std::strong_ordering operator<=>(const ExactTime& a, const ExactTime& b);
};

// How far from the computed double the rational may lie, in units in the last place.
inline constexpr int kDurationUlps = 4;
// The largest denominator of a fraction that is not a decimal taken as meant (1/3, 2/7, 5/12).
inline constexpr std::int64_t kSimpleDenominator = 1'000'000;

// The exact time of the duration `d` (see above); nullopt for NaN, infinities, negative values or
// a rational that 64 bits do not hold.
std::optional<ExactTime> exact_time_of(double d);

std::optional<ExactTime> add(const ExactTime& a, const ExactTime& b);
std::optional<ExactTime> subtract(const ExactTime& a, const ExactTime& b);  // requires a >= b

// "3", "0.25", or "1/3" when the decimal does not end.
std::string to_text(const ExactTime& t);

}  // namespace pgcd::checker
