#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "mathchan/registry.hpp"
#include "mathchan/time_base.hpp"

// Segment-aware numerics: nothing here reaches across an invalid sample or a time gap. The
// kernels themselves (unwrap, gradient, trapezoid) are the signal group's, on the segment.
namespace mathchan::vehicle {

/// A half-open run of sample indices [begin, end).
struct Segment {
  std::size_t begin = 0;
  std::size_t end = 0;
  [[nodiscard]] std::size_t size() const noexcept { return end - begin; }
  [[nodiscard]] bool contains(std::size_t i) const noexcept { return i >= begin && i < end; }
};

/// The maximal runs where `valid[i]` holds and no step t[i] − t[i−1] exceeds `max_gap` seconds.
[[nodiscard]] std::vector<Segment> valid_segments(std::span<const double> t,
                                                  const std::vector<bool>& valid, double max_gap);

/// `max_gap` as the user gave it (> 0), or 3 × the median sample step when it is 0.
[[nodiscard]] double resolve_max_gap(double max_gap, const TimeBase& time);

/// The `max_gap` parameter shared by the segment-aware operators.
[[nodiscard]] ParamSpec max_gap_param();

/// numpy.unwrap of `angle` (radians, period 2π) on the segment, in place.
void unwrap(std::vector<double>& angle, Segment segment);

/// numpy.gradient (second order inside, first order at the ends) of f over t on the segment,
/// written into out; a segment of one sample gets NaN.
void gradient(std::span<const double> t, std::span<const double> f, Segment segment,
              std::vector<double>& out);

/// Least-squares slope of f over t in a centred window of `window` seconds (shortened at the
/// segment's ends), written into out; needs at least 2 samples, NaN otherwise.
void windowed_slope(std::span<const double> t, std::span<const double> f, Segment segment,
                    double window, std::vector<double>& out);

/// Cumulative trapezoid of f over t on the segment, 0 at segment.begin, written into out.
void cumulative_trapezoid(std::span<const double> t, std::span<const double> f, Segment segment,
                          std::vector<double>& out);

/// Centred moving average over `window` seconds (shortened at the segment's ends), in place.
void moving_average(std::span<const double> t, std::vector<double>& f, Segment segment,
                    double window);

/// The angle folded into (−π, π].
[[nodiscard]] double wrap_pi(double angle) noexcept;

}  // namespace mathchan::vehicle
