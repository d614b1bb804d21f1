#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "io/number_parser.hpp"

namespace mathchan::io {

/// How the numbers of one column are written.
enum class ValueStyle {
  kShortest,  ///< fmt "{}": the shortest text that reads back to the same double
  kFixed,     ///< fmt "{:.{d}f}"
  kExponent,  ///< fmt "{:+.{d}E}"
  kTime,      ///< fmt "{:0{7 + d}.{d}f}" (HHMMSS.SS, zero padded)
};

struct ValueFormat {
  ValueStyle style = ValueStyle::kShortest;
  int decimals = 0;
};

namespace detail {

inline constexpr std::array<std::uint64_t, 20> kPow10Int = [] {
  std::array<std::uint64_t, 20> p{};
  std::uint64_t v = 1;
  for (auto& x : p) {
    x = v;
    v *= 10;
  }
  return p;
}();

// Writes the last `count` digits of `value` backwards ending at `end` (leading zeros as
// needed); `value` keeps the digits above them. Returns the first character written.
inline char* digits_backwards(char* end, std::uint64_t& value, int count) noexcept {
  char* p = end;
  for (int i = 0; i < count; ++i) {
    *--p = static_cast<char>('0' + value % 10);
    value /= 10;
  }
  return p;
}

// Every digit of `value` (at least `min_digits`) backwards ending at `end`.
inline char* all_digits_backwards(char* end, std::uint64_t value, int min_digits) noexcept {
  char* p = end;
  do {
    *--p = static_cast<char>('0' + value % 10);
    value /= 10;
    --min_digits;
  } while (value != 0);
  while (min_digits-- > 0) *--p = '0';
  return p;
}

// x·10^p rounded to an integer when that is certainly the correctly rounded decimal: the
// product or quotient (one rounding) is below 2^40, so it is within 2^-13 of the exact value,
// and it is not within 10^-3 of a tie. False otherwise (the caller falls back to fmt).
inline bool scaled_integer(double scaled, std::uint64_t& digits) noexcept {
  if (!(scaled < 1099511627776.0)) return false;  // 2^40 (false for NaN too)
  const auto r = static_cast<std::uint64_t>(scaled + 0.5);
  const double off = scaled - static_cast<double>(r);
  if (off > 0.499 || off < -0.499) return false;
  digits = r;
  return true;
}

// "{:.{d}f}", zero padded to `width` after the sign when width > 0.
inline bool append_fixed_fast(std::string& out, double value, int d, int width) {
  if (d < 0 || d > 17 || width > 40) return false;
  std::uint64_t digits = 0;
  if (!scaled_integer(std::abs(value) * kPow10[static_cast<std::size_t>(d)], digits)) {
    return false;
  }
  const bool negative = std::signbit(value);
  const int body = std::max(width - (negative ? 1 : 0), 0);
  const int min_int = std::max(1, body - d - (d > 0 ? 1 : 0));
  char buffer[64];
  char* const end = buffer + sizeof buffer;
  char* p = end;
  if (d > 0) {
    p = digits_backwards(p, digits, d);
    *--p = '.';
  }
  p = all_digits_backwards(p, digits, min_int);
  if (negative) *--p = '-';
  out.append(p, end);
  return true;
}

// "{:+.{d}E}".
inline bool append_exponent_fast(std::string& out, double value, int d) {
  if (d < 0 || d > 11) return false;
  const double a = std::abs(value);
  std::uint64_t digits = 0;
  int e = 0;
  if (a != 0.0) {
    if (!(a >= 1e-280 && a <= 1e280)) return false;  // also NaN and infinity
    // floor(log2(a)) from the exponent bits, then floor(log10(a)) or one less
    const int binary = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7FF) - 1023;
    e = (binary * 1233) >> 12;
    bool found = false;
    for (int attempt = 0; attempt < 3 && !found; ++attempt) {
      const int p = d - e;
      if (p > 22 || p < -22) return false;
      const double scaled = p >= 0 ? a * kPow10[static_cast<std::size_t>(p)]
                                   : a / kPow10[static_cast<std::size_t>(-p)];
      if (!scaled_integer(scaled, digits)) return false;
      if (digits >= kPow10Int[static_cast<std::size_t>(d + 1)]) {
        ++e;
      } else if (digits < kPow10Int[static_cast<std::size_t>(d)]) {
        --e;
      } else {
        found = true;
      }
    }
    if (!found) return false;
  }
  char buffer[48];
  char* const end = buffer + sizeof buffer;
  char* p = all_digits_backwards(end, static_cast<std::uint64_t>(e < 0 ? -e : e), 2);
  *--p = e < 0 ? '-' : '+';
  *--p = 'E';
  if (d > 0) {
    p = digits_backwards(p, digits, d);
    *--p = '.';
  }
  *--p = static_cast<char>('0' + digits);
  *--p = std::signbit(value) ? '-' : '+';
  out.append(p, end);
  return true;
}

}  // namespace detail

/// Appends `value` as `format` says, byte for byte what fmt writes for that format string
/// (digit loops for the common cases, fmt itself for the rest).
inline void append_value(std::string& out, const ValueFormat& format, double value) {
  auto to = std::back_inserter(out);
  switch (format.style) {
    case ValueStyle::kShortest:
      fmt::format_to(to, FMT_COMPILE("{}"), value);
      return;
    case ValueStyle::kFixed:
      if (!detail::append_fixed_fast(out, value, format.decimals, 0)) {
        fmt::format_to(to, "{:.{}f}", value, format.decimals);
      }
      return;
    case ValueStyle::kExponent:
      if (!detail::append_exponent_fast(out, value, format.decimals)) {
        fmt::format_to(to, "{:+.{}E}", value, format.decimals);
      }
      return;
    case ValueStyle::kTime:
      if (!detail::append_fixed_fast(out, value, format.decimals, 7 + format.decimals)) {
        fmt::format_to(to, "{:0{}.{}f}", value, 7 + format.decimals, format.decimals);
      }
      return;
  }
}

}  // namespace mathchan::io
