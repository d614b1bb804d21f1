#include <cmath>
#include <limits>
#include <vector>

#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

void gradient(std::span<const double> t, std::span<const double> x, std::span<double> out) {
  const std::size_t n = x.size();
  if (n == 0) return;
  if (n == 1) {
    out[0] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  out[0] = (x[1] - x[0]) / (t[1] - t[0]);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double hs = t[i] - t[i - 1];
    const double hd = t[i + 1] - t[i];
    out[i] = (hs * hs * x[i + 1] + (hd * hd - hs * hs) * x[i] - hd * hd * x[i - 1]) /
             (hs * hd * (hs + hd));
  }
  out[n - 1] = (x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2]);
}

Operator derivative_operator() {
  OperatorInfo info;
  info.name = "derivative";
  info.group = "signal";
  info.summary = "Differentiate a channel over time (numpy.gradient, or Savitzky–Golay)";
  info.details =
      "`method=gradient`: f'_i = [h_s² f_{i+1} + (h_d² − h_s²) f_i − h_d² f_{i−1}] / "
      "[h_s h_d (h_s + h_d)] on the channel's own (possibly uneven) times, one-sided first order "
      "at the ends of each segment (numpy.gradient, edge_order=1). `method=savgol`: the slope of "
      "the least-squares polynomial of `polyorder` over `window` samples (scipy savgol_filter "
      "with deriv=1, mode 'interp'; on uneven times the polynomial is fitted in time). Each "
      "segment (finite samples without a time gap) is differentiated on its own: nothing leaks "
      "across NaN or a dropout. A one-sample segment, or a segment shorter than the Savitzky–Golay "
      "window, gives NaN. Keeps the time base and length.";
  info.inputs = {{"x", "", "channel to differentiate", false}};
  info.params = {
      {"method", "", std::string("gradient"), "'gradient' (numpy.gradient) or 'savgol'"},
      {"window", "samples", 11.0, "Savitzky–Golay window length, odd (method 'savgol')"},
      {"polyorder", "", 3.0, "Savitzky–Golay polynomial order, below window (method 'savgol')"},
      max_gap_param(5.0)};
  info.output_unit = "unit of x per second";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const auto& method =
                choice_param("derivative", args.params, "method", {"gradient", "savgol"});
            const auto segments = channel_segments(x, args.params, 5.0);
            std::vector<double> y;
            if (method == "savgol") {
              y = savgol_segments("derivative", x, segments, args.params, 1);
            } else {
              y = nan_values(x.size());
              const auto t = x.time_base()->seconds();
              for (const Segment& s : segments) {
                gradient(t.subspan(s.begin, s.size()), x.values().subspan(s.begin, s.size()),
                         std::span<double>(y).subspan(s.begin, s.size()));
              }
            }
            return OperatorResult{{output_channel(x, "derivative(" + x.name() + ")",
                                                  per_second(x.unit()), std::move(y), true)},
                                  {}};
          }};
}

}  // namespace mathchan::signal
