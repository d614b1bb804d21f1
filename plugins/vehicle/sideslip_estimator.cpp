#include "vehicle/sideslip_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/segments.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Heading runs (course and gyro usable, no gap) that share one gyro segment and are at most
// `bridge` seconds apart: the gyro carries the yaw angle from one run to the next.
struct Group {
  std::vector<Segment> runs;
  [[nodiscard]] Segment span() const { return {runs.front().begin, runs.back().end}; }
};

std::vector<Group> make_groups(std::span<const double> t, std::span<const double> yaw_rate,
                               const std::vector<bool>& heading_ok, double max_gap, double bridge) {
  const std::size_t n = yaw_rate.size();
  std::vector<bool> gyro_ok(n), both(n);
  for (std::size_t i = 0; i < n; ++i) {
    gyro_ok[i] = std::isfinite(yaw_rate[i]);
    both[i] = gyro_ok[i] && heading_ok[i];
  }
  const std::vector<Segment> gyro = valid_segments(t, gyro_ok, max_gap);
  std::vector<Group> groups;
  std::size_t g = 0;
  std::size_t last_gyro = gyro.size();
  for (const Segment& run : valid_segments(t, both, max_gap)) {
    while (!gyro[g].contains(run.begin)) ++g;
    const bool joins = !groups.empty() && g == last_gyro &&
                       t[run.begin] - t[groups.back().runs.back().end - 1] <= bridge;
    if (joins) {
      groups.back().runs.push_back(run);
    } else {
      groups.push_back({{run}});
    }
    last_gyro = g;
  }
  return groups;
}

// Least-squares course slope and yaw-rate spread over windows of one run, from prefix sums.
class WindowStats {
 public:
  WindowStats(std::span<const double> t, std::span<const double> course,
              std::span<const double> yaw_rate, Segment run)
      : begin_(run.begin), prefix_(run.size() + 1) {
    const double t0 = t[run.begin];
    const double c0 = course[run.begin];
    for (std::size_t i = run.begin; i < run.end; ++i) {
      const double x = t[i] - t0;
      const double y = course[i] - c0;
      const Sums& p = prefix_[i - begin_];
      prefix_[i - begin_ + 1] = {p.x + x,      p.y + y,           p.xx + x * x,
                                 p.xy + x * y, p.r + yaw_rate[i], p.rr + yaw_rate[i] * yaw_rate[i]};
    }
  }

  // Over samples [i, j] inclusive.
  [[nodiscard]] bool straight(std::size_t i, std::size_t j, double rate) const {
    const Sums s = sums(i, j);
    const auto n = static_cast<double>(j - i + 1);
    const double denominator = n * s.xx - s.x * s.x;
    if (denominator <= 0.0) return false;
    const double slope = (n * s.xy - s.x * s.y) / denominator;
    return std::abs(slope) <= rate && yaw_rate_spread(i, j) <= rate;
  }

  // Standard deviation of the yaw rate over [i, j].
  [[nodiscard]] double yaw_rate_spread(std::size_t i, std::size_t j) const {
    const Sums s = sums(i, j);
    const auto n = static_cast<double>(j - i + 1);
    const double mean = s.r / n;
    return std::sqrt(std::max(s.rr / n - mean * mean, 0.0));
  }

  [[nodiscard]] double mean_yaw_rate(std::size_t i, std::size_t j) const {
    return sums(i, j).r / static_cast<double>(j - i + 1);
  }

 private:
  struct Sums {
    double x = 0.0, y = 0.0, xx = 0.0, xy = 0.0, r = 0.0, rr = 0.0;
  };
  [[nodiscard]] Sums sums(std::size_t i, std::size_t j) const {
    const Sums& a = prefix_[j + 1 - begin_];
    const Sums& b = prefix_[i - begin_];
    return {a.x - b.x, a.y - b.y, a.xx - b.xx, a.xy - b.xy, a.r - b.r, a.rr - b.rr};
  }
  std::size_t begin_;
  std::vector<Sums> prefix_;
};

