#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "mathchan/dataset.hpp"

namespace mathchan::test {

/// A rigid body driven on a circle, built analytically (ground truth, no simulator): the
/// reference antenna M moves on a circle of radius `radius` about a fixed centre at `speed`,
/// with a constant sideslip `sideslip_deg` (ISO) at M. The log has the VBOX channels velocity
/// (km/h), heading and True_Head (compass, 0..360) and YawRate (deg/s, clockwise positive);
/// `truth` holds the distance of the body point (dx forward, dy left of M) to the centre,
/// computed from world positions.
struct CircleLog {
  Dataset log;
  std::vector<double> truth;
  double reference_radius = 0.0;
};

inline ChannelInfo vbox_info(const char* name, const char* unit, SignConvention convention) {
  ChannelInfo info;
  info.name = name;
  info.unit = unit;
  info.convention = convention;
  return info;
}

inline CircleLog circle_log(bool clockwise, double radius, double speed, double sideslip_deg,
                            double dx, double dy, std::size_t samples = 2000,
                            double rate_hz = 100.0) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double omega = speed / radius;  // rad/s about the centre
  const auto time = TimeBase::uniform(samples, rate_hz);
  std::vector<double> velocity(samples, speed * 3.6);
  std::vector<double> heading(samples);
  std::vector<double> true_head(samples);
  std::vector<double> yaw_rate(samples, (clockwise ? 1.0 : -1.0) * omega / kDeg);
  CircleLog out;
  out.reference_radius = radius;
  out.truth.resize(samples);
  auto compass = [](double math_angle) {
    double h = std::fmod(90.0 - math_angle / kDeg, 360.0);
    return h < 0.0 ? h + 360.0 : h;
  };
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = (*time)[i];
    const double phi = 0.3 + (clockwise ? -omega : omega) * t;  // position angle of M
    const double mx = radius * std::cos(phi);
    const double my = radius * std::sin(phi);
    const double vx = clockwise ? std::sin(phi) : -std::sin(phi);
    const double vy = clockwise ? -std::cos(phi) : std::cos(phi);
    const double course = std::atan2(vy, vx);         // of the velocity at M, from East
    const double yaw = course - sideslip_deg * kDeg;  // of the body x axis
    const double px = mx + std::cos(yaw) * dx - std::sin(yaw) * dy;
    const double py = my + std::sin(yaw) * dx + std::cos(yaw) * dy;
    out.truth[i] = std::hypot(px, py);
    heading[i] = compass(course);
    true_head[i] = compass(yaw);
  }
  out.log.add(
      Channel::create(vbox_info("velocity", "km/h", SignConvention::kNone), time, velocity));
  out.log.add(
      Channel::create(vbox_info("heading", "deg", SignConvention::kCompass), time, heading));
  out.log.add(
      Channel::create(vbox_info("True_Head", "deg", SignConvention::kCompass), time, true_head));
  out.log.add(Channel::create(vbox_info("YawRate", "deg/s", SignConvention::kClockwisePositive),
                              time, yaw_rate));
  return out;
}

}  // namespace mathchan::test
