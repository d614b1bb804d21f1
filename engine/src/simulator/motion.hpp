#pragma once

#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace mathchan::sim {

/// The planar motion of a rigid body at one instant, ISO 8855. Earth axes: x East, y North,
/// z up. Body axes at the body origin (the CoG): x forward, y left.
struct RigidState {
  double t = 0.0;
  double yaw = 0.0;    ///< rad, anticlockwise from East, continuous (not wrapped)
  double east = 0.0;   ///< m, position of the body origin
  double north = 0.0;  ///< m
  double u = 0.0;      ///< m/s, velocity of the origin along body x
  double w = 0.0;      ///< m/s, along body y
  double r = 0.0;      ///< rad/s, yaw rate
  double u_dot = 0.0;  ///< time derivative of u, m/s^2
  double w_dot = 0.0;  ///< time derivative of w, m/s^2
  double r_dot = 0.0;  ///< rad/s^2
  double steer = 0.0;  ///< road-wheel angle, rad, left positive; NaN when nothing steers

  /// Velocity of the body point `p` (body axes, from the origin), body axes.
  [[nodiscard]] Eigen::Vector2d velocity_at(const Eigen::Vector2d& p) const;
  /// Acceleration of the body point `p`, body axes.
  [[nodiscard]] Eigen::Vector2d acceleration_at(const Eigen::Vector2d& p) const;
  /// Earth position (east, north) of the body point `p`.
  [[nodiscard]] Eigen::Vector2d position_of(const Eigen::Vector2d& p) const;
  /// Rotates a body-axes vector into earth axes.
  [[nodiscard]] Eigen::Vector2d to_earth(const Eigen::Vector2d& body) const;
};

using StateVector = std::array<double, 5>;

/// What a motion model supplies: the derivative of its integrated state and the rigid-body
/// state that an integrated state stands for.
struct MotionModel {
  std::function<StateVector(double t, const StateVector& y)> derive;
  std::function<RigidState(double t, const StateVector& y)> evaluate;
};

/// A motion integrated with classic Runge-Kutta on a fixed grid; `at(t)` takes one partial
/// step from the grid node before t, so any instant in range is as exact as a node.
class Motion {
 public:
  Motion(MotionModel model, StateVector initial, double t_begin, double t_end, double step);

  [[nodiscard]] RigidState at(double t) const;
  [[nodiscard]] double t_begin() const { return t_begin_; }
  [[nodiscard]] double t_end() const { return t_end_; }

 private:
  [[nodiscard]] StateVector step(double t, const StateVector& y, double h) const;
  MotionModel model_;
  double t_begin_;
  double t_end_;
  double step_;
  std::vector<StateVector> nodes_;
};

/// Prescribed motion of one body point P0 (`path_point`, body axes from the origin): its speed,
/// the signed curvature of its path (1/m, + left) and its sideslip (rad) as functions of time.
/// The course of P0 is integrated; yaw = course - sideslip, so the yaw rate is
/// speed * curvature - d(sideslip)/dt exactly.
struct PrescribedPath {
  std::function<double(double)> speed;
  std::function<double(double)> curvature;
  std::function<double(double)> sideslip;
  std::function<double(double)> steer;  ///< road-wheel angle, rad; may be empty
  Eigen::Vector2d path_point = Eigen::Vector2d::Zero();
  double initial_course = 0.0;                                 ///< rad, anticlockwise from East
  Eigen::Vector2d initial_position = Eigen::Vector2d::Zero();  ///< of P0, m
};

[[nodiscard]] Motion make_prescribed_motion(PrescribedPath path, double t_begin, double t_end,
                                            double step);

struct SingleTrack;

/// The linear single-track model driven by a road-wheel angle, at the CoG (the body origin).
/// Starts at rest in yaw (straight running) with the given course and position.
[[nodiscard]] Motion make_single_track_motion(const SingleTrack& vehicle,
                                              std::function<double(double)> speed,
                                              std::function<double(double)> steer,
                                              double initial_course, double t_begin, double t_end,
                                              double step);

}  // namespace mathchan::sim
