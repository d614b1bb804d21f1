#include "vehicle/segments.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<Segment> valid_segments(std::span<const double> t, const std::vector<bool>& valid,
                                    double max_gap) {
  std::vector<Segment> out;
  const std::size_t n = valid.size();
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !valid[i]) ++i;
    if (i == n) break;
    std::size_t j = i + 1;
    while (j < n && valid[j] && t[j] - t[j - 1] <= max_gap) ++j;
    out.push_back({i, j});
    i = j;
  }
  return out;
}

double resolve_max_gap(double max_gap, const TimeBase& time) {
  if (max_gap > 0.0) return max_gap;
  const double rate = time.median_rate_hz();
  return rate > 0.0 ? 3.0 / rate : std::numeric_limits<double>::infinity();
}

ParamSpec max_gap_param() {
  return {"max_gap", "s", 0.0,
          "a time step longer than this ends a segment (a dropout); 0 = 3 × the median sample "
          "step"};
}

void unwrap(std::vector<double>& angle, Segment segment) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double offset = 0.0;
  for (std::size_t i = segment.begin + 1; i < segment.end; ++i) {
    const double raw_step = angle[i] + offset - angle[i - 1];
    // A whole number of turns, so no rounding accumulates along the segment.
    offset += std::round((wrap_pi(raw_step) - raw_step) / kTwoPi) * kTwoPi;
    angle[i] += offset;
  }
}

void gradient(std::span<const double> t, std::span<const double> f, Segment segment,
              std::vector<double>& out) {
  const std::size_t b = segment.begin;
  const std::size_t e = segment.end;
  if (segment.size() < 2) {
    for (std::size_t i = b; i < e; ++i) out[i] = kNaN;
    return;
  }
  out[b] = (f[b + 1] - f[b]) / (t[b + 1] - t[b]);
  out[e - 1] = (f[e - 1] - f[e - 2]) / (t[e - 1] - t[e - 2]);
  for (std::size_t i = b + 1; i + 1 < e; ++i) {
    const double hs = t[i] - t[i - 1];
    const double hd = t[i + 1] - t[i];
    out[i] = (hs * hs * f[i + 1] + (hd * hd - hs * hs) * f[i] - hd * hd * f[i - 1]) /
             (hs * hd * (hs + hd));
  }
}

void windowed_slope(std::span<const double> t, std::span<const double> f, Segment segment,
                    double window, std::vector<double>& out) {
  const double half = window / 2.0;
  std::size_t lo = segment.begin;
  std::size_t hi = segment.begin;
  for (std::size_t i = segment.begin; i < segment.end; ++i) {
    while (hi < segment.end && t[hi] <= t[i] + half) ++hi;
    while (t[lo] < t[i] - half) ++lo;
    // Sums relative to t[i] and f[i], so long logs lose no precision.
    double st = 0.0, sf = 0.0, stt = 0.0, stf = 0.0;
    for (std::size_t k = lo; k < hi; ++k) {
      const double x = t[k] - t[i];
      const double y = f[k] - f[i];
      st += x;
      sf += y;
      stt += x * x;
      stf += x * y;
    }
    const auto n = static_cast<double>(hi - lo);
    const double denominator = n * stt - st * st;
    out[i] = (hi - lo >= 2 && denominator > 0.0) ? (n * stf - st * sf) / denominator : kNaN;
  }
}

void cumulative_trapezoid(std::span<const double> t, std::span<const double> f, Segment segment,
                          std::vector<double>& out) {
  if (segment.size() == 0) return;
  double sum = 0.0;
  out[segment.begin] = 0.0;
  for (std::size_t i = segment.begin + 1; i < segment.end; ++i) {
    sum += (t[i] - t[i - 1]) * (f[i] + f[i - 1]) / 2.0;
    out[i] = sum;
  }
}

void moving_average(std::span<const double> t, std::vector<double>& f, Segment segment,
                    double window) {
  if (window <= 0.0 || segment.size() < 2) return;
  const double half = window / 2.0;
  std::vector<double> prefix(segment.size() + 1, 0.0);
  for (std::size_t i = segment.begin; i < segment.end; ++i) {
    prefix[i - segment.begin + 1] = prefix[i - segment.begin] + f[i];
  }
  std::size_t lo = segment.begin;
  std::size_t hi = segment.begin;
  std::vector<double> out(segment.size());
  for (std::size_t i = segment.begin; i < segment.end; ++i) {
    while (hi < segment.end && t[hi] <= t[i] + half) ++hi;
    while (t[lo] < t[i] - half) ++lo;
    out[i - segment.begin] =
        (prefix[hi - segment.begin] - prefix[lo - segment.begin]) / static_cast<double>(hi - lo);
  }
  for (std::size_t i = segment.begin; i < segment.end; ++i) f[i] = out[i - segment.begin];
}

double wrap_pi(double angle) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -std::numbers::pi) wrapped += kTwoPi;
  return wrapped;
}

}  // namespace mathchan::vehicle
