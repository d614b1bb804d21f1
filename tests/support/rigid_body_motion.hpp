#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "mathchan/channel.hpp"

// Exact planar rigid-body kinematics for the vehicle-operator tests, built from positions and
// closed-form integrals, never from the formulas under test.
namespace mathchan::test {

/// One degree in radians.
inline constexpr double kDegree = std::numbers::pi / 180.0;

/// A body driving a steady circle: its measurement point M runs at `speed` on a circle of
/// `radius` about the centre with sideslip `sideslip` (rad, ISO), `direction` +1 = left turn
/// (anticlockwise), −1 = right turn.
struct SteadyCircle {
  double radius = 20.0;
  double speed = 10.0;
  double sideslip = 0.0;
  int direction = 1;
  /// ISO yaw rate, rad/s.
  [[nodiscard]] double yaw_rate() const { return direction * speed / radius; }
};

/// What a body point does: signed radius (+ left turn), speed, sideslip (rad, ISO).
struct PointKinematics {
  double radius;
  double speed;
  double sideslip;
};

/// The point (dx forward, dy left of M) of the body on `circle`: placed in world axes with the
/// centre at the origin, M on the x axis and the body x axis turned by −β from M's velocity;
/// the body rotates about the centre, so v_P = ω × P.
inline PointKinematics point_on(const SteadyCircle& circle, double dx, double dy) {
  const double course = circle.direction * std::numbers::pi / 2.0;  // M's velocity direction
  const double yaw = course - circle.sideslip;
  const double px = circle.radius + std::cos(yaw) * dx - std::sin(yaw) * dy;
  const double py = std::sin(yaw) * dx + std::cos(yaw) * dy;
  const double omega = circle.yaw_rate();
  const double vx = -omega * py;
  const double vy = omega * px;
  const double distance = std::hypot(px, py);
  return {circle.direction * distance, std::hypot(vx, vy),
          std::remainder(std::atan2(vy, vx) - yaw, 2.0 * std::numbers::pi)};
}

/// Straight running, a smoothstep turn-in over [turn_in, turn_in + ramp], a steady turn and,
/// when turn_out > 0, a mirrored turn-out back to straight. Yaw rate r and sideslip β both follow
/// the same blend; ψ is its exact integral, the course ν = ψ + β.
struct TurnManoeuvre {
  double turn_in = 5.0;
  double ramp = 2.0;
  double turn_out = 0.0;             ///< start of the turn-out ramp; 0 = none
  double yaw_rate = 20.0 * kDegree;  ///< steady ISO yaw rate, rad/s (sign = direction)
  double sideslip = 2.0 * kDegree;   ///< steady sideslip, rad
  double yaw0 = 80.0 * kDegree;      ///< ISO yaw at t = 0

  static double blend(double tau) {
    if (tau <= 0.0) return 0.0;
    if (tau >= 1.0) return 1.0;
    return tau * tau * (3.0 - 2.0 * tau);
  }
  static double blend_integral(double tau) {
    if (tau <= 0.0) return 0.0;
    if (tau >= 1.0) return 0.5 + (tau - 1.0);
    return tau * tau * tau * (1.0 - tau / 2.0);
  }
  [[nodiscard]] double level(double t) const {
    double s = blend((t - turn_in) / ramp);
    if (turn_out > 0.0) s -= blend((t - turn_out) / ramp);
    return s;
  }
  [[nodiscard]] double r(double t) const { return yaw_rate * level(t); }
  [[nodiscard]] double beta(double t) const { return sideslip * level(t); }
  [[nodiscard]] double yaw(double t) const {
    double integral = blend_integral((t - turn_in) / ramp);
    if (turn_out > 0.0) integral -= blend_integral((t - turn_out) / ramp);
    return yaw0 + yaw_rate * ramp * integral;
  }
  [[nodiscard]] double course(double t) const { return yaw(t) + beta(t); }
  /// Compass heading of the antenna in degrees, 0–360 clockwise from North (ISO course from
  /// East: ξ = 90° − ν).
  [[nodiscard]] double compass_heading(double t) const {
    const double h = std::fmod(90.0 - course(t) / kDegree, 360.0);
    return h < 0.0 ? h + 360.0 : h;
  }
};

/// A channel on `time` with the given metadata.
inline ChannelPtr make_channel(std::string name, std::string unit, SignConvention convention,
                               const TimeBasePtr& time, std::vector<double> values) {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  info.convention = convention;
  return Channel::create(std::move(info), time, std::move(values));
}

/// A channel holding `value` at every sample.
inline ChannelPtr constant_channel(std::string name, std::string unit, SignConvention convention,
                                   const TimeBasePtr& time, double value) {
  return make_channel(std::move(name), std::move(unit), convention, time,
                      std::vector<double>(time->size(), value));
}

}  // namespace mathchan::test
