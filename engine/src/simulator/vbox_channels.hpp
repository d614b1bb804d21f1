#pragma once

#include <string_view>

#include "mathchan/channel.hpp"

namespace mathchan::sim {

/// How a simulated log channel is named, headed, measured and signed: exactly what the VBOX
/// reader assigns to the same column.
struct VboxChannel {
  std::string_view name;    ///< channel name (an identifier)
  std::string_view column;  ///< [column names] token, kept as original_name
  std::string_view header;  ///< [header] line, kept as the "long_name" attribute
  std::string_view unit;
  SignConvention convention = SignConvention::kNone;
  std::string_view role;  ///< "sats", "lat", "long", "speed" or ""
  bool standard = false;  ///< a VBOX standard channel (no [channel units] line)
};

inline constexpr auto kNoSign = SignConvention::kNone;

inline constexpr VboxChannel kTime{"time", "time", "time", "", kNoSign, "time", true};
inline constexpr VboxChannel kSats{"sats", "sats", "satellites", "", kNoSign, "sats", true};
inline constexpr VboxChannel kLatitude{"lat", "lat", "latitude", "arcmin", kNoSign, "lat", true};
inline constexpr VboxChannel kLongitude{"long",  "long", "longitude", "arcmin",
                                        kNoSign, "long", true};
inline constexpr VboxChannel kVelocity{"velocity", "velocity", "velocity kmh", "km/h", kNoSign,
                                       "speed",    true};
inline constexpr VboxChannel kHeading{
    "heading", "heading", "heading", "deg", SignConvention::kCompass, "", true};
inline constexpr VboxChannel kHeight{"height", "height", "height", "m", kNoSign, "", true};
inline constexpr VboxChannel kVerticalVelocity{
    "vert_vel", "vert_vel", "vertical velocity kmh", "km/h", kNoSign, "", true};
inline constexpr VboxChannel kYawRate{
    "YawRate", "YawRate", "YawRate", "deg/s", SignConvention::kClockwisePositive, "", false};
inline constexpr VboxChannel kXAccel{"X_Accel", "X_Accel", "X_Accel", "g", kNoSign, "", false};
inline constexpr VboxChannel kYAccel{"Y_Accel", "Y_Accel", "Y_Accel", "g", SignConvention::kIso8855,
                                     "",        false};
inline constexpr VboxChannel kTrueHead{
    "True_Head", "True_Head", "True_Head", "deg", SignConvention::kCompass, "", false};
inline constexpr VboxChannel kSlipAngle{
    "Slip_Angle", "Slip_Angle", "Slip_Angle", "deg", SignConvention::kIso8855, "", false};
inline constexpr VboxChannel kOpticalLongitudinal{"V_L", "V_L", "V_L", "km/h", kNoSign, "", false};
inline constexpr VboxChannel kOpticalLateral{"V_Q", "V_Q", "V_Q", "km/h", SignConvention::kIso8855,
                                             "",    false};
inline constexpr VboxChannel kValidationVelocity{
    "Velocity_POI", "Velocity_POI", "Velocity_POI", "km/h", kNoSign, "", false};
inline constexpr VboxChannel kSteeringAngle{
    "Steering_Angle", "Steering_Angle", "Steering_Angle", "deg", kNoSign, "", false};

}  // namespace mathchan::sim
