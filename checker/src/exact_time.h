// Exact time for motion durations (SEMANTICS §3 "Durations"): a non-negative rational num/den in
// lowest terms. A duration computed in doubles enters as the rational of its shortest decimal form
// (0.1 is 1/10, not the binary double nearest to it), so `0.1` then `0.2` end exactly when `0.3` does.
// Arithmetic that would overflow 64 bits gives nullopt; the caller reports it.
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

// The rational of the shortest decimal that reads back as `d`; nullopt for NaN, infinities, negative
// values or more digits than 64 bits hold.
std::optional<ExactTime> exact_time_of(double d);

std::optional<ExactTime> add(const ExactTime& a, const ExactTime& b);
std::optional<ExactTime> subtract(const ExactTime& a, const ExactTime& b);  // requires a >= b

// "3", "0.25", or "1/3" when the decimal does not end.
std::string to_text(const ExactTime& t);

}  // namespace pgcd::checker
