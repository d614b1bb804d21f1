#include "simulator/scenario_params.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mathchan/error.hpp"

namespace mathchan::sim {

ScenarioParams::ScenarioParams(std::string scenario, const std::vector<ParamSpec>& specs,
                               const std::map<std::string, ParamValue, std::less<>>& given)
    : scenario_(std::move(scenario)) {
  std::vector<std::string> known;
  for (const auto& spec : specs) {
    values_[spec.name] = spec.default_value;
    known.push_back(spec.name);
  }
  for (const auto& [name, value] : given) {
    const auto it = values_.find(name);
    if (it == values_.end()) {
      throw UsageError(
          fmt::format("scenario '{}' has no parameter '{}'{}; 'mathchan simulate --list' shows the "
                      "parameters",
                      scenario_, name, did_you_mean(nearest_names(name, known))));
    }
    const bool want_number = std::holds_alternative<double>(it->second);
    if (want_number != std::holds_alternative<double>(value)) {
      throw UsageError(fmt::format("parameter '{}' of scenario '{}' takes {}, got '{}'", name,
                                   scenario_, want_number ? "a number" : "a text",
                                   to_string(value)));
    }
    if (want_number && !std::isfinite(std::get<double>(value))) {
      throw UsageError(
          fmt::format("parameter '{}' of scenario '{}' must be a finite number", name, scenario_));
    }
    it->second = value;
  }
}

const ParamValue& ScenarioParams::find(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) {
    throw UsageError(fmt::format("scenario '{}' has no parameter '{}'", scenario_, name));
  }
  return it->second;
}

double ScenarioParams::number(std::string_view name) const {
  const ParamValue& value = find(name);
  if (const auto* number = std::get_if<double>(&value)) return *number;
  throw UsageError(fmt::format("parameter '{}' of scenario '{}' takes a number", name, scenario_));
}

double ScenarioParams::positive(std::string_view name) const {
  const double value = number(name);
  if (!(value > 0.0)) {
    throw UsageError(fmt::format("parameter '{}' of scenario '{}' must be greater than 0, got {}",
                                 name, scenario_, value));
  }
  return value;
}

double ScenarioParams::non_negative(std::string_view name) const {
  const double value = number(name);
  if (!(value >= 0.0)) {
    throw UsageError(fmt::format("parameter '{}' of scenario '{}' must be 0 or more, got {}", name,
                                 scenario_, value));
  }
  return value;
}

bool ScenarioParams::flag(std::string_view name) const {
  const double value = number(name);
  if (value != 0.0 && value != 1.0) {
    throw UsageError(fmt::format("parameter '{}' of scenario '{}' is a switch: use 0 or 1, got {}",
                                 name, scenario_, value));
  }
  return value == 1.0;
}

const std::string& ScenarioParams::text(std::string_view name) const {
  const ParamValue& value = find(name);
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  throw UsageError(fmt::format("parameter '{}' of scenario '{}' takes a text", name, scenario_));
}

const std::string& ScenarioParams::choice(std::string_view name,
                                          const std::vector<std::string>& choices) const {
  const std::string& value = text(name);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  throw UsageError(fmt::format("parameter '{}' of scenario '{}' must be one of '{}', got '{}'{}",
                               name, scenario_, fmt::join(choices, "', '"), value,
                               did_you_mean(nearest_names(value, choices))));
}

double ScenarioParams::turn_sign() const {
  return choice("direction", {"left", "right"}) == "left" ? 1.0 : -1.0;
}

}  // namespace mathchan::sim
