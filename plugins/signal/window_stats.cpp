#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

Operator window_stats_operator() {
  OperatorInfo info;
  info.name = "window_stats";
  info.group = "signal";
  info.summary = "Measure a channel over a time window (the VBOX Measure table)";
  info.details =
      "Over the finite samples with start <= t <= end (and, when given, where `mask` is true) "
      "returns the values: `start` and `end` (first and last sample), `difference` (end − "
      "start), `max`, `min`, `average` (sample mean), `std` (population standard deviation, "
      "numpy's default), `count` (samples), `duration` (time from the first to the last sample), "
      "`start_time` and `end_time`. With no sample in the window every value is NaN and "
      "`count` is 0. Returns no channel.";
  info.inputs = {{"x", "", "channel to measure", false},
                 {"mask", "", "only samples where this is true count", true}};
  info.params = {{"start", "s", -std::numeric_limits<double>::infinity(), "window start time"},
                 {"end", "s", std::numeric_limits<double>::infinity(), "window end time"}};
  info.output_unit = "values in the unit of x (count: none, times: s)";
  return {
      std::move(info), [](const OperatorArgs& args) {
        const Channel& x = *args.inputs.at(0);
        const ChannelPtr& mask = args.inputs.at(1);
        if (mask) require_aligned("window_stats", "mask", x, *mask);
        const double from = args.params.number("start");
        const double to = args.params.number("end");
        if (std::isnan(from) || std::isnan(to) || from > to) {
          throw OperatorError(fmt::format(
              "operator 'window_stats': the window start ({} s) must not be after its end "
              "({} s)",
              from, to));
        }
        const auto t = x.time_base()->seconds();
        std::vector<std::size_t> used;
        for (std::size_t i = x.time_base()->lower_index(from); i < x.size() && t[i] <= to; ++i) {
          if (std::isfinite(x[i]) && (!mask || is_true((*mask)[i]))) used.push_back(i);
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        OperatorResult result;
        const std::string& unit = x.unit();
        const auto put = [&](const char* name, double value, const std::string& u) {
          result.values[name] = {value, u};
        };
        put("count", static_cast<double>(used.size()), "");
        if (used.empty()) {
          for (const char* name : {"start", "end", "difference", "max", "min", "average", "std"})
            put(name, nan, unit);
          for (const char* name : {"duration", "start_time", "end_time"}) put(name, nan, "s");
          return result;
        }
        double sum = 0.0;
        double high = -std::numeric_limits<double>::infinity();
        double low = std::numeric_limits<double>::infinity();
        for (std::size_t i : used) {
          sum += x[i];
          high = std::max(high, x[i]);
          low = std::min(low, x[i]);
        }
        const double mean = sum / static_cast<double>(used.size());
        double squares = 0.0;
        for (std::size_t i : used) squares += (x[i] - mean) * (x[i] - mean);
        put("start", x[used.front()], unit);
        put("end", x[used.back()], unit);
        put("difference", x[used.back()] - x[used.front()], unit);
        put("max", high, unit);
        put("min", low, unit);
        put("average", mean, unit);
        put("std", std::sqrt(squares / static_cast<double>(used.size())), unit);
        put("duration", t[used.back()] - t[used.front()], "s");
        put("start_time", t[used.front()], "s");
        put("end_time", t[used.back()], "s");
        return result;
      }};
}

}  // namespace mathchan::signal
