#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/registry.hpp"

namespace mathchan::sim {

/// A scenario's parameters after defaults are filled in and names and types checked. Every
/// accessor throws UsageError naming the scenario and the parameter.
class ScenarioParams {
 public:
  ScenarioParams(std::string scenario, const std::vector<ParamSpec>& specs,
                 const std::map<std::string, ParamValue, std::less<>>& given);

  [[nodiscard]] double number(std::string_view name) const;
  /// A number that must be > 0.
  [[nodiscard]] double positive(std::string_view name) const;
  /// A number that must be >= 0.
  [[nodiscard]] double non_negative(std::string_view name) const;
  /// 0 or 1.
  [[nodiscard]] bool flag(std::string_view name) const;
  [[nodiscard]] const std::string& text(std::string_view name) const;
  /// One of `choices`.
  [[nodiscard]] const std::string& choice(std::string_view name,
                                          const std::vector<std::string>& choices) const;
  /// +1 for "left", -1 for "right" (the `direction` parameter).
  [[nodiscard]] double turn_sign() const;

  [[nodiscard]] const std::string& scenario() const { return scenario_; }
  [[nodiscard]] const std::map<std::string, ParamValue, std::less<>>& values() const {
    return values_;
  }

 private:
  [[nodiscard]] const ParamValue& find(std::string_view name) const;
  std::string scenario_;
  std::map<std::string, ParamValue, std::less<>> values_;
};

}  // namespace mathchan::sim
