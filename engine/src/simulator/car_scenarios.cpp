#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "simulator/profile.hpp"
#include "simulator/scenario_support.hpp"

namespace mathchan::sim {

namespace {

/// A car on a prescribed path: straight running, a smooth curvature ramp into a circle of the
/// CoG, with the speed any smooth function of time; sideslip and steering follow the
/// single-track model's steady state at the current speed and curvature.
struct CircleRun {
  std::function<double(double)> speed;  ///< m/s of the CoG
  double curvature;                     ///< 1/m of the CoG on the circle, signed
  double straight_time;                 ///< s
  double ramp_time;                     ///< s
  double duration;                      ///< s
};

Motion circle_motion(const SingleTrack& vehicle, const CircleRun& run) {
  PrescribedPath path;
  const double t0 = run.straight_time;
  const double t1 = run.straight_time + run.ramp_time;
  const double k = run.curvature;
  auto curvature = [t0, t1, k](double t) { return smooth_ramp(t, t0, t1, 0.0, k); };
  auto speed = run.speed;
  path.speed = speed;
  path.curvature = curvature;
  path.sideslip = [vehicle, speed, curvature](double t) {
    return vehicle.steady_sideslip(speed(t), curvature(t));
  };
  path.steer = [vehicle, speed, curvature](double t) {
    return vehicle.steady_steer(speed(t), curvature(t));
  };
  path.initial_course = std::numbers::pi / 2.0;  // heading North
  return make_prescribed_motion(std::move(path), kMotionStart, run.duration, kMotionStep);
}

std::function<double(double)> constant(double value) {
  return [value](double) { return value; };
}

// Shortest curvature ramp: the steady sideslip follows the curvature, so a step would make the
// body's yaw rate an impulse no car can produce (thousands of deg/s in one sample).
constexpr double kMinRampTime = 0.2;  // s

/// The run at constant `speed` (m/s) into a circle of `curvature` (1/m) from the scenario's
/// `straight_time`, `ramp_time` and `duration`, checked; puts "circle_start" into `summary`.
CircleRun circle_run(const ScenarioParams& p, double speed, double curvature,
                     std::map<std::string, ScalarValue>& summary) {
  CircleRun run{constant(speed), curvature, p.non_negative("straight_time"),
                p.non_negative("ramp_time"), p.positive("duration")};
  if (run.ramp_time < kMinRampTime) {
    throw UsageError(fmt::format(
        "parameter 'ramp_time' of scenario '{}' must be at least {} s, got {}: a step into the "
        "circle would make the yaw rate an impulse; give a short ramp such as {}",
        p.scenario(), kMinRampTime, run.ramp_time, kMinRampTime));
  }
  require_less(p, run.straight_time + run.ramp_time, run.duration,
               "'straight_time' + 'ramp_time' must be shorter than 'duration'");
  summary["circle_start"] = scalar(run.straight_time + run.ramp_time, "s");
  return run;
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
    summary["radius_" + point.name] =
        scalar(steady_point_radius(radius, beta, point.position), "m");
  }
}

SimulationResult run_steady_circle(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double speed = p.positive("speed") * kKmh;
  std::map<std::string, ScalarValue> summary;
  const CircleRun run = circle_run(p, speed, p.turn_sign() / p.positive("radius"), summary);
  add_steady_summary(summary, vehicle, rig, speed, run.curvature);
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, run.duration,
                std::move(summary));
}

std::vector<ParamSpec> steady_circle_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 40.0, "radius of the CoG's circle"),
      number_param("speed", "km/h", 40.0, "constant speed of the CoG"),
      text_param("direction", "left", "'left' (anticlockwise) or 'right' (clockwise)"),
      number_param("straight_time", "s", 2.0, "straight running before the turn-in"),
      number_param("ramp_time", "s", 3.0,
                   "curvature ramp from straight to the circle (at least 0.2 s)"),
      number_param("duration", "s", 30.0, "length of the log"),
  };
  append(params, vehicle_params(SingleTrack{}));
  append(params, car_rig_params(CarRigDefaults{}));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

SimulationResult run_app_note(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  Rig rig = car_rig_from(p);
  const Eigen::Vector2d antenna = rig.at("antenna");
  const Eigen::Vector2d offset{p.number("poi_dx"), p.number("poi_dy")};
  rig.points.push_back({"poi", antenna + offset});
  if (p.flag("second_antenna")) rig.validation_antenna = "poi";
  const double radius = p.turn_sign() * p.positive("radius");
  const SteadyTurn turn =
      steady_turn_for_point(vehicle, antenna, p.positive("speed") * kKmh, radius);
  std::map<std::string, ScalarValue> summary;
  const CircleRun run = circle_run(p, turn.speed, turn.curvature, summary);
  summary["poi_distance"] = scalar(offset.norm(), "m");
  add_steady_summary(summary, vehicle, rig, turn.speed, turn.curvature);
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, run.duration,
                std::move(summary));
}

