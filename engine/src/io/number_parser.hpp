#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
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

namespace detail {

/// The general digit loop behind parse_number (any number of digits).
inline const char* parse_number_general(const char* p, const char* end, double& value,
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

inline constexpr std::array<std::uint64_t, 9> kPow10Small{
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

/// Appends the run of decimal digits at [p, end) to `mantissa` (mantissa·10^k + digits; it
/// wraps past 19 digits, which the caller checks with `count`), eight at a time where eight
/// bytes are left. Returns the first character after the run.
inline const char* digit_run(const char* p, const char* end, std::uint64_t& mantissa,
                             int& count) noexcept {
  while (end - p >= 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, p, 8);  // p[0] in the lowest byte
    // non-zero in each byte that is not '0'..'9': high nibble not 3, or above '9'
    const std::uint64_t other =
        ((word & 0xF0F0F0F0F0F0F0F0ULL) ^ 0x3030303030303030ULL) |
        (((word + 0x0606060606060606ULL) & 0xF0F0F0F0F0F0F0F0ULL) ^ 0x3030303030303030ULL);
    const int n = other == 0 ? 8 : std::countr_zero(other) / 8;
    if (n == 0) return p;
    // the n digits into the top bytes, zeros (leading zeros of the number) below them
    std::uint64_t digits = (word - 0x3030303030303030ULL) << (8 * (8 - n));
    digits = digits * 10 + (digits >> 8);
    digits = (((digits & 0x000000FF000000FFULL) * 0x000F424000000064ULL) +
              (((digits >> 16) & 0x000000FF000000FFULL) * 0x0000271000000001ULL)) >>
             32;
    mantissa =
        mantissa * kPow10Small[static_cast<std::size_t>(n)] + static_cast<std::uint32_t>(digits);
    count += n;
    p += n;
    if (n < 8) return p;
  }
  while (p < end && static_cast<unsigned>(*p - '0') < 10) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    ++count;
    ++p;
  }
  return p;
}

}  // namespace detail

/// Parses [+-]digits[.digits][(E|e)[+-]digits] at [p, end), correctly rounded: up to 19 digits
/// and a power of ten within 10^±22 of a mantissa below 2^53 are read eight digits at a time
/// and converted with one exact operation; anything else goes through a general digit loop and
/// fast_float. Returns the first character after the number, or nullptr when there is no
/// number at p (this includes "nan" and "inf", which are never accepted, and numbers too large
/// for a double).
inline const char* parse_number(const char* p, const char* end, double& value,
                                NumberShape& shape) noexcept {
  const char* q = p;
  bool negative = false;
  if (q < end && (*q == '+' || *q == '-')) {
    negative = *q == '-';
    ++q;
  }
  std::uint64_t mantissa = 0;
  int integer_digits = 0;
  q = detail::digit_run(q, end, mantissa, integer_digits);
  int decimals = 0;
  if (q < end && *q == '.') q = detail::digit_run(q + 1, end, mantissa, decimals);
  if (integer_digits + decimals == 0) return nullptr;
  if (integer_digits + decimals > 19) return detail::parse_number_general(p, end, value, shape);
  int exp10 = 0;
  bool has_exponent = false;
  if (q < end && (*q == 'e' || *q == 'E')) {
    const char* r = q + 1;
    bool exp_negative = false;
    if (r < end && (*r == '+' || *r == '-')) {
      exp_negative = *r == '-';
      ++r;
    }
    const char* exp_digits = r;
    int e = 0;
    while (r < end && static_cast<unsigned>(*r - '0') < 10) {
      if (e < 100000) e = e * 10 + (*r - '0');
      ++r;
    }
    if (r == exp_digits) return nullptr;
    exp10 = exp_negative ? -e : e;
    has_exponent = true;
    q = r;
  }
  const int power = exp10 - decimals;
  if (mantissa > (std::uint64_t{1} << 53) || power < -22 || power > 22) {
    return detail::parse_number_general(p, end, value, shape);
  }
  shape.decimals = decimals;
  shape.exponent = has_exponent;
  double v = static_cast<double>(mantissa);
  v = power < 0 ? v / kPow10[static_cast<std::size_t>(-power)]
                : v * kPow10[static_cast<std::size_t>(power)];
  value = negative ? -v : v;
  return q;
}

}  // namespace mathchan::io
