#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/registry.hpp"
#include "signal/register_signal.hpp"

// Helpers shared by the signal operator tests.
namespace mathchan::test {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline ChannelPtr channel(std::vector<double> t, std::vector<double> x, std::string unit = "",
                          std::string name = "x",
                          SignConvention convention = SignConvention::kNone) {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  info.convention = convention;
  return Channel::create(std::move(info), TimeBase::create(std::move(t)), std::move(x));
}

inline ChannelPtr on_time_base(const ChannelPtr& like, std::vector<double> x,
                               std::string name = "y", std::string unit = "") {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  return Channel::create(std::move(info), like->time_base(), std::move(x));
}

inline std::vector<double> uniform_times(std::size_t n, double rate_hz, double start = 0.0) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = start + static_cast<double>(i) / rate_hz;
  return t;
}

inline const Registry& signal_registry() {
  static const Registry registry = [] {
    Registry r;
    register_signal(r);
    return r;
  }();
  return registry;
}

inline OperatorResult call(const std::string& op, std::vector<ChannelPtr> inputs,
                           const std::map<std::string, ParamValue, std::less<>>& params = {}) {
  return signal_registry().call(op, std::move(inputs), params);
}

inline ChannelPtr call_channel(const std::string& op, std::vector<ChannelPtr> inputs,
                               const std::map<std::string, ParamValue, std::less<>>& params = {}) {
  return call(op, std::move(inputs), params).channels.at(0);
}

/// JSON numbers (null = NaN) as doubles.
inline std::vector<double> numbers(const nlohmann::json& array) {
  std::vector<double> out;
  for (const auto& v : array) out.push_back(v.is_null() ? kNaN : v.get<double>());
  return out;
}

/// Every value within `tolerance` of `expected` (NaN only where NaN is expected).
inline void expect_near_all(std::span<const double> actual, const std::vector<double>& expected,
                            double tolerance) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (std::isnan(expected[i])) {
      EXPECT_TRUE(std::isnan(actual[i])) << "sample " << i << " is " << actual[i];
    } else {
      EXPECT_NEAR(actual[i], expected[i], tolerance) << "sample " << i;
    }
  }
}

/// "b0, b1, ..." in shortest round-trip form, for the coefficient parameters.
inline std::string coefficient_text(const std::vector<double>& c) {
  std::string out;
  for (double v : c) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out += (out.empty() ? "" : ", ") + std::string(buffer);
  }
  return out;
}

}  // namespace mathchan::test