std::vector<ParamSpec> app_note_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 10.764, "radius of the rear reference antenna's circle"),
      number_param("speed", "km/h", 18.7, "constant speed of the reference antenna"),
      text_param("direction", "right", "'right' (clockwise, as in the app note) or 'left'"),
      number_param("straight_time", "s", 3.0, "straight running before the turn-in"),
      number_param("ramp_time", "s", 3.0,
                   "curvature ramp from straight to the circle (at least 0.2 s)"),
      number_param("duration", "s", 60.0, "length of the log"),
      number_param("poi_dx", "m", 3.79, "point of interest, forward of the reference antenna"),
      number_param("poi_dy", "m", 1.25, "point of interest, left of the reference antenna"),
      number_param("second_antenna", "", 1.0,
                   "1 logs the speed of a second antenna at the point of interest (Velocity_POI)"),
  };
  append(params, vehicle_params(SingleTrack{}));
  CarRigDefaults rig;
  rig.antenna_x = -1.9;
  append(params, car_rig_params(rig));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

SingleTrack seed_paper_car() {
  SingleTrack car;
  car.mass = 1340.0;
  car.yaw_inertia = 2000.0;
  car.lf = 1.102;
  car.lr = 1.360;
  return car;
}

SimulationResult run_seed_paper(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double speed = p.positive("speed") * kKmh;
  std::map<std::string, ScalarValue> summary;
  const CircleRun run = circle_run(p, speed, p.turn_sign() / p.positive("radius"), summary);
  add_steady_summary(summary, vehicle, rig, speed, run.curvature);
  if (!rig.optical.empty()) {
    const double kappa = run.curvature;
    const double beta = vehicle.steady_sideslip(speed, kappa);
    const Eigen::Vector2d c = rig.at(rig.optical);
    const double r = speed * kappa;
    summary["sideslip_optical_sensor"] = scalar(
        std::atan2(speed * std::sin(beta) + r * c.x(), speed * std::cos(beta) - r * c.y()) * kDeg,
        "deg");
  }
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, run.duration,
                std::move(summary));
}

std::vector<ParamSpec> seed_paper_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 60.0, "radius of the CoG's circle"),
      number_param("speed", "km/h", 50.0, "constant speed of the CoG"),
      text_param("direction", "left", "'left' (as in the paper) or 'right'"),
      number_param("straight_time", "s", 10.0, "straight running before the turn-in"),
      number_param("ramp_time", "s", 3.0,
                   "curvature ramp from straight to the circle (at least 0.2 s)"),
      number_param("duration", "s", 45.0, "length of the log"),
  };
  append(params, vehicle_params(seed_paper_car()));
  CarRigDefaults rig;
  rig.antenna_x = -0.3;
  rig.imu_x = -0.4;
  rig.imu_y = 0.0;
  rig.optical = true;
  rig.optical_x = 1.6;
  rig.optical_y = -0.85;
  rig.body_front = 1.95;
  rig.body_rear = -2.06;
  rig.body_half_width = 0.85;
  append(params, car_rig_params(rig));
  SensorDefaults sensors;
  sensors.dual_antenna = false;
  append(params, sensor_params(sensors));
  return params;
}

SimulationResult run_iso4138(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double v0 = p.positive("start_speed") * kKmh;
  const double v1 = p.positive("end_speed") * kKmh;
  require_less(p, v0, v1, "'start_speed' must be lower than 'end_speed'");
  const double straight = p.non_negative("straight_time");
  const double ramp = p.non_negative("ramp_time");
  const double rise_start = straight + ramp + p.non_negative("hold_time");
  const double rise_end = rise_start + p.positive("rise_time");
  const double duration = rise_end + p.non_negative("end_hold_time");
  CircleRun run{[v0, v1, rise_start, rise_end](double t) {
                  return smooth_ramp(t, rise_start, rise_end, v0, v1);
                },
                p.turn_sign() / p.positive("radius"), straight, ramp, duration};
  const double length = vehicle.wheelbase();
  std::map<std::string, ScalarValue> summary;
  summary["rise_start"] = scalar(rise_start, "s");
  summary["rise_end"] = scalar(rise_end, "s");
  summary["lateral_acceleration_start"] = scalar(v0 * v0 * std::abs(run.curvature), "m/s^2");
  summary["lateral_acceleration_end"] = scalar(v1 * v1 * std::abs(run.curvature), "m/s^2");
  summary["understeer_gradient"] = scalar(vehicle.understeer_gradient() * kDeg, "deg/(m/s^2)");
  summary["steering_wheel_angle_gradient"] =
      scalar(vehicle.understeer_gradient() * vehicle.steering_ratio * kDeg, "deg/(m/s^2)");
  summary["sideslip_gradient"] =
      scalar(-vehicle.mass * vehicle.lf / (vehicle.cr * length) * kDeg, "deg/(m/s^2)");
  summary["ackermann_steering_wheel_angle"] =
      scalar(length * std::abs(run.curvature) * vehicle.steering_ratio * kDeg, "deg");
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, duration,
                std::move(summary));
}

