#pragma once

#include <vector>

#include "mathchan/channel.hpp"

// The one place where the vehicle operators turn what a logger wrote into ISO 8855 (x forward,
// y left, z up; yaw angle, yaw rate, course and sideslip positive anticlockwise seen from above;
// lateral quantities positive to the left).
namespace mathchan::vehicle {

/// The factor (+1 or −1) that turns a yaw-plane quantity written in `convention` into ISO 8855.
/// kIso8855 gives +1, and so does kNone: a channel without a stated convention is taken to be
/// ISO already. kCompass (degrees clockwise from North: the ISO course is ν = −ξ plus a
/// constant, and only differences of it are used), kClockwisePositive and kRightPositive give −1.
[[nodiscard]] double iso_sign(SignConvention convention) noexcept;

/// The channel's samples in ISO 8855 signs, times `scale` (e.g. π/180 for degrees to radians).
/// NaN stays NaN.
[[nodiscard]] std::vector<double> iso_values(const Channel& channel, double scale = 1.0);

/// The channel's samples times `scale`, for quantities without a direction (speed, distance).
[[nodiscard]] std::vector<double> scaled_values(const Channel& channel, double scale = 1.0);

/// The paragraph every vehicle operator adds to its reference text.
inline constexpr const char* kConventionNote =
    "Angles, rates and lateral quantities are converted once, on input, from the sign convention "
    "in the channel's metadata into ISO 8855 (anticlockwise / left positive): `compass` headings, "
    "`clockwise` yaw rates (VBOX `YawRate`, AiM `GPS Gyro`) and `right-positive` lateral values "
    "(RaceBox/AiM lateral acceleration) change sign; `iso8855` channels and channels without a "
    "convention (`none`) are used as they are.";

}  // namespace mathchan::vehicle