// The first (or, with `from_end`, the last) straight window of at least anchor_duration inside
// [lower, run.end), then grown sample by sample while the yaw rate stays near the window's mean:
// so it stops at the turn-in instead of averaging part of it into the bias.
std::optional<Segment> find_straight(std::span<const double> t, std::span<const double> course,
                                     std::span<const double> yaw_rate, Segment run,
                                     std::size_t lower, const SideslipGpsOptions& options,
                                     bool from_end) {
  lower = std::max(lower, run.begin);
  if (lower >= run.end) return std::nullopt;
  const WindowStats stats(t, course, yaw_rate, run);
  const double duration = options.anchor_duration;
  const double rate = options.straight_rate;
  std::optional<Segment> found;
  if (!from_end) {
    std::size_t j = lower;
    for (std::size_t i = lower; i < run.end; ++i) {
      j = std::max(j, i);
      while (j < run.end && t[j] - t[i] < duration) ++j;
      if (j >= run.end) break;
      if (stats.straight(i, j, rate)) {
        found = Segment{i, j + 1};
        break;
      }
    }
  } else {
    std::size_t i = run.end - 1;
    for (std::size_t j = run.end - 1; j >= lower; --j) {
      i = std::min(i, j);
      while (i > lower && t[j] - t[i] < duration) --i;
      if (t[j] - t[i] < duration) break;
      if (stats.straight(i, j, rate)) {
        found = Segment{i, j + 1};
        break;
      }
      if (j == lower) break;
    }
  }
  if (!found) return std::nullopt;
  // Grow while the yaw rate stays within 4 σ of the window's mean (σ its own noise, at least
  // straight_rate/25 and at most straight_rate).
  const double mean = stats.mean_yaw_rate(found->begin, found->end - 1);
  const double limit =
      std::clamp(4.0 * stats.yaw_rate_spread(found->begin, found->end - 1), rate / 25.0, rate);
  while (found->end < run.end && std::abs(yaw_rate[found->end] - mean) <= limit) ++found->end;
  while (found->begin > lower && std::abs(yaw_rate[found->begin - 1] - mean) <= limit) {
    --found->begin;
  }
  return found;
}

double mean_over(std::span<const double> values, Segment segment) {
  double sum = 0.0;
  for (std::size_t i = segment.begin; i < segment.end; ++i) sum += values[i];
  return sum / static_cast<double>(segment.size());
}

// The samples of a manual window [t_start, t_end] when they lie inside one run of one group.
struct Located {
  std::size_t group;
  Segment window;
};

std::optional<Located> locate(std::span<const double> t, const std::vector<Group>& groups,
                              double t_start, double t_end) {
  const auto first = std::lower_bound(t.begin(), t.end(), t_start);
  const auto last = std::upper_bound(t.begin(), t.end(), t_end);
  if (last - first < 2) return std::nullopt;
  const Segment window{static_cast<std::size_t>(first - t.begin()),
                       static_cast<std::size_t>(last - t.begin())};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const Segment& run : groups[g].runs) {
      if (run.contains(window.begin) && run.contains(window.end - 1)) return Located{g, window};
    }
  }
  return std::nullopt;
}

[[noreturn]] void throw_bad_window(std::string_view op, std::string_view start_name,
                                   std::string_view end_name, double t_start, double t_end) {
  throw OperatorError(fmt::format(
      "operator '{}': window {} s to {} s ('{}', '{}') is not inside one valid segment: it holds "
      "fewer than 2 samples, or the heading is missing, the speed is below 'min_speed' or there "
      "is a time gap in it; choose a window inside one valid stretch of driving",
      op, t_start, t_end, start_name, end_name));
}

void check_window_params(std::string_view op, std::string_view start_name,
                         std::string_view end_name, double t_start, double t_end) {
  if (std::isnan(t_start) != std::isnan(t_end)) {
    throw OperatorError(fmt::format(
        "operator '{}': give both '{}' and '{}' or neither (neither = automatic detection)", op,
        start_name, end_name));
  }
  if (!std::isnan(t_start) && !(t_end > t_start)) {
    throw OperatorError(fmt::format("operator '{}': '{}' ({} s) must be after '{}' ({} s)", op,
                                    end_name, t_end, start_name, t_start));
  }
}

}  // namespace

