#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

double non_negative(std::string_view op, const Parameters& params, std::string_view name) {
  const double value = params.number(name);
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter '{}' must be a number of 0 or more, got {}", op, name, value));
  }
  return value;
}

ChannelPtr mask_channel(const Channel& like, const std::string& name, std::vector<double> mask) {
  return output_channel(like, name + "(" + like.name() + ")", "", std::move(mask), false);
}

}  // namespace

Operator gps_valid_operator() {
  OperatorInfo info;
  info.name = "gps_valid";
  info.group = "signal";
  info.summary = "Mark the samples with a usable GPS fix (1) and the rest (0)";
  info.details =
      "1 where the satellite count is at least `min_sats` and, when a `fix` channel (VBOX "
      "'solution type': 0 none, 1 standalone, 2 code differential, 3 RTK float, 4 RTK fixed) "
      "is given, the fix is at least `min_fix`; 0 elsewhere and where an input is NaN. VBOX adds "
      "flags to the count (+64 brake trigger, +128 DGPS, +32 on some VBOX 3i): with "
      "`strip_flags=1` only the low five bits are counted.";
  info.inputs = {{"sats", "", "satellite count (VBOX 'sats')", false},
                 {"fix", "", "fix quality / solution type", true}};
  info.params = {{"min_sats", "", 4.0, "fewest satellites for a valid fix"},
                 {"min_fix", "", 1.0, "lowest fix quality accepted"},
                 {"strip_flags", "", 1.0, "1 = count only the low five bits (VBOX flags)"}};
  info.output_unit = "";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& sats = *args.inputs.at(0);
            const ChannelPtr& fix = args.inputs.at(1);
            if (fix) require_aligned("gps_valid", "fix", sats, *fix);
            const double min_sats = non_negative("gps_valid", args.params, "min_sats");
            const double min_fix = non_negative("gps_valid", args.params, "min_fix");
            const bool strip = flag_param("gps_valid", args.params, "strip_flags");
            std::vector<double> y(sats.size(), 0.0);
            for (std::size_t i = 0; i < sats.size(); ++i) {
              if (!std::isfinite(sats[i]) || sats[i] < 0.0) continue;
              double count = std::floor(sats[i]);
              if (strip) count = std::fmod(count, 32.0);
              const bool fixed = !fix || (std::isfinite((*fix)[i]) && (*fix)[i] >= min_fix);
              y[i] = count >= min_sats && fixed ? 1.0 : 0.0;
            }
            return OperatorResult{{mask_channel(sats, "gps_valid", std::move(y))}, {}};
          }};
}

Operator speed_valid_operator() {
  OperatorInfo info;
  info.name = "speed_valid";
  info.group = "signal";
  info.summary = "Mark the samples at or above a speed threshold (1) and the rest (0)";
  info.details =
      "1 where speed >= `min_speed`, 0 below it and where the speed is NaN. GPS heading is "
      "meaningless below about 2–3 km/h: mask heading-based channels with this before "
      "unwrapping, differentiating or integrating them.";
  info.inputs = {{"speed", "km/h", "speed", false}};
  info.params = {{"min_speed", "km/h", 3.0, "lowest valid speed"}};
  info.output_unit = "";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& speed = *args.inputs.at(0);
            const double min_speed = args.params.number("min_speed");
            std::vector<double> y(speed.size(), 0.0);
            for (std::size_t i = 0; i < speed.size(); ++i) {
              y[i] = std::isfinite(speed[i]) && speed[i] >= min_speed ? 1.0 : 0.0;
            }
            return OperatorResult{{mask_channel(speed, "speed_valid", std::move(y))}, {}};
          }};
}

Operator gap_valid_operator() {
  OperatorInfo info;
  info.name = "gap_valid";
  info.group = "signal";
  info.summary = "Mark the samples away from time gaps and NaN runs (1) and the rest (0)";
  info.details =
      "Splits x into segments (finite samples without a time step longer than `max_gap`). "
      "0 at NaN samples, in segments shorter than `min_duration`, and within `margin` seconds "
      "of a segment edge that borders a gap or NaN run (data next to a dropout is often "
      "degraded); the very start and end of the log are not gaps. 1 elsewhere.";
  info.inputs = {{"x", "", "channel whose gaps count", false}};
  info.params = {{"margin", "s", 0.0, "also mark this long beside each gap as invalid"},
                 {"min_duration", "s", 0.0, "shortest segment kept as valid"},
                 max_gap_param(5.0)};
  info.output_unit = "";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const double margin = non_negative("gap_valid", args.params, "margin");
            const double min_duration = non_negative("gap_valid", args.params, "min_duration");
            const auto t = x.time_base()->seconds();
            std::vector<double> y(x.size(), 0.0);
            for (const Segment& s : channel_segments(x, args.params, 5.0)) {
              if (t[s.end - 1] - t[s.begin] < min_duration) continue;
              const double from = s.begin > 0 ? t[s.begin] + margin : t[s.begin];
              const double to = s.end < x.size() ? t[s.end - 1] - margin : t[s.end - 1];
              for (std::size_t i = s.begin; i < s.end; ++i) {
                y[i] = t[i] >= from && t[i] <= to ? 1.0 : 0.0;
              }
            }
            return OperatorResult{{mask_channel(x, "gap_valid", std::move(y))}, {}};
          }};
}

Operator apply_mask_operator() {
  OperatorInfo info;
  info.name = "apply_mask";
  info.group = "signal";
  info.summary = "Replace the samples where a mask is false by NaN";
  info.details =
      "y = x where `mask` is true (finite and not 0), NaN elsewhere. The segment-aware operators "
      "then treat the masked spans as dropouts.";
  info.inputs = {{"x", "", "channel to mask", false},
                 {"mask", "", "validity mask on the same time base", false}};
  info.output_unit = "=input";
  return {
      std::move(info), [](const OperatorArgs& args) {
        const Channel& x = *args.inputs.at(0);
        const Channel& mask = *args.inputs.at(1);
        require_aligned("apply_mask", "mask", x, mask);
        std::vector<double> y = nan_values(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
          if (is_true(mask[i])) y[i] = x[i];
        }
        ChannelInfo out = x.info();
        out.attributes["mask"] = mask.name();
        return OperatorResult{{Channel::create(std::move(out), x.time_base(), std::move(y))}, {}};
      }};
}

}  // namespace mathchan::signal