std::vector<ParamSpec> iso4138_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 100.0, "radius of the CoG's circle"),
      text_param("direction", "left", "'left' or 'right'"),
      number_param("start_speed", "km/h", 20.0, "speed of the turn-in and the first hold"),
      number_param("end_speed", "km/h", 85.0, "speed at the end of the rise"),
      number_param("straight_time", "s", 2.0, "straight running before the turn-in"),
      number_param("ramp_time", "s", 4.0, "curvature ramp from straight to the circle"),
      number_param("hold_time", "s", 5.0, "steady circle at start_speed before the rise"),
      number_param("rise_time", "s", 120.0, "slow, smooth speed rise from start to end speed"),
      number_param("end_hold_time", "s", 5.0, "steady circle at end_speed after the rise"),
  };
  append(params, vehicle_params(SingleTrack{}));
  append(params, car_rig_params(CarRigDefaults{}));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

SimulationResult run_iso7401(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double speed = p.positive("speed") * kKmh;
  const double sign = p.turn_sign();
  double wheel = p.non_negative("steering_wheel_angle") / kDeg;
  if (wheel == 0.0) {
    const double ay = p.positive("lateral_acceleration");
    wheel = ay / (speed * vehicle.yaw_rate_gain(speed)) * vehicle.steering_ratio;
  }
  const double steer_time = p.non_negative("steer_time");
  const double ramp = p.non_negative("steer_ramp_time");
  const double duration = p.positive("duration");
  require_less(p, steer_time + ramp, duration,
               "'steer_time' + 'steer_ramp_time' must be shorter than 'duration'");
  const double delta = sign * wheel / vehicle.steering_ratio;
  auto steer = [delta, steer_time, ramp](double t) {
    if (t <= steer_time) return 0.0;
    if (ramp <= 0.0 || t >= steer_time + ramp) return delta;
    return delta * (t - steer_time) / ramp;
  };
  const Motion motion = make_single_track_motion(
      vehicle, constant(speed), steer, std::numbers::pi / 2.0, kMotionStart, duration, kMotionStep);
  const double r_ss = vehicle.yaw_rate_gain(speed) * delta;
  std::map<std::string, ScalarValue> summary;
  summary["steering_wheel_angle"] = scalar(sign * wheel * kDeg, "deg");
  summary["steer_50_percent_time"] = scalar(steer_time + ramp / 2.0, "s");
  summary["yaw_rate_ss"] = scalar(r_ss * kDeg, "deg/s");
  summary["sideslip_ss"] = scalar(vehicle.steady_sideslip(speed, r_ss / speed) * kDeg, "deg");
  summary["lateral_acceleration_ss"] = scalar(speed * r_ss, "m/s^2");
  summary["yaw_rate_gain"] = scalar(vehicle.yaw_rate_gain(speed) / vehicle.steering_ratio, "1/s");
  return record(p, motion, rig, vehicle.steering_ratio, duration, std::move(summary));
}

std::vector<ParamSpec> iso7401_params() {
  std::vector<ParamSpec> params{
      number_param("speed", "km/h", 80.0, "constant speed"),
      number_param("lateral_acceleration", "m/s^2", 4.0,
                   "steady lateral acceleration the steer amplitude is chosen for"),
      number_param("steering_wheel_angle", "deg", 0.0,
                   "steer amplitude; 0 = the one giving 'lateral_acceleration'"),
      text_param("direction", "left", "'left' or 'right'"),
      number_param("steer_time", "s", 1.0, "straight running before the steer input starts"),
      number_param("steer_ramp_time", "s", 0.15, "linear steer ramp (0 = an ideal step)"),
      number_param("duration", "s", 6.0, "length of the log"),
  };
  append(params, vehicle_params(SingleTrack{}));
  append(params, car_rig_params(CarRigDefaults{}));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

}  // namespace

std::vector<ScenarioEntry> car_scenarios() {
  std::vector<ScenarioEntry> table;
  table.push_back({{"steady_circle",
                    "Drive straight, turn in smoothly and hold a steady circle at constant speed",
                    steady_circle_params()},
                   run_steady_circle});
  table.push_back({{"app_note",
                    "Circle clockwise with a rear reference antenna and a point of interest at "
                    "the front corner, as in the radius-of-turn app note",
                    app_note_params()},
                   run_app_note});
  table.push_back({{"seed_paper",
                    "Run straight, then a steady left turn at 50 km/h with an optical sensor, as "
                    "in the one-antenna sideslip paper",
                    seed_paper_params()},
                   run_seed_paper});
  table.push_back(
      {{"iso4138_constant_radius",
        "Hold a constant-radius circle while the speed rises slowly (ISO 4138)", iso4138_params()},
       run_iso4138});
  table.push_back({{"iso7401_step_steer",
                    "Apply a steering step at constant speed (ISO 7401), single-track dynamics",
                    iso7401_params()},
                   run_iso7401});
  return table;
}

}  // namespace mathchan::sim
