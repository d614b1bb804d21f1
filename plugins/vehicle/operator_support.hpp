#pragma once

#include <initializer_list>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/registry.hpp"

// Small pieces every vehicle operator uses: alignment checks, result channels, flags.
namespace mathchan::vehicle {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The time base every given (non-null) input shares. Throws OperatorError naming `op` and both
/// channels when two inputs are on different time bases.
[[nodiscard]] const TimeBasePtr& common_time_base(std::string_view op, const OperatorArgs& args);

/// "op(a,b)" from the names of the given input channels.
[[nodiscard]] std::string output_name(std::string_view op, const OperatorArgs& args);

/// An OperatorInfo of the vehicle group with its name, one-line summary and output unit.
[[nodiscard]] OperatorInfo vehicle_info(std::string name, std::string summary,
                                        std::string output_unit);

/// The pieces joined into one text.
[[nodiscard]] std::string cat(std::initializer_list<std::string_view> pieces);

/// A result channel; `description` says what it is.
[[nodiscard]] ChannelPtr make_channel(std::string name, std::string unit, SignConvention convention,
                                      const TimeBasePtr& time, std::vector<double> values,
                                      std::string description = {});

/// A 0/1 parameter; throws OperatorError naming `op` for any other value.
[[nodiscard]] bool flag(std::string_view op, const Parameters& params, std::string_view name);

/// A numeric parameter that must be finite and > 0 (or >= 0 when `allow_zero`); throws
/// OperatorError naming `op` otherwise.
[[nodiscard]] double positive(std::string_view op, const Parameters& params, std::string_view name,
                              bool allow_zero = false);

/// A numeric parameter that must be finite; throws OperatorError naming `op` otherwise.
[[nodiscard]] double finite(std::string_view op, const Parameters& params, std::string_view name);

/// The signed straight-running threshold shared by the radius operators.
inline ParamSpec straight_curvature_param() {
  return {"straight_curvature", "1/m", 1e-4,
          "curvature below which the motion counts as straight: the radius there is NaN (no "
          "finite centre of rotation)"};
}

/// The lowest speed at which a curvature or radius is computed (NaN below).
inline ParamSpec min_speed_param(double default_value, std::string description) {
  return {"min_speed", "m/s", default_value, std::move(description)};
}

}  // namespace mathchan::vehicle
