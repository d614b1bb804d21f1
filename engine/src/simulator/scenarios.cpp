#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "mathchan/simulator.hpp"
#include "simulator/ground_truth.hpp"
#include "simulator/motion.hpp"
#include "simulator/profile.hpp"
#include "simulator/rig.hpp"
#include "simulator/scenario_params.hpp"
#include "simulator/sensor_suite.hpp"
#include "simulator/single_track.hpp"

namespace mathchan {

namespace {

using sim::BodyPoint;
using sim::Motion;
using sim::Rig;
using sim::ScenarioParams;
using sim::SensorSuite;
using sim::SingleTrack;

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kKmh = 1.0 / 3.6;
constexpr double kStart = -2.0;  // s: motion is integrated from here so latency looks back

ParamSpec number(std::string name, std::string unit, double value, std::string description) {
  return {std::move(name), std::move(unit), value, std::move(description)};
}

ParamSpec text(std::string name, std::string value, std::string description) {
  return {std::move(name), "", std::move(value), std::move(description)};
}

void append(std::vector<ParamSpec>& to, const std::vector<ParamSpec>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

/// Defaults of the sensor parameters that differ between scenarios.
struct SensorDefaults {
  double rate = 100.0;
  bool dual_antenna = true;
};

std::vector<ParamSpec> sensor_params(const SensorDefaults& d) {
  const SensorSuite s;
  return {
      number("seed", "", 1.0, "seed of every noise source; the same seed gives the same log"),
      number("rate", "Hz", d.rate, "log rate of every channel (VBOX: 10, 20 or 100)"),
      number("utc_start", "s", 43200.0, "UTC time of day of the first sample"),
      number("latitude", "deg", s.latitude, "latitude of the origin, North positive"),
      number("longitude", "deg", s.longitude, "longitude of the origin, East positive"),
      number("height", "m", s.height, "antenna height"),
      number("satellites", "", s.satellites, "satellites in view (0 is logged in a dropout)"),
      number("gps_latency", "s", s.gps_latency, "GPS outputs show the motion this long ago"),
      number("gps_velocity_noise", "m/s", s.gps_velocity_noise,
             "noise of each horizontal velocity component (heading noise is about this / speed)"),
      number("gps_position_noise", "m", s.gps_position_noise,
             "noise of each horizontal position component"),
      number("gps_height_noise", "m", s.gps_height_noise, "noise of the height"),
      number("gps_dropouts", "", s.gps_dropouts, "number of GPS dropouts (sats 0)"),
      number("gps_dropout_duration", "s", s.gps_dropout_duration, "length of each dropout"),
      number("dual_antenna", "", d.dual_antenna ? 1.0 : 0.0,
             "1 logs True_Head and Slip_Angle from a dual-antenna baseline along body x"),
      number("dual_heading_noise", "deg", s.dual_heading_noise, "noise of True_Head"),
      number("imu_yaw_bias", "deg/s", s.imu_yaw_bias, "bias added to the logged YawRate"),
      number("imu_yaw_scale_error", "", s.imu_yaw_scale_error,
             "scale error of the yaw rate (0.01 = 1 % too large)"),
      number("imu_yaw_noise", "deg/s", s.imu_yaw_noise, "noise of the yaw rate per sample"),
      number("imu_accel_bias", "g", s.imu_accel_bias, "bias of X_Accel and Y_Accel"),
      number("imu_accel_noise", "g", s.imu_accel_noise, "noise of X_Accel and Y_Accel"),
      number("optical_noise", "km/h", s.optical_noise, "noise of V_L and V_Q"),
      number("steering_noise", "deg", s.steering_noise, "noise of the steering-wheel angle"),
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
      number("mass", "kg", d.mass, "vehicle mass"),
      number("yaw_inertia", "kg*m^2", d.yaw_inertia, "yaw moment of inertia"),
      number("lf", "m", d.lf, "CoG to front axle"),
      number("lr", "m", d.lr, "CoG to rear axle"),
      number("cf", "N/rad", d.cf, "front axle cornering stiffness"),
      number("cr", "N/rad", d.cr, "rear axle cornering stiffness"),
      number("steering_ratio", "", d.steering_ratio, "steering-wheel angle / road-wheel angle"),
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

/// Where the sensors of a car sit, from the CoG (x forward, y left).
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

std::vector<ParamSpec> car_rig_params(const CarRigDefaults& d) {
  return {
      number("antenna_x", "m", d.antenna_x, "primary GPS antenna, forward of the CoG"),
      number("antenna_y", "m", d.antenna_y, "primary GPS antenna, left of the CoG"),
      number("imu_x", "m", d.imu_x, "IMU, forward of the CoG"),
      number("imu_y", "m", d.imu_y, "IMU, left of the CoG"),
      number("optical", "", d.optical ? 1.0 : 0.0, "1 logs an optical sensor's V_L and V_Q"),
      number("optical_x", "m", d.optical_x, "optical sensor, forward of the CoG"),
      number("optical_y", "m", d.optical_y, "optical sensor, left of the CoG"),
      number("body_front", "m", d.body_front, "front corners, forward of the CoG"),
      number("body_rear", "m", d.body_rear, "rear corners, forward of the CoG (negative)"),
      number("body_half_width", "m", d.body_half_width, "corners, left/right of the centre line"),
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

double grid_step(double rate) {
  const double per_sample = std::ceil(1000.0 / rate - 1e-9);
  return 1.0 / (rate * per_sample);
}

double checked_rate(const ScenarioParams& p) {
  const double rate = p.positive("rate");
  if (rate > 1000.0) {
    throw UsageError(fmt::format(
        "parameter 'rate' of scenario '{}' must be at most 1000 Hz, got {}", p.scenario(), rate));
  }
  return rate;
}

/// Samples the motion like a logger would and records the truth beside it.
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

struct SteadyPoint {
  double speed;      ///< m/s at the CoG
  double curvature;  ///< 1/m of the CoG path, signed
};

/// The steady turn of the CoG whose point `p` runs at `speed` on a circle of signed `radius`.
[[maybe_unused]] SteadyPoint steady_turn_for_point(const SingleTrack& vehicle,
                                                   const Eigen::Vector2d& p, double speed,
                                                   double radius) {
  SteadyPoint s{speed, 1.0 / radius};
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

/// Radius of point `p` for a steady turn of the CoG (closed form, DOMAIN section 4).
double steady_point_radius(double cog_radius, double beta, const Eigen::Vector2d& p) {
  return std::hypot(cog_radius * std::sin(beta) + p.x(), cog_radius * std::cos(beta) - p.y());
}

ScalarValue scalar(double value, std::string unit) { return {value, std::move(unit)}; }

struct CircleRun {
  double speed;          ///< m/s of the CoG
  double curvature;      ///< 1/m of the CoG on the circle, signed
  double straight_time;  ///< s
  double ramp_time;      ///< s
  double duration;       ///< s
};

/// Straight running, a smooth curvature ramp, then a steady circle, at constant speed.
Motion circle_motion(const SingleTrack& vehicle, const CircleRun& run) {
  sim::PrescribedPath path;
  const double v = run.speed;
  const double t0 = run.straight_time;
  const double t1 = run.straight_time + run.ramp_time;
  const double k = run.curvature;
  auto curvature = [t0, t1, k](double t) { return sim::smooth_ramp(t, t0, t1, 0.0, k); };
  path.speed = [v](double) { return v; };
  path.curvature = curvature;
  path.sideslip = [vehicle, v, curvature](double t) {
    return vehicle.steady_sideslip(v, curvature(t));
  };
  path.steer = [vehicle, v, curvature](double t) { return vehicle.steady_steer(v, curvature(t)); };
  path.initial_course = std::numbers::pi / 2.0;  // heading North
  return sim::make_prescribed_motion(std::move(path), kStart, run.duration, grid_step(1000.0));
}

void add_steady_summary(std::map<std::string, ScalarValue>& summary, const SingleTrack& vehicle,
                        const Rig& rig, double speed, double curvature) {
  const double beta = vehicle.steady_sideslip(speed, curvature);
  const double radius = 1.0 / curvature;
  const double r = speed * curvature;
  summary["speed_cog"] = scalar(speed, "m/s");
  summary["sideslip_cog"] = scalar(beta * kDeg, "deg");
  summary["yaw_rate"] = scalar(r * kDeg, "deg/s");
  summary["lateral_acceleration"] = scalar(speed * r, "m/s^2");
  summary["steering_wheel_angle"] =
      scalar(vehicle.steady_steer(speed, curvature) * vehicle.steering_ratio * kDeg, "deg");
  for (const auto& point : rig.points) {
    const double d = steady_point_radius(radius, beta, point.position);
    summary["radius_" + point.name] = scalar(std::copysign(d, curvature), "m");
  }
}

SimulationResult run_steady_circle(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  CircleRun run{p.positive("speed") * kKmh, p.turn_sign() / p.positive("radius"),
                p.non_negative("straight_time"), p.non_negative("ramp_time"),
                p.positive("duration")};
  if (run.straight_time + run.ramp_time >= run.duration) {
    throw UsageError(
        fmt::format("scenario '{}': 'straight_time' + 'ramp_time' must be shorter than 'duration'",
                    p.scenario()));
  }
  std::map<std::string, ScalarValue> summary;
  summary["circle_start"] = scalar(run.straight_time + run.ramp_time, "s");
  add_steady_summary(summary, vehicle, rig, run.speed, run.curvature);
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, run.duration,
                std::move(summary));
}

std::vector<ParamSpec> steady_circle_params() {
  std::vector<ParamSpec> params{
      number("radius", "m", 40.0, "radius of the CoG's circle"),
      number("speed", "km/h", 40.0, "constant speed of the CoG"),
      text("direction", "left", "'left' (anticlockwise) or 'right' (clockwise)"),
      number("straight_time", "s", 2.0, "straight running before the turn-in"),
      number("ramp_time", "s", 3.0, "curvature ramp from straight to the circle (0 = a step)"),
      number("duration", "s", 30.0, "length of the log"),
  };
  append(params, vehicle_params(SingleTrack{}));
  append(params, car_rig_params(CarRigDefaults{}));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

struct ScenarioEntry {
  ScenarioInfo info;
  std::function<SimulationResult(const ScenarioParams&)> run;
};

std::vector<ScenarioEntry> scenario_table() {
  std::vector<ScenarioEntry> table;
  table.push_back({{"steady_circle",
                    "Drive straight, turn in smoothly and hold a steady circle at constant speed",
                    steady_circle_params()},
                   run_steady_circle});
  return table;
}

std::vector<std::string> scenario_names(const std::vector<ScenarioEntry>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.push_back(entry.info.name);
  return names;
}

}  // namespace

std::vector<ScenarioInfo> simulator_scenarios() {
  std::vector<ScenarioInfo> out;
  for (auto& entry : scenario_table()) out.push_back(std::move(entry.info));
  return out;
}

SimulationResult simulate(std::string_view scenario,
                          const std::map<std::string, ParamValue, std::less<>>& params) {
  const std::vector<ScenarioEntry> table = scenario_table();
  for (const auto& entry : table) {
    if (entry.info.name == scenario) {
      const ScenarioParams p(entry.info.name, entry.info.params, params);
      return entry.run(p);
    }
  }
  throw UsageError(fmt::format("unknown scenario '{}'{}; 'mathchan simulate --list' shows them",
                               scenario,
                               did_you_mean(nearest_names(scenario, scenario_names(table)))));
}

}  // namespace mathchan
