#include "signal/operator_support.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan::signal {

ParamSpec max_gap_param(double auto_factor) {
  return {"max_gap", "s", 0.0,
          fmt::format("a time step longer than this splits the channel into segments that are "
                      "processed separately; 0 = {} times the median step",
                      auto_factor)};
}

std::vector<Segment> channel_segments(const Channel& x, const Parameters& params,
                                      double auto_factor) {
  const auto t = x.time_base()->seconds();
  const double requested = params.number("max_gap");
  if (std::isnan(requested) || requested < 0.0) {
    throw OperatorError(fmt::format(
        "parameter 'max_gap' must be 0 (automatic) or a positive number of seconds, got {}",
        requested));
  }
  return valid_segments(t, x.values(), resolve_max_gap(t, requested, auto_factor));
}

int integer_param(std::string_view op, const Parameters& params, std::string_view name, int low,
                  int high) {
  const double value = params.number(name);
  if (!(value >= low && value <= high) || value != std::floor(value)) {
    throw OperatorError(
        fmt::format("operator '{}': parameter '{}' must be a whole number from {} "
                    "to {}, got {}",
                    op, name, low, high, value));
  }
  return static_cast<int>(value);
}

bool flag_param(std::string_view op, const Parameters& params, std::string_view name) {
  const double value = params.number(name);
  if (value != 0.0 && value != 1.0) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter '{}' is a yes/no switch; give 1 (true) or 0 (false), got {}", op,
        name, value));
  }
  return value == 1.0;
}

const std::string& choice_param(std::string_view op, const Parameters& params,
                                std::string_view name,
                                std::initializer_list<std::string_view> choices) {
  const std::string& value = params.text(name);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  throw OperatorError(fmt::format("operator '{}': parameter '{}' must be one of '{}', got '{}'", op,
                                  name, fmt::join(choices, "', '"), value));
}

void require_aligned(std::string_view op, std::string_view input, const Channel& x,
                     const Channel& other) {
  if (!other.aligned_with(x)) {
    throw OperatorError(
        fmt::format("operator '{}': input '{}' (channel '{}') is not on the time base of '{}'; "
                    "bring it there first with the 'resample' operator",
                    op, input, other.name(), x.name()));
  }
}

ChannelPtr output_channel(const Channel& x, std::string name, std::string unit,
                          std::vector<double> values, bool same_quantity) {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  if (same_quantity) info.convention = x.convention();
  info.attributes["source"] = x.name();
  return Channel::create(std::move(info), x.time_base(), std::move(values));
}

std::string per_second(const std::string& unit) {
  if (unit.empty()) return "1/s";
  if (unit.ends_with("/s")) return unit + "^2";
  return unit + "/s";
}

std::string times_second(const std::string& unit) {
  if (unit.empty()) return "s";
  if (unit.ends_with("/s^2")) return unit.substr(0, unit.size() - 2);
  if (unit.ends_with("/s")) return unit.substr(0, unit.size() - 2);
  if (unit == "1/s" || unit == "Hz") return "";
  return unit + "*s";
}

}  // namespace mathchan::signal
