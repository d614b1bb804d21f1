#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

Operator moving_average_operator() {
  OperatorInfo info;
  info.name = "moving_average";
  info.group = "signal";
  info.summary = "Smooth a channel with a centred moving average";
  info.details =
      "y_i = mean of x over the `window` samples centred on i. Near the ends of each segment "
      "(finite samples without a time gap) the window shrinks to the samples that exist, like "
      "pandas rolling(window, center=True, min_periods=1); it never reaches across NaN or a "
      "dropout.";
  info.inputs = {{"x", "", "channel to smooth", false}};
  info.params = {{"window", "samples", 5.0, "window length, odd"}, max_gap_param(5.0)};
  info.output_unit = "=input";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const int window = integer_param("moving_average", args.params, "window", 1, 1000001);
            if (window % 2 == 0) {
              throw OperatorError(fmt::format(
                  "operator 'moving_average': parameter 'window' must be odd (samples centred on "
                  "each output), got {}",
                  window));
            }
            const auto half = static_cast<std::size_t>(window / 2);
            const auto v = x.values();
            std::vector<double> y = nan_values(x.size());
            std::vector<long double> prefix;
            for (const Segment& s : channel_segments(x, args.params, 5.0)) {
              // Prefix sums relative to the first value, in extended precision.
              const double base = v[s.begin];
              prefix.assign(s.size() + 1, 0.0L);
              for (std::size_t k = 0; k < s.size(); ++k) {
                prefix[k + 1] = prefix[k] + static_cast<long double>(v[s.begin + k] - base);
              }
              for (std::size_t k = 0; k < s.size(); ++k) {
                const std::size_t lo = k > half ? k - half : 0;
                const std::size_t hi = std::min(s.size(), k + half + 1);
                y[s.begin + k] = base + static_cast<double>((prefix[hi] - prefix[lo]) /
                                                            static_cast<long double>(hi - lo));
              }
            }
            return OperatorResult{{output_channel(x, "moving_average(" + x.name() + ")", x.unit(),
                                                  std::move(y), true)},
                                  {}};
          }};
}

}  // namespace mathchan::signal
