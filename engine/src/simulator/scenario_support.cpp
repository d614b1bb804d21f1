#include "simulator/scenario_support.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "simulator/ground_truth.hpp"

namespace mathchan::sim {

ParamSpec number_param(std::string name, std::string unit, double value, std::string description) {
  return {std::move(name), std::move(unit), value, std::move(description)};
}

ParamSpec text_param(std::string name, std::string value, std::string description) {
  return {std::move(name), "", std::move(value), std::move(description)};
}

void append(std::vector<ParamSpec>& to, const std::vector<ParamSpec>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

std::vector<ParamSpec> sensor_params(const SensorDefaults& d) {
  const SensorSuite s;
  return {
      number_param("seed", "", 1.0, "seed of every noise source; the same seed gives the same log"),
      number_param("rate", "Hz", d.rate, "log rate of every channel (VBOX: 10, 20 or 100)"),
      number_param("utc_start", "s", 43200.0, "UTC time of day of the first sample"),
      number_param("latitude", "deg", s.latitude, "latitude of the origin, North positive"),
      number_param("longitude", "deg", s.longitude, "longitude of the origin, East positive"),
      number_param("height", "m", s.height, "antenna height"),
      number_param("satellites", "", s.satellites, "satellites in view (0 is logged in a dropout)"),
      number_param("gps_latency", "s", s.gps_latency, "GPS outputs show the motion this long ago"),
      number_param(
          "gps_velocity_noise", "m/s", s.gps_velocity_noise,
          "noise of each horizontal velocity component (heading noise is about this / speed)"),
      number_param("gps_position_noise", "m", s.gps_position_noise,
                   "noise of each horizontal position component"),
      number_param("gps_height_noise", "m", s.gps_height_noise, "noise of the height"),
      number_param("gps_dropouts", "", s.gps_dropouts, "number of GPS dropouts (sats 0)"),
      number_param("gps_dropout_duration", "s", s.gps_dropout_duration, "length of each dropout"),
      number_param("dual_antenna", "", d.dual_antenna ? 1.0 : 0.0,
                   "1 logs True_Head and Slip_Angle from a dual-antenna baseline along body x"),
      number_param("dual_heading_noise", "deg", s.dual_heading_noise, "noise of True_Head"),
      number_param("imu_yaw_bias", "deg/s", s.imu_yaw_bias, "bias added to the logged YawRate"),
      number_param("imu_yaw_scale_error", "", s.imu_yaw_scale_error,
                   "scale error of the yaw rate (0.01 = 1 % too large)"),
      number_param("imu_yaw_noise", "deg/s", s.imu_yaw_noise, "noise of the yaw rate per sample"),
      number_param("imu_accel_bias", "g", s.imu_accel_bias, "bias of X_Accel and Y_Accel"),
      number_param("imu_accel_noise", "g", s.imu_accel_noise, "noise of X_Accel and Y_Accel"),
      number_param("optical_noise", "km/h", s.optical_noise, "noise of V_L and V_Q"),
      number_param("steering_noise", "deg", s.steering_noise, "noise of the steering-wheel angle"),
  };
}

SensorSuite sensors_from(const ScenarioParams& p) {
  SensorSuite s;
  const double seed = p.non_negative("seed");
  if (seed != std::floor(seed) || seed > 9.0e15) {
    throw UsageError(fmt::format("parameter 'seed' of scenario '{}' must be a whole number, got {}",
                                 p.scenario(), seed));
  }
  s.seed = static_cast<std::uint64_t>(seed);
  s.latitude = p.number("latitude");
  s.longitude = p.number("longitude");
  if (std::abs(s.latitude) > 85.0 || std::abs(s.longitude) > 180.0) {
    throw UsageError(fmt::format(
        "parameters 'latitude' and 'longitude' of scenario '{}' must be within +-85 and +-180 deg",
        p.scenario()));
  }
  s.height = p.number("height");
  s.satellites = p.positive("satellites");
  s.gps_latency = p.non_negative("gps_latency");
  if (s.gps_latency > 1.0) {
    throw UsageError(
        fmt::format("parameter 'gps_latency' of scenario '{}' must be at most 1 s", p.scenario()));
  }
  s.gps_velocity_noise = p.non_negative("gps_velocity_noise");
  s.gps_position_noise = p.non_negative("gps_position_noise");
  s.gps_height_noise = p.non_negative("gps_height_noise");
  s.gps_dropouts = p.non_negative("gps_dropouts");
  s.gps_dropout_duration = p.non_negative("gps_dropout_duration");
  s.dual_heading_noise = p.non_negative("dual_heading_noise");
  s.imu_yaw_bias = p.number("imu_yaw_bias");
  s.imu_yaw_scale_error = p.number("imu_yaw_scale_error");
  s.imu_yaw_noise = p.non_negative("imu_yaw_noise");
  s.imu_accel_bias = p.number("imu_accel_bias");
  s.imu_accel_noise = p.non_negative("imu_accel_noise");
  s.optical_noise = p.non_negative("optical_noise");
  s.steering_noise = p.non_negative("steering_noise");
  return s;
}

std::vector<ParamSpec> vehicle_params(const SingleTrack& d) {
  return {
      number_param("mass", "kg", d.mass, "vehicle mass"),
      number_param("yaw_inertia", "kg*m^2", d.yaw_inertia, "yaw moment of inertia"),
      number_param("lf", "m", d.lf, "CoG to front axle"),
      number_param("lr", "m", d.lr, "CoG to rear axle"),
      number_param("cf", "N/rad", d.cf, "front axle cornering stiffness"),
      number_param("cr", "N/rad", d.cr, "rear axle cornering stiffness"),
      number_param("steering_ratio", "", d.steering_ratio,
                   "steering-wheel angle / road-wheel angle"),
  };
}

SingleTrack vehicle_from(const ScenarioParams& p) {
  SingleTrack v;
  v.mass = p.positive("mass");
  v.yaw_inertia = p.positive("yaw_inertia");
  v.lf = p.positive("lf");
  v.lr = p.positive("lr");
  v.cf = p.positive("cf");
  v.cr = p.positive("cr");
  v.steering_ratio = p.positive("steering_ratio");
  return v;
}

std::vector<ParamSpec> car_rig_params(const CarRigDefaults& d) {
  return {
      number_param("antenna_x", "m", d.antenna_x, "primary GPS antenna, forward of the CoG"),
      number_param("antenna_y", "m", d.antenna_y, "primary GPS antenna, left of the CoG"),
      number_param("imu_x", "m", d.imu_x, "IMU, forward of the CoG"),
      number_param("imu_y", "m", d.imu_y, "IMU, left of the CoG"),
      number_param("optical", "", d.optical ? 1.0 : 0.0, "1 logs an optical sensor's V_L and V_Q"),
      number_param("optical_x", "m", d.optical_x, "optical sensor, forward of the CoG"),
      number_param("optical_y", "m", d.optical_y, "optical sensor, left of the CoG"),
      number_param("body_front", "m", d.body_front, "front corners, forward of the CoG"),
      number_param("body_rear", "m", d.body_rear, "rear corners, forward of the CoG (negative)"),
      number_param("body_half_width", "m", d.body_half_width,
                   "corners, left/right of the centre line"),
  };
}

Rig car_rig_from(const ScenarioParams& p) {
  Rig rig;
  const double front = p.number("body_front");
  const double rear = p.number("body_rear");
  const double half = p.positive("body_half_width");
  if (!(front > rear)) {
    throw UsageError(fmt::format(
        "parameter 'body_front' of scenario '{}' must be greater than 'body_rear'", p.scenario()));
  }
  rig.points = {
      {"cog", {0.0, 0.0}},
      {"antenna", {p.number("antenna_x"), p.number("antenna_y")}},
      {"imu", {p.number("imu_x"), p.number("imu_y")}},
      {"front_left_corner", {front, half}},
      {"front_right_corner", {front, -half}},
      {"rear_left_corner", {rear, half}},
      {"rear_right_corner", {rear, -half}},
  };
  rig.dual_antenna = p.flag("dual_antenna");
  if (p.flag("optical")) {
    rig.points.push_back({"optical_sensor", {p.number("optical_x"), p.number("optical_y")}});
    rig.optical = "optical_sensor";
  }
  return rig;
}

namespace {

double checked_rate(const ScenarioParams& p) {
  const double rate = p.positive("rate");
  if (rate > 1000.0) {
    throw UsageError(fmt::format(
        "parameter 'rate' of scenario '{}' must be at most 1000 Hz, got {}", p.scenario(), rate));
  }
  return rate;
}

}  // namespace

SimulationResult record(const ScenarioParams& p, const Motion& motion, const Rig& rig,
                        double steering_ratio, double duration,
                        std::map<std::string, ScalarValue> summary) {
  const double rate = checked_rate(p);
  const SensorSuite sensors = sensors_from(p);
  const auto count = static_cast<std::size_t>(std::floor(duration * rate + 1e-9)) + 1;
  if (count > 2'000'000) {
    throw UsageError(fmt::format(
        "scenario '{}' would log {} samples; lower 'rate' or the durations (at most 2000000)",
        p.scenario(), count));
  }
  std::vector<double> seconds(count);
  for (std::size_t i = 0; i < count; ++i) seconds[i] = static_cast<double>(i) / rate;
  const TimeBasePtr time =
      TimeBase::create(std::move(seconds), p.number("utc_start"), "simulated log");

  std::vector<double> gps_valid;
  SimulationResult result;
  result.log = sim::record_log(motion, rig, sensors, steering_ratio, time, gps_valid);
  result.truth = sim::record_truth(motion, rig, steering_ratio, time, gps_valid);
  result.summary = std::move(summary);

  FileMetadata& meta = result.log.metadata();
  meta.comments = {
      "Simulated by mathchan",
      fmt::format("Scenario : {}", p.scenario()),
      fmt::format("Log Rate (Hz) : {:.2f}", rate),
  };
  for (const auto& point : rig.points) {
    meta.comments.push_back(fmt::format("Point {} (x forward, y left from CoG, m) : {} {}",
                                        point.name, point.position.x(), point.position.y()));
  }
  for (const auto& [name, value] : p.values()) {
    meta.comments.push_back(fmt::format("Parameter {} : {}", name, to_string(value)));
  }
  meta.attributes["scenario"] = p.scenario();
  result.truth.metadata().attributes["scenario"] = p.scenario();
  return result;
}

SteadyTurn steady_turn_for_point(const SingleTrack& vehicle, const Eigen::Vector2d& p, double speed,
                                 double radius) {
  SteadyTurn s{speed, 1.0 / radius};
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double beta = vehicle.steady_sideslip(s.speed, s.curvature);
    const double r = s.speed * s.curvature;
    const Eigen::Vector2d v{s.speed * std::cos(beta) - r * p.y(),
                            s.speed * std::sin(beta) + r * p.x()};
    const double point_speed = v.norm();
    const double point_radius = point_speed / r;
    const double next_curvature = s.curvature * point_radius / radius;
    const double next_speed = s.speed * speed / point_speed;
    const bool done = std::abs(next_curvature - s.curvature) < 1e-15 * std::abs(s.curvature) &&
                      std::abs(next_speed - s.speed) < 1e-13 * s.speed;
    s = {next_speed, next_curvature};
    if (done) break;
  }
  return s;
}

double steady_point_radius(double cog_radius, double beta, const Eigen::Vector2d& p) {
  return std::copysign(
      std::hypot(cog_radius * std::sin(beta) + p.x(), cog_radius * std::cos(beta) - p.y()),
      cog_radius);
}

ScalarValue scalar(double value, std::string unit) { return {value, std::move(unit)}; }

void require_less(const ScenarioParams& p, double first, double second, std::string_view what) {
  if (!(first < second)) {
    throw UsageError(fmt::format("scenario '{}': {}", p.scenario(), what));
  }
}

}  // namespace mathchan::sim
