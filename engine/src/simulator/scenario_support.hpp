#pragma once

#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mathchan/simulator.hpp"
#include "simulator/motion.hpp"
#include "simulator/rig.hpp"
#include "simulator/scenario_params.hpp"
#include "simulator/sensor_suite.hpp"
#include "simulator/single_track.hpp"

namespace mathchan::sim {

inline constexpr double kDeg = 180.0 / std::numbers::pi;
inline constexpr double kKmh = 1.0 / 3.6;
/// Motion is integrated from this time (s), so GPS latency can look back before the log starts.
inline constexpr double kMotionStart = -2.0;
/// Step (s) of the motion integration grid.
inline constexpr double kMotionStep = 1e-3;

/// One scenario: what `--list` shows and the function that runs it.
struct ScenarioEntry {
  ScenarioInfo info;
  std::function<SimulationResult(const ScenarioParams&)> run;
};

[[nodiscard]] ParamSpec number_param(std::string name, std::string unit, double value,
                                     std::string description);
[[nodiscard]] ParamSpec text_param(std::string name, std::string value, std::string description);
void append(std::vector<ParamSpec>& to, const std::vector<ParamSpec>& more);

/// Defaults of the sensor parameters that differ between scenarios.
struct SensorDefaults {
  double rate = 100.0;
  bool dual_antenna = true;
};

/// seed, rate, utc_start, geodetic origin and every noise, bias and latency of the sensors.
[[nodiscard]] std::vector<ParamSpec> sensor_params(const SensorDefaults& defaults);
[[nodiscard]] SensorSuite sensors_from(const ScenarioParams& p);

/// mass, yaw_inertia, lf, lr, cf, cr, steering_ratio.
[[nodiscard]] std::vector<ParamSpec> vehicle_params(const SingleTrack& defaults);
[[nodiscard]] SingleTrack vehicle_from(const ScenarioParams& p);

/// Where the sensors of a car sit, from the CoG (x forward, y left), m.
struct CarRigDefaults {
  double antenna_x = -0.5;
  double antenna_y = 0.0;
  double imu_x = -0.2;
  double imu_y = 0.1;
  bool optical = false;
  double optical_x = 1.5;
  double optical_y = -0.9;
  double body_front = 2.0;
  double body_rear = -2.5;
  double body_half_width = 0.9;
};

[[nodiscard]] std::vector<ParamSpec> car_rig_params(const CarRigDefaults& defaults);
/// cog, antenna, imu, the four corners and, with optical=1, optical_sensor.
[[nodiscard]] Rig car_rig_from(const ScenarioParams& p);

/// Samples the motion like a logger would (sensor parameters from `p`) and records the truth
/// beside it over [0, duration].
[[nodiscard]] SimulationResult record(const ScenarioParams& p, const Motion& motion, const Rig& rig,
                                      double steering_ratio, double duration,
                                      std::map<std::string, ScalarValue> summary);

/// Speed and curvature of the CoG in a steady turn.
struct SteadyTurn {
  double speed;      ///< m/s
  double curvature;  ///< 1/m, signed (+ left)
};

/// The steady turn of the CoG whose point `p` runs at `speed` on a circle of signed `radius`.
[[nodiscard]] SteadyTurn steady_turn_for_point(const SingleTrack& vehicle, const Eigen::Vector2d& p,
                                               double speed, double radius);

/// Radius of point `p` when the CoG turns steadily on `cog_radius` with sideslip `beta` (rad):
/// sqrt((R sin b + x)^2 + (R cos b - y)^2), signed like the CoG radius.
[[nodiscard]] double steady_point_radius(double cog_radius, double beta, const Eigen::Vector2d& p);

[[nodiscard]] ScalarValue scalar(double value, std::string unit);

/// Throws UsageError unless `first` < `second`, naming both parameters.
void require_less(const ScenarioParams& p, double first, double second, std::string_view what);

/// The car scenarios: steady_circle, app_note, seed_paper, iso4138_constant_radius,
/// iso4138_constant_speed, iso7401_step_steer.
[[nodiscard]] std::vector<ScenarioEntry> car_scenarios();
/// un_r79_trailer.
[[nodiscard]] ScenarioEntry trailer_scenario();

}  // namespace mathchan::sim
