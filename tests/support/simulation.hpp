#pragma once

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "mathchan/simulator.hpp"

namespace mathchan::test {

using SimParams = std::map<std::string, ParamValue, std::less<>>;

/// Parameters that switch every noise, bias and latency off, plus `extra`.
inline SimParams exact(SimParams extra = {}) {
  SimParams p{
      {"gps_velocity_noise", 0.0}, {"gps_position_noise", 0.0}, {"gps_height_noise", 0.0},
      {"dual_heading_noise", 0.0}, {"imu_yaw_bias", 0.0},       {"imu_yaw_scale_error", 0.0},
      {"imu_yaw_noise", 0.0},      {"imu_accel_bias", 0.0},     {"imu_accel_noise", 0.0},
      {"optical_noise", 0.0},      {"steering_noise", 0.0},     {"gps_latency", 0.0}};
  for (auto& [k, v] : extra) p[k] = v;
  return p;
}

inline std::vector<double> values(const Dataset& d, const std::string& name) {
  const auto span = d.at(name)->values();
  return {span.begin(), span.end()};
}

/// Difference a - b of two compass angles in degrees, folded into [-180, 180).
inline double angle_difference(double a, double b) {
  double d = std::fmod(a - b + 180.0, 360.0);
  if (d < 0.0) d += 360.0;
  return d - 180.0;
}

inline constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace mathchan::test
