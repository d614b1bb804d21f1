#include "vehicle/segments.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "signal/signal_kernels.hpp"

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
  const std::vector<double> raw(angle.begin() + static_cast<std::ptrdiff_t>(segment.begin),
                                angle.begin() + static_cast<std::ptrdiff_t>(segment.end));
  signal::unwrap(raw, 2.0 * std::numbers::pi,
                 std::span<double>(angle).subspan(segment.begin, segment.size()));
}

void gradient(std::span<const double> t, std::span<const double> f, Segment segment,
              std::vector<double>& out) {
  signal::gradient(t.subspan(segment.begin, segment.size()),
                   f.subspan(segment.begin, segment.size()),
                   std::span<double>(out).subspan(segment.begin, segment.size()));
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
  signal::cumulative_trapezoid(t.subspan(segment.begin, segment.size()),
                               f.subspan(segment.begin, segment.size()), 0.0,
                               std::span<double>(out).subspan(segment.begin, segment.size()));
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
