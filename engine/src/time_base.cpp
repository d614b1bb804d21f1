#include "mathchan/time_base.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

TimeBase::TimeBase(std::vector<double> seconds, std::optional<double> utc_start)
    : seconds_(std::move(seconds)), utc_start_(utc_start) {}

TimeBasePtr TimeBase::create(std::vector<double> seconds, std::optional<double> utc_start,
                             std::string_view what) {
  for (std::size_t i = 0; i < seconds.size(); ++i) {
    if (!std::isfinite(seconds[i])) {
      throw OperatorError(fmt::format("{}: time at sample {} is not a finite number", what, i));
    }
    if (i > 0 && !(seconds[i] > seconds[i - 1])) {
      throw OperatorError(fmt::format(
          "{}: time must increase strictly, but sample {} ({} s) is not after sample {} ({} s); "
          "remove duplicated rows or split the log at backward jumps",
          what, i, seconds[i], i - 1, seconds[i - 1]));
    }
  }
  return TimeBasePtr(new TimeBase(std::move(seconds), utc_start));
}

TimeBasePtr TimeBase::uniform(std::size_t count, double rate_hz, double start) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw OperatorError(
        fmt::format("sample rate must be a positive number of Hz, got {}", rate_hz));
  }
  std::vector<double> seconds(count);
  for (std::size_t i = 0; i < count; ++i) seconds[i] = start + static_cast<double>(i) / rate_hz;
  return create(std::move(seconds));
}

double TimeBase::duration() const noexcept {
  return seconds_.size() < 2 ? 0.0 : seconds_.back() - seconds_.front();
}

double TimeBase::median_rate_hz() const {
  if (seconds_.size() < 2) return 0.0;
  std::vector<double> steps(seconds_.size() - 1);
  for (std::size_t i = 1; i < seconds_.size(); ++i) steps[i - 1] = seconds_[i] - seconds_[i - 1];
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return 1.0 / *middle;
}

std::size_t TimeBase::lower_index(double t) const noexcept {
  return static_cast<std::size_t>(std::lower_bound(seconds_.begin(), seconds_.end(), t) -
                                  seconds_.begin());
}

}  // namespace mathchan
