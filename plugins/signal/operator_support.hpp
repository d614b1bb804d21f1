#pragma once

#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/registry.hpp"
#include "signal/signal_kernels.hpp"

// Small pieces every signal operator shares: common parameters, checks with the project's error
// messages, and building the output channel.
namespace mathchan::signal {

/// The `max_gap` parameter: a time step longer than this ends a segment. `auto_factor` times the
/// median step when left at 0.
[[nodiscard]] ParamSpec max_gap_param(double auto_factor);

/// The segments of `x` (finite samples, split at time steps longer than the `max_gap`
/// parameter resolved with `auto_factor`).
[[nodiscard]] std::vector<Segment> channel_segments(const Channel& x, const Parameters& params,
                                                    double auto_factor);

/// The integer parameter `name`, checked to lie in [low, high]; throws OperatorError naming the
/// operator, the parameter and the range otherwise.
[[nodiscard]] int integer_param(std::string_view op, const Parameters& params,
                                std::string_view name, int low, int high);

/// A boolean parameter (0 or 1); throws OperatorError for any other number.
[[nodiscard]] bool flag_param(std::string_view op, const Parameters& params, std::string_view name);

/// A text parameter that must be one of `choices`; throws OperatorError listing them.
[[nodiscard]] const std::string& choice_param(std::string_view op, const Parameters& params,
                                              std::string_view name,
                                              std::initializer_list<std::string_view> choices);

/// Throws OperatorError unless `other` shares the time base of `x`.
void require_aligned(std::string_view op, std::string_view input, const Channel& x,
                     const Channel& other);

/// A new channel on x's time base, keeping x's sign convention when `same_quantity`.
[[nodiscard]] ChannelPtr output_channel(const Channel& x, std::string name, std::string unit,
                                        std::vector<double> values, bool same_quantity);

/// Savitzky–Golay over each segment with the `window` and `polyorder` parameters (checked);
/// even segments use the scipy convolution, uneven ones the fit in time; a segment shorter than
/// the window stays NaN.
[[nodiscard]] std::vector<double> savgol_segments(std::string_view op, const Channel& x,
                                                  const std::vector<Segment>& segments,
                                                  const Parameters& params, int deriv);

/// "m/s" -> "m/s^2", "m" -> "m/s", "" -> "1/s".
[[nodiscard]] std::string per_second(const std::string& unit);
/// "m/s" -> "m", "deg/s" -> "deg", "" -> "s", "g" -> "g*s".
[[nodiscard]] std::string times_second(const std::string& unit);

/// A condition sample is true when it is finite and not 0.
[[nodiscard]] inline bool is_true(double value) noexcept {
  return std::isfinite(value) && value != 0.0;
}

[[nodiscard]] inline std::vector<double> nan_values(std::size_t n) {
  return std::vector<double>(n, std::nan(""));
}

}  // namespace mathchan::signal