SideslipGpsResult estimate_sideslip_gps(std::string_view op, std::span<const double> t,
                                        std::vector<double> course,
                                        std::span<const double> yaw_rate,
                                        const std::vector<bool>& heading_ok,
                                        const SideslipGpsOptions& options) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  check_window_params(op, "t_start", "t_end", options.t_start, options.t_end);
  check_window_params(op, "drift_t_start", "drift_t_end", options.drift_t_start,
                      options.drift_t_end);
  const std::size_t n = t.size();
  SideslipGpsResult result;
  result.sideslip.assign(n, kNaN);
  result.yaw_rate.assign(n, kNaN);

  const double bridge = options.method == SideslipMethod::kAngle ? options.bridge : 0.0;
  const std::vector<Group> groups = make_groups(t, yaw_rate, heading_ok, options.max_gap, bridge);

  std::optional<Located> manual;
  if (!std::isnan(options.t_start)) {
    manual = locate(t, groups, options.t_start, options.t_end);
    if (!manual) throw_bad_window(op, "t_start", "t_end", options.t_start, options.t_end);
  }
  std::optional<Located> manual_end;
  if (options.drift_correction && !std::isnan(options.drift_t_start)) {
    manual_end = locate(t, groups, options.drift_t_start, options.drift_t_end);
    if (!manual_end) {
      throw_bad_window(op, "drift_t_start", "drift_t_end", options.drift_t_start,
                       options.drift_t_end);
    }
  }

  if (manual_end && manual && manual_end->group != manual->group) {
    throw OperatorError(fmt::format(
        "operator '{}': the drift window ('drift_t_start', 'drift_t_end') is not in the same "
        "valid segment as the anchor window ('t_start', 't_end')",
        op));
  }

  std::vector<double> corrected(n, kNaN);
  std::vector<double> psi(n, kNaN);
  std::vector<double> beta(n, kNaN);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const Group& group = groups[g];
    const Segment span = group.span();

    // Unwrap each run; put every later run on the branch the gyro predicts across the gap.
    cumulative_trapezoid(t, yaw_rate, span, psi);
    for (std::size_t k = 0; k < group.runs.size(); ++k) {
      const Segment& run = group.runs[k];
      unwrap(course, run);
      if (k == 0) continue;
      const std::size_t prev = group.runs[k - 1].end - 1;
      const double predicted = course[prev] + psi[run.begin] - psi[prev];
      const double shift = std::round((predicted - course[run.begin]) / kTwoPi) * kTwoPi;
      for (std::size_t i = run.begin; i < run.end; ++i) course[i] += shift;
    }

    std::optional<Segment> anchor;
    if (manual) {
      if (manual->group == g) anchor = manual->window;
    } else {
      for (const Segment& run : group.runs) {
        anchor = find_straight(t, course, yaw_rate, run, run.begin, options, false);
        if (anchor) break;
      }
    }
    if (!anchor) {
      ++result.unanchored_segments;
      continue;
    }

    const double bias = options.estimate_bias ? mean_over(yaw_rate, *anchor) : 0.0;
    for (std::size_t i = span.begin; i < span.end; ++i) corrected[i] = yaw_rate[i] - bias;
    cumulative_trapezoid(t, corrected, span, psi);
    if (options.method == SideslipMethod::kAngle) {
      for (const Segment& run : group.runs) {
        for (std::size_t i = run.begin; i < run.end; ++i) beta[i] = course[i] - psi[i];
      }
    } else {
      const Segment& run = group.runs.front();
      std::vector<double> rate(n, kNaN);
      gradient(t, course, run, rate);
      for (std::size_t i = run.begin; i < run.end; ++i) rate[i] -= corrected[i];
      cumulative_trapezoid(t, rate, run, beta);
    }
    const double offset = options.anchor_sideslip - mean_over(beta, *anchor);
    for (const Segment& run : group.runs) {
      for (std::size_t i = run.begin; i < run.end; ++i) beta[i] += offset;
    }

    double drift_rate = kUnset;
    if (options.drift_correction) {
      std::optional<Segment> end_window;
      if (manual_end) {
        if (manual_end->group == g) end_window = manual_end->window;
      } else {
        for (auto run = group.runs.rbegin(); run != group.runs.rend(); ++run) {
          end_window = find_straight(t, course, yaw_rate, *run, anchor->end, options, true);
          if (end_window) break;
        }
      }
      const double t_anchor = mean_over(t, *anchor);
      const double t_end = end_window ? mean_over(t, *end_window) : kNaN;
      if (end_window && t_end - t_anchor >= 3.0 * options.anchor_duration) {
        drift_rate = (mean_over(beta, *end_window) - options.anchor_sideslip) / (t_end - t_anchor);
        for (const Segment& run : group.runs) {
          for (std::size_t i = run.begin; i < run.end; ++i) {
            beta[i] -= drift_rate * (t[i] - t_anchor);
          }
        }
        for (std::size_t i = span.begin; i < span.end; ++i) corrected[i] += drift_rate;
      } else if (manual_end && manual_end->group == g) {
        throw OperatorError(fmt::format(
            "operator '{}': the drift window must end at least {} s (3 × 'anchor_duration') "
            "after the anchor window's middle",
            op, 3.0 * options.anchor_duration));
      }
    }

    for (const Segment& run : group.runs) {
      moving_average(t, beta, run, options.smooth);
      for (std::size_t i = run.begin; i < run.end; ++i) result.sideslip[i] = wrap_pi(beta[i]);
    }
    for (std::size_t i = span.begin; i < span.end; ++i) result.yaw_rate[i] = corrected[i];
    if (result.anchored_segments++ == 0) {
      result.gyro_bias = bias;
      result.anchor_start = t[anchor->begin];
      result.anchor_end = t[anchor->end - 1];
      result.drift_rate = drift_rate;
    }
  }
  if (result.anchored_segments == 0) {
    throw OperatorError(fmt::format(
        "operator '{}': found no straight-running window of at least {} s (course slope and "
        "yaw-rate spread within {} deg/s) in any valid segment of {} samples; give the anchor "
        "window with 't_start' and 't_end', or relax 'straight_rate' or 'anchor_duration'",
        op, options.anchor_duration, options.straight_rate * kRadToDeg, n));
  }
  return result;
}

}  // namespace mathchan::vehicle
