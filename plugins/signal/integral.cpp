#include <cmath>
#include <vector>

#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

void cumulative_trapezoid(std::span<const double> t, std::span<const double> y, double start,
                          std::span<double> out) {
  double sum = start;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (i > 0) sum += (t[i] - t[i - 1]) * (y[i] + y[i - 1]) / 2.0;
    out[i] = sum;
  }
}

Operator integral_operator() {
  OperatorInfo info;
  info.name = "integral";
  info.group = "signal";
  info.summary = "Integrate a channel over time (cumulative trapezoid)";
  info.details =
      "I_0 = start, I_k = I_{k−1} + (t_k − t_{k−1})(x_k + x_{k−1})/2 "
      "(scipy.integrate.cumulative_trapezoid with initial=0, plus `start`). Never integrates "
      "across a NaN run or a time gap: samples there are NaN, and the next segment carries on "
      "from the last value (`after_gap=continue`) or starts again at `start` "
      "(`after_gap=restart`). Where the optional `reset` channel is true (finite and not 0) the "
      "integral is set back to `start`.";
  info.inputs = {{"x", "", "channel to integrate", false},
                 {"reset", "", "condition; where true the integral restarts at 'start'", true}};
  info.params = {{"start", "", 0.0, "value at the first sample, in the output unit"},
                 {"after_gap", "", std::string("continue"),
                  "'continue' from the last value or 'restart' at 'start' after a gap"},
                 max_gap_param(5.0)};
  info.output_unit = "unit of x times second";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const ChannelPtr& reset = args.inputs.at(1);
            if (reset) require_aligned("integral", "reset", x, *reset);
            const double start = args.params.number("start");
            const bool restart = choice_param("integral", args.params, "after_gap",
                                              {"continue", "restart"}) == "restart";
            const auto t = x.time_base()->seconds();
            const auto v = x.values();
            std::vector<double> y = nan_values(x.size());
            double sum = start;
            for (const Segment& s : channel_segments(x, args.params, 5.0)) {
              if (restart) sum = start;
              for (std::size_t i = s.begin; i < s.end; ++i) {
                if (i > s.begin) sum += (t[i] - t[i - 1]) * (v[i] + v[i - 1]) / 2.0;
                if (reset && is_true((*reset)[i])) sum = start;
                y[i] = sum;
              }
            }
            return OperatorResult{{output_channel(x, "integral(" + x.name() + ")",
                                                  times_second(x.unit()), std::move(y), false)},
                                  {}};
          }};
}

}  // namespace mathchan::signal
