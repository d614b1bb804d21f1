#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mathchan::sim {

/// A named point of the body, in body axes from the body origin (the CoG): x forward, y left, m.
struct BodyPoint {
  std::string name;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

/// The body points a scenario reports and where each sensor sits.
struct Rig {
  std::vector<BodyPoint> points;    ///< the first is the origin ("cog")
  std::string antenna = "antenna";  ///< primary GPS antenna (velocity, heading, position)
  std::string imu = "imu";
  bool dual_antenna = true;        ///< True_Head and Slip_Angle from a baseline along body x
  std::string optical;             ///< optical sensor point; empty = none
  std::string validation_antenna;  ///< a second antenna whose speed is logged; empty = none
  bool steering = true;            ///< log the steering-wheel angle

  /// Throws std::out_of_range when there is no such point.
  [[nodiscard]] const Eigen::Vector2d& at(const std::string& name) const;
};

}  // namespace mathchan::sim
