#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

// numpy.unwrap's correction of one step.
double numpy_correction(double step, double period) {
  const double half = 0.5 * period;
  const double shifted = step + half;
  double folded = shifted - period * std::floor(shifted / period) - half;
  if (folded == -half && step > 0.0) folded = half;
  return std::abs(step) < half ? 0.0 : folded - step;
}

bool clockwise(SignConvention c) {
  return c == SignConvention::kCompass || c == SignConvention::kClockwisePositive;
}

// -1 when the rate channel turns the other way round from the angle.
double rate_sign(const std::string& mode, const Channel& angle, const Channel& rate) {
  if (mode == "same") return 1.0;
  if (mode == "opposite") return -1.0;
  const SignConvention a = angle.convention();
  const SignConvention r = rate.convention();
  if (a == SignConvention::kNone || r == SignConvention::kNone) return 1.0;
  if (a == SignConvention::kRightPositive || r == SignConvention::kRightPositive) return 1.0;
  return clockwise(a) == clockwise(r) ? 1.0 : -1.0;
}

}  // namespace

void unwrap(std::span<const double> x, double period, std::span<double> out) {
  double offset = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i > 0) offset += numpy_correction(x[i] - x[i - 1], period);
    out[i] = x[i] + offset;
  }
}

Operator unwrap_operator() {
  OperatorInfo info;
  info.name = "unwrap";
  info.group = "signal";
  info.summary = "Unwrap an angle so that it runs on continuously past 360°";
  info.details =
      "numpy.unwrap(x, period): a step larger than half a period between neighbouring samples is "
      "folded back by whole periods; an exactly-half-period step is kept as it is (numpy's rule). "
      "With a `rate` channel (e.g. the yaw rate for a heading) each step instead takes the branch "
      "nearest to the angle the rate predicts (trapezoid of the rate over the step), which "
      "settles the exactly-half-period case, and a dropout of the angle is bridged when the rate "
      "is valid all through it. Without a rate each segment (finite samples without a time gap) "
      "starts again at its raw value: nothing is unwrapped across a dropout. `rate_sign=auto` "
      "reads the channels' sign conventions (a compass heading with an ISO anticlockwise rate "
      "turns the rate round).";
  info.inputs = {{"x", "deg", "angle to unwrap", false},
                 {"rate", "deg/s", "rate of change of the angle, on the same time base", true}};
  info.params = {{"period", "deg", 360.0, "period of the angle"},
                 {"rate_sign", "", std::string("auto"),
                  "'auto' (from the sign conventions), 'same' or 'opposite'"},
                 max_gap_param(5.0)};
  info.output_unit = "deg";
  return {
      std::move(info), [](const OperatorArgs& args) {
        const Channel& x = *args.inputs.at(0);
        const ChannelPtr& rate = args.inputs.at(1);
        const double period = args.params.number("period");
        if (!(period > 0.0) || !std::isfinite(period)) {
          throw OperatorError(fmt::format(
              "operator 'unwrap': parameter 'period' must be a positive angle, got {}", period));
        }
        const auto& sign_mode =
            choice_param("unwrap", args.params, "rate_sign", {"auto", "same", "opposite"});
        const auto segments = channel_segments(x, args.params, 5.0);
        const auto t = x.time_base()->seconds();
        const auto v = x.values();
        std::vector<double> y = nan_values(x.size());
        if (!rate) {
          for (const Segment& s : segments) {
            unwrap(v.subspan(s.begin, s.size()), period,
                   std::span<double>(y).subspan(s.begin, s.size()));
          }
        } else {
          require_aligned("unwrap", "rate", x, *rate);
          const double sign = rate_sign(sign_mode, x, *rate);
          const auto r = rate->values();
          // Angle the rate adds from sample i to sample j (NaN if it is invalid anywhere).
          const auto turned = [&](std::size_t i, std::size_t j) {
            double sum = 0.0;
            for (std::size_t k = i + 1; k <= j; ++k)
              sum += 0.5 * (t[k] - t[k - 1]) * (r[k] + r[k - 1]);
            return sign * sum;
          };
          const auto nearest_branch = [&](double previous, double raw, double expected) {
            return raw + period * std::round((previous + expected - raw) / period);
          };
          std::size_t last = 0;
          bool have_last = false;
          for (const Segment& s : segments) {
            const double bridge = have_last ? turned(last, s.begin) : std::nan("");
            y[s.begin] =
                std::isfinite(bridge) ? nearest_branch(y[last], v[s.begin], bridge) : v[s.begin];
            for (std::size_t i = s.begin + 1; i < s.end; ++i) {
              const double expected = turned(i - 1, i);
              y[i] = std::isfinite(expected)
                         ? nearest_branch(y[i - 1], v[i], expected)
                         : y[i - 1] + (v[i] - v[i - 1]) + numpy_correction(v[i] - v[i - 1], period);
            }
            last = s.end - 1;
            have_last = true;
          }
        }
        return OperatorResult{
            {output_channel(x, "unwrap(" + x.name() + ")", "deg", std::move(y), true)}, {}};
      }};
}

}  // namespace mathchan::signal
