#include "exact_time.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>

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

std::optional<ExactTime> exact_time_of(double d) {
  if (!std::isfinite(d) || d < 0) return std::nullopt;
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::scientific);
  if (res.ec != std::errc()) return std::nullopt;
  // d.ddddde[+-]XX: the digits as an integer, then the exponent moves the decimal point.
  const std::string s(buf, res.ptr);
  const auto e = s.find('e');
  Wide digits = 0;
  int fraction_digits = 0;
  bool after_point = false;
  for (std::size_t i = 0; i < e; ++i) {
    if (s[i] == '.') {
      after_point = true;
      continue;
    }
    digits = digits * 10 + (s[i] - '0');
    if (after_point) ++fraction_digits;
  }
  int exponent = std::stoi(s.substr(e + 1)) - fraction_digits;
  Wide num = digits, den = 1;
  constexpr Wide kLimit = static_cast<Wide>(std::numeric_limits<std::int64_t>::max()) * 10;
  for (; exponent > 0; --exponent) {
    num *= 10;
    if (num > kLimit) return std::nullopt;
  }
  for (; exponent < 0; ++exponent) {
    den *= 10;
    if (den > kLimit) return std::nullopt;
  }
  return reduced(num, den);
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
