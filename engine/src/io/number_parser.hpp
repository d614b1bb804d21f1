#pragma once

#include <array>
#include <cstdint>
#include <system_error>

#include <fast_float/fast_float.h>

namespace mathchan::io {

/// How a number was written, so a writer can give it back with the same precision.
struct NumberShape {
  int decimals = 0;       ///< digits after the decimal point (of the mantissa)
  bool exponent = false;  ///< written with E/e
};

inline constexpr std::array<double, 23> kPow10{1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/// Parses [+-]digits[.digits][(E|e)[+-]digits] at [p, end), correctly rounded (a fixed-point
/// digit loop, with fast_float for the rare numbers the loop cannot round exactly). Returns
/// the first character after the number, or nullptr when there is no number at p (this
/// includes "nan" and "inf", which are never accepted, and numbers too large for a double).
inline const char* parse_number(const char* p, const char* end, double& value,
                                NumberShape& shape) noexcept {
  const char* start = p;
  bool negative = false;
  if (p < end && (*p == '+' || *p == '-')) {
    negative = *p == '-';
    ++p;
  }
  const char* digits_start = p;
  std::uint64_t mantissa = 0;
  int significant = 0;
  int dropped = 0;  // integer digits beyond 19 significant ones
  while (p < end && *p == '0') ++p;
  while (p < end && static_cast<unsigned>(*p - '0') < 10) {
    if (significant < 19) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      ++significant;
    } else {
      ++dropped;
    }
    ++p;
  }
  bool any_digit = p > digits_start;
  int decimals = 0;
  int fraction_used = 0;
  if (p < end && *p == '.') {
    ++p;
    const char* frac = p;
    while (p < end && static_cast<unsigned>(*p - '0') < 10) {
      if (significant == 0 && *p == '0') {
        ++fraction_used;
      } else if (significant < 19) {
        mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
        ++significant;
        ++fraction_used;
      }
      ++p;
    }
    decimals = static_cast<int>(p - frac);
    any_digit = any_digit || decimals > 0;
  }
  if (!any_digit) return nullptr;
  int exp10 = 0;
  bool has_exponent = false;
  if (p < end && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    bool exp_negative = false;
    if (q < end && (*q == '+' || *q == '-')) {
      exp_negative = *q == '-';
      ++q;
    }
    const char* exp_digits = q;
    int e = 0;
    while (q < end && static_cast<unsigned>(*q - '0') < 10) {
      if (e < 100000) e = e * 10 + (*q - '0');
      ++q;
    }
    if (q == exp_digits) return nullptr;
    exp10 = exp_negative ? -e : e;
    has_exponent = true;
    p = q;
  }
  shape.decimals = decimals;
  shape.exponent = has_exponent;
  const int power = exp10 + dropped - fraction_used;
  const bool exact_fraction = decimals == fraction_used || significant < 19;
  if (significant <= 15 && exact_fraction && power >= -22 && power <= 22 && dropped == 0) {
    double v = static_cast<double>(mantissa);
    v = power < 0 ? v / kPow10[static_cast<std::size_t>(-power)]
                  : v * kPow10[static_cast<std::size_t>(power)];
    value = negative ? -v : v;
    return p;
  }
  double v = 0.0;
  const char* from = (*start == '+' || *start == '-') ? start + 1 : start;
  const auto result = fast_float::from_chars(from, p, v);
  if (result.ec != std::errc() || result.ptr != p || !(v - v == 0.0)) return nullptr;
  value = negative ? -v : v;
  return p;
}

}  // namespace mathchan::io
