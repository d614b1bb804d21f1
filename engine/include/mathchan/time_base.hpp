#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mathchan/export.hpp"

namespace mathchan {

class TimeBase;
using TimeBasePtr = std::shared_ptr<const TimeBase>;

/// A strictly increasing sequence of finite sample times in seconds, shared by every channel
/// sampled at those instants. Immutable; two channels are aligned exactly when they share the
/// same TimeBase object (pointer equality).
class MATHCHAN_API TimeBase {
 public:
  /// Checks that every time is finite and strictly greater than the one before.
  /// Throws OperatorError naming `what` and the first offending index otherwise.
  [[nodiscard]] static TimeBasePtr create(std::vector<double> seconds,
                                          std::optional<double> utc_start = std::nullopt,
                                          std::string_view what = "time base");

  /// Evenly spaced times t_i = start + i / rate_hz, i = 0..count-1.
  [[nodiscard]] static TimeBasePtr uniform(std::size_t count, double rate_hz, double start = 0.0);

  [[nodiscard]] std::size_t size() const noexcept { return seconds_.size(); }
  [[nodiscard]] bool empty() const noexcept { return seconds_.empty(); }
  [[nodiscard]] double operator[](std::size_t i) const noexcept { return seconds_[i]; }
  [[nodiscard]] std::span<const double> seconds() const noexcept { return seconds_; }
  [[nodiscard]] double front() const { return seconds_.front(); }
  [[nodiscard]] double back() const { return seconds_.back(); }
  /// Seconds from the first to the last sample; 0 for fewer than two samples.
  [[nodiscard]] double duration() const noexcept;
  /// Median sample rate in Hz; 0 for fewer than two samples.
  [[nodiscard]] double median_rate_hz() const;
  /// UTC seconds of day of t = 0, when the source knew it.
  [[nodiscard]] std::optional<double> utc_start() const noexcept { return utc_start_; }

  /// Index of the first sample with time >= t (size() when none).
  [[nodiscard]] std::size_t lower_index(double t) const noexcept;

 private:
  TimeBase(std::vector<double> seconds, std::optional<double> utc_start);
  std::vector<double> seconds_;
  std::optional<double> utc_start_;
};

}  // namespace mathchan
