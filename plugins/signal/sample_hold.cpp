#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

double max_hold(std::string_view op, const Parameters& params) {
  const double value = params.number("max_hold");
  if (std::isnan(value) || value < 0.0) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'max_hold' must be 0 (no limit) or a positive number of "
        "seconds, got {}",
        op, value));
  }
  return value == 0.0 ? std::numeric_limits<double>::infinity() : value;
}

}  // namespace

Operator previous_operator() {
  OperatorInfo info;
  info.name = "previous";
  info.group = "signal";
  info.summary = "Take the value a given number of samples earlier";
  info.details =
      "y_i = x_{i−count} when that sample lies in the same segment (finite samples without a "
      "time gap), NaN otherwise: the first `count` samples of every segment are NaN. For "
      "edge detection in expressions (x − previous(x)) and state machines.";
  info.inputs = {{"x", "", "channel", false}};
  info.params = {{"count", "samples", 1.0, "how many samples back"}, max_gap_param(5.0)};
  info.output_unit = "=input";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const auto count = static_cast<std::size_t>(
                integer_param("previous", args.params, "count", 1, 1000000000));
            std::vector<double> y = nan_values(x.size());
            for (const Segment& s : channel_segments(x, args.params, 5.0)) {
              for (std::size_t i = s.begin + count; i < s.end; ++i) y[i] = x[i - count];
            }
            return OperatorResult{
                {output_channel(x, "previous(" + x.name() + ")", x.unit(), std::move(y), true)},
                {}};
          }};
}

Operator hold_operator() {
  OperatorInfo info;
  info.name = "hold";
  info.group = "signal";
  info.summary = "Hold the last valid or last sampled value of a channel";
  info.details =
      "Without `condition`: NaN samples take the last finite value before them (forward fill). "
      "With `condition` (sample and hold): where the condition is true (finite and not 0) the "
      "output follows x, elsewhere it keeps the value taken at the last true sample; NaN before "
      "the first one. A value is held at most `max_hold` seconds (0 = no limit), after which the "
      "output is NaN.";
  info.inputs = {{"x", "", "channel to hold", false},
                 {"condition", "", "where true, take a new value from x", true}};
  info.params = {{"max_hold", "s", 0.0, "longest time a value is held; 0 = no limit"}};
  info.output_unit = "=input";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const ChannelPtr& condition = args.inputs.at(1);
            if (condition) require_aligned("hold", "condition", x, *condition);
            const double limit = max_hold("hold", args.params);
            const auto t = x.time_base()->seconds();
            std::vector<double> y = nan_values(x.size());
            double held = std::nan("");
            double held_at = 0.0;
            for (std::size_t i = 0; i < x.size(); ++i) {
              const bool take = condition ? is_true((*condition)[i]) : true;
              if (take && std::isfinite(x[i])) {
                held = x[i];
                held_at = t[i];
                y[i] = x[i];
              } else if (take && condition) {
                held = std::nan("");
              } else if (std::isfinite(held) && t[i] - held_at <= limit) {
                y[i] = held;
              }
            }
            return OperatorResult{
                {output_channel(x, "hold(" + x.name() + ")", x.unit(), std::move(y), true)}, {}};
          }};
}

Operator latch_operator() {
  OperatorInfo info;
  info.name = "latch";
  info.group = "signal";
  info.summary = "Switch a flag on when one condition is true and off when another is";
  info.details =
      "A set/reset latch: the output (1 or 0) becomes 1 at the first sample where `set` is true "
      "(finite and not 0) and stays 1 until a sample where `reset` is true; `reset` wins when "
      "both are. NaN counts as false. E.g. 'brake applied since the trigger'.";
  info.inputs = {{"set", "", "condition that switches the flag on", false},
                 {"reset", "", "condition that switches the flag off", true}};
  info.params = {{"initial", "", 0.0, "state before the first sample (0 or 1)"}};
  info.output_unit = "";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& set = *args.inputs.at(0);
            const ChannelPtr& reset = args.inputs.at(1);
            if (reset) require_aligned("latch", "reset", set, *reset);
            bool state = flag_param("latch", args.params, "initial");
            std::vector<double> y(set.size());
            for (std::size_t i = 0; i < set.size(); ++i) {
              if (reset && is_true((*reset)[i])) {
                state = false;
              } else if (is_true(set[i])) {
                state = true;
              }
              y[i] = state ? 1.0 : 0.0;
            }
            return OperatorResult{
                {output_channel(set, "latch(" + set.name() + ")", "", std::move(y), false)}, {}};
          }};
}

}  // namespace mathchan::signal
