#pragma once

#include <string_view>

#include "mathchan/channel.hpp"

namespace mathchan::sim {

/// How a simulated log channel is named, headed, measured and signed: exactly what the VBOX
/// reader assigns to the same column.
struct VboxChannel {
  std::string_view name;    ///< [column names] token
  std::string_view header;  ///< [header] line
  std::string_view unit;
  SignConvention convention = SignConvention::kNone;
};

inline constexpr VboxChannel kSats{"sats", "satellites", "", SignConvention::kNone};
inline constexpr VboxChannel kLatitude{"lat", "latitude", "arcmin", SignConvention::kNone};
inline constexpr VboxChannel kLongitude{"long", "longitude", "arcmin", SignConvention::kNone};
inline constexpr VboxChannel kVelocity{"velocity", "velocity kmh", "km/h", SignConvention::kNone};
inline constexpr VboxChannel kHeading{"heading", "heading", "deg", SignConvention::kCompass};
inline constexpr VboxChannel kHeight{"height", "height", "m", SignConvention::kNone};
inline constexpr VboxChannel kVerticalVelocity{"vert-vel", "vertical velocity kmh", "km/h",
                                               SignConvention::kNone};
inline constexpr VboxChannel kYawRate{"YawRate", "YawRate", "deg/s",
                                      SignConvention::kClockwisePositive};
inline constexpr VboxChannel kXAccel{"X_Accel", "X_Accel", "g", SignConvention::kIso8855};
inline constexpr VboxChannel kYAccel{"Y_Accel", "Y_Accel", "g", SignConvention::kIso8855};
inline constexpr VboxChannel kTrueHead{"True_Head", "True_Head", "deg", SignConvention::kCompass};
inline constexpr VboxChannel kSlipAngle{"Slip_Angle", "Slip_Angle", "deg",
                                        SignConvention::kIso8855};
inline constexpr VboxChannel kOpticalLongitudinal{"V_L", "V_L", "km/h", SignConvention::kNone};
inline constexpr VboxChannel kOpticalLateral{"V_Q", "V_Q", "km/h", SignConvention::kIso8855};
inline constexpr VboxChannel kValidationVelocity{"Velocity_POI", "Velocity_POI", "km/h",
                                                 SignConvention::kNone};
inline constexpr VboxChannel kSteeringAngle{"Steering_Angle", "Steering_Angle", "deg",
                                            SignConvention::kIso8855};

}  // namespace mathchan::sim
