#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "mathchan/units.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class Wrap { kNone, kPositive, kCentred };

// The range an angle channel was written in: [0, period), [-period/2, period/2) or unwrapped.
Wrap wrap_of(std::span<const double> x, double period) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (double v : x) {
    if (std::isfinite(v)) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (low >= 0.0 && high < period) return Wrap::kPositive;
  if (low >= -0.5 * period && high <= 0.5 * period) return Wrap::kCentred;
  return Wrap::kNone;
}

double wrap(double v, Wrap w, double period) {
  switch (w) {
    case Wrap::kPositive:
      return v - period * std::floor(v / period);
    case Wrap::kCentred:
      return v - period * std::floor((v + 0.5 * period) / period);
    case Wrap::kNone:
      break;
  }
  return v;
}

}  // namespace

Interpolation interpolation_from_string(const std::string& name) {
  if (name == "linear") return Interpolation::kLinear;
  if (name == "angle") return Interpolation::kAngle;
  if (name == "previous") return Interpolation::kPrevious;
  if (name == "nearest") return Interpolation::kNearest;
  throw std::invalid_argument("unknown interpolation '" + name + "'");
}

void resample(std::span<const double> t, std::span<const double> x, std::span<const double> query,
              Interpolation method, double max_gap, double period, std::span<double> out) {
  std::vector<double> unwrapped;
  Wrap w = Wrap::kNone;
  if (method == Interpolation::kAngle) {
    w = wrap_of(x, period);
    unwrapped.assign(x.size(), kNaN);
    for (const Segment& s : valid_segments(t, x, max_gap)) {
      unwrap(x.subspan(s.begin, s.size()), period,
             std::span<double>(unwrapped).subspan(s.begin, s.size()));
    }
    x = unwrapped;
  }
  const std::size_t n = t.size();
  std::size_t j = 0;  // last sample with t[j] <= q
  for (std::size_t q = 0; q < query.size(); ++q) {
    const double tq = query[q];
    if (n == 0 || !(tq >= t[0] && tq <= t[n - 1])) {
      out[q] = kNaN;
      continue;
    }
    if (t[j] > tq) j = 0;
    while (j + 1 < n && t[j + 1] <= tq) ++j;
    if (t[j] == tq) {
      out[q] = wrap(x[j], w, period);
      continue;
    }
    const double step = t[j + 1] - t[j];
    if (step > max_gap) {
      out[q] = kNaN;
      continue;
    }
    switch (method) {
      case Interpolation::kLinear:
      case Interpolation::kAngle: {
        const double slope = (x[j + 1] - x[j]) / step;
        out[q] = wrap(slope * (tq - t[j]) + x[j], w, period);
        break;
      }
      case Interpolation::kPrevious:
        out[q] = x[j];
        break;
      case Interpolation::kNearest:
        out[q] = tq - t[j] <= t[j + 1] - tq ? x[j] : x[j + 1];
        break;
    }
  }
}

namespace {

ParamSpec method_param() {
  return {"method", "", std::string("linear"),
          "'linear', 'angle' (unwrapped, then linear, then wrapped back), 'previous' (last "
          "sample: flags, counters) or 'nearest'"};
}

ParamSpec period_param() {
  return {"period", "unit of x", 0.0,
          "full turn for method 'angle'; 0 = from the unit of x (360 for deg, 2π for rad)"};
}

double angle_period(std::string_view op, const Channel& x, const Parameters& params) {
  const double period = params.number("period");
  if (period > 0.0 && std::isfinite(period)) return period;
  if (period != 0.0) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'period' must be 0 (from the unit) or a positive angle, got {}",
        op, period));
  }
  if (x.unit().empty()) return 360.0;
  if (units_compatible(x.unit(), "deg")) return unit_conversion("deg", x.unit()).apply(360.0);
  throw OperatorError(fmt::format(
      "operator '{}': channel '{}' has unit '{}', which is not an angle; give 'period' or use "
      "another method",
      op, x.name(), x.unit()));
}

std::vector<double> resample_values(std::string_view op, const Channel& x,
                                    std::span<const double> query, const Parameters& params) {
  const auto& name = choice_param(op, params, "method", {"linear", "angle", "previous", "nearest"});
  const Interpolation method = interpolation_from_string(name);
  const double period = method == Interpolation::kAngle ? angle_period(op, x, params) : 360.0;
  const auto t = x.time_base()->seconds();
  const double requested = params.number("max_gap");
  if (std::isnan(requested) || requested < 0.0) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'max_gap' must be 0 (automatic) or a positive number of "
        "seconds, got {}",
        op, requested));
  }
  std::vector<double> y(query.size());
  resample(t, x.values(), query, method, resolve_max_gap(t, requested, 5.0), period, y);
  return y;
}

}  // namespace

Operator resample_operator() {
  OperatorInfo info;
  info.name = "resample";
  info.group = "signal";
  info.summary = "Resample a channel onto the time base of another channel";
  info.details =
      "Reads x at every time of `reference`: linear interpolation for continuous channels, "
      "`angle` for headings (unwrapped, interpolated, wrapped back into the range x uses), "
      "`previous` for flags and counters, `nearest`. NaN outside x's first and last time "
      "(unlike numpy.interp, which clamps), between two samples further apart than `max_gap`, "
      "and next to a NaN sample. The result shares the reference's time base, so it is aligned "
      "with it.";
  info.inputs = {{"x", "", "channel to resample", false},
                 {"reference", "", "channel whose time base the result takes", false}};
  info.params = {method_param(), period_param(), max_gap_param(5.0)};
  info.output_unit = "=input";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const Channel& reference = *args.inputs.at(1);
            ChannelInfo out = x.info();
            out.attributes["resampled_onto"] = reference.name();
            return OperatorResult{
                {Channel::create(
                    std::move(out), reference.time_base(),
                    resample_values("resample", x, reference.time_base()->seconds(), args.params))},
                {}};
          }};
}

Operator time_shift_operator() {
  OperatorInfo info;
  info.name = "time_shift";
  info.group = "signal";
  info.summary = "Shift a channel in time by a delay, keeping its time base";
  info.details =
      "y(t) = x(t − delay): a positive delay moves the signal later, a negative one earlier "
      "(to remove a known latency L, use delay = −L). Values between samples are interpolated "
      "as in `resample`; times that fall outside the channel are NaN.";
  info.inputs = {{"x", "", "channel to shift", false}};
  info.params = {{"delay", "s", 0.0, "time the signal is moved later (negative: earlier)"},
                 method_param(),
                 period_param(),
                 max_gap_param(5.0)};
  info.output_unit = "=input";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const double delay = args.params.number("delay");
            if (!std::isfinite(delay)) {
              throw OperatorError(fmt::format(
                  "operator 'time_shift': parameter 'delay' must be a finite number of seconds, "
                  "got {}",
                  delay));
            }
            std::vector<double> query(x.time_base()->seconds().begin(),
                                      x.time_base()->seconds().end());
            for (double& q : query) q -= delay;
            return OperatorResult{
                {output_channel(x, "time_shift(" + x.name() + ")", x.unit(),
                                resample_values("time_shift", x, query, args.params), true)},
                {}};
          }};
}

}  // namespace mathchan::signal
