#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "simulator/profile.hpp"
#include "simulator/scenario_support.hpp"

namespace mathchan::sim {

namespace {

/// A car on a prescribed path: straight running, a smooth ramp into a turn of the CoG, with the
/// speed and the turn's curvature any smooth functions of time; sideslip and steering follow
/// the single-track model's steady state at the current speed and curvature.
struct CircleRun {
  std::function<double(double)> speed;      ///< m/s of the CoG
  std::function<double(double)> curvature;  ///< 1/m of the CoG after the turn-in, signed
  double straight_time;                     ///< s
  double ramp_time;                         ///< s
  double duration;                          ///< s
};

Motion circle_motion(const SingleTrack& vehicle, const CircleRun& run) {
  PrescribedPath path;
  const double t0 = run.straight_time;
  const double t1 = run.straight_time + run.ramp_time;
  auto curvature = [t0, t1, turn = run.curvature](double t) {
    return smooth_ramp(t, t0, t1, 0.0, 1.0) * turn(t);
  };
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

/// The scenario's `ramp_time` (s), checked.
double ramp_time(const ScenarioParams& p) {
  const double ramp = p.non_negative("ramp_time");
  if (ramp < kMinRampTime) {
    throw UsageError(fmt::format(
        "parameter 'ramp_time' of scenario '{}' must be at least {} s, got {}: a step into the "
        "circle would make the yaw rate an impulse; give a short ramp such as {}",
        p.scenario(), kMinRampTime, ramp, kMinRampTime));
  }
  return ramp;
}

/// The run at constant `speed` (m/s) into a circle of `curvature` (1/m) from the scenario's
/// `straight_time`, `ramp_time` and `duration`, checked; puts "circle_start" into `summary`.
CircleRun circle_run(const ScenarioParams& p, double speed, double curvature,
                     std::map<std::string, ScalarValue>& summary) {
  CircleRun run{constant(speed), constant(curvature), p.non_negative("straight_time"), ramp_time(p),
                p.positive("duration")};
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
  const double curvature = p.turn_sign() / p.positive("radius");
  const CircleRun run = circle_run(p, speed, curvature, summary);
  add_steady_summary(summary, vehicle, rig, speed, curvature);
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
  const double kappa = p.turn_sign() / p.positive("radius");
  const CircleRun run = circle_run(p, speed, kappa, summary);
  add_steady_summary(summary, vehicle, rig, speed, kappa);
  if (!rig.optical.empty()) {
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

/// Timing of an ISO 4138 run: straight running, the turn-in ramp, a hold, a slow smooth rise
/// (of the speed or of the curvature) and an end hold.
struct RiseTiming {
  double straight_time;  ///< s
  double ramp_time;      ///< s
  double rise_start;     ///< s
  double rise_end;       ///< s
  double duration;       ///< s
};

/// The scenario's ISO 4138 timing, checked; puts "rise_start" and "rise_end" into `summary`.
RiseTiming rise_timing(const ScenarioParams& p, std::map<std::string, ScalarValue>& summary) {
  RiseTiming timing{};
  timing.straight_time = p.non_negative("straight_time");
  timing.ramp_time = ramp_time(p);
  timing.rise_start = timing.straight_time + timing.ramp_time + p.non_negative("hold_time");
  timing.rise_end = timing.rise_start + p.positive("rise_time");
  timing.duration = timing.rise_end + p.non_negative("end_hold_time");
  summary["rise_start"] = scalar(timing.rise_start, "s");
  summary["rise_end"] = scalar(timing.rise_end, "s");
  return timing;
}

std::vector<ParamSpec> rise_timing_params(const std::string& start, const std::string& end,
                                          const std::string& rising) {
  return {
      number_param("straight_time", "s", 2.0, "straight running before the turn-in"),
      number_param("ramp_time", "s", 4.0,
                   "curvature ramp from straight into the turn (at least 0.2 s)"),
      number_param("hold_time", "s", 5.0, "steady circle at " + start + " before the rise"),
      number_param("rise_time", "s", 120.0,
                   "slow, smooth rise of the " + rising + " from " + start + " to " + end),
      number_param("end_hold_time", "s", 5.0, "steady circle at " + end + " after the rise"),
  };
}

/// The single-track model's ISO 4138 gradients against a_y (deg/(m/s^2)) into `summary`, for a
/// run whose CoG curvature changes with a_y by `curvature_gradient` (1/m per m/s^2: 0 on a
/// constant radius, 1/V^2 at constant speed), from delta = L kappa + K a_y and
/// beta = l_r kappa - m l_f a_y / (C_r L).
void add_gradient_summary(std::map<std::string, ScalarValue>& summary, const SingleTrack& vehicle,
                          double curvature_gradient) {
  const double length = vehicle.wheelbase();
  const double k = vehicle.understeer_gradient();
  const double ackermann = length * curvature_gradient;
  const std::string unit = "deg/(m/s^2)";
  summary["understeer_gradient"] = scalar(k * kDeg, unit);
  summary["ackermann_gradient"] = scalar(ackermann * kDeg, unit);
  summary["steering_wheel_angle_gradient"] =
      scalar((ackermann + k) * vehicle.steering_ratio * kDeg, unit);
  summary["sideslip_gradient"] = scalar(
      (vehicle.lr * curvature_gradient - vehicle.mass * vehicle.lf / (vehicle.cr * length)) * kDeg,
      unit);
}

SimulationResult run_iso4138(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double v0 = p.positive("start_speed") * kKmh;
  const double v1 = p.positive("end_speed") * kKmh;
  require_less(p, v0, v1, "'start_speed' must be lower than 'end_speed'");
  std::map<std::string, ScalarValue> summary;
  const RiseTiming timing = rise_timing(p, summary);
  const double curvature = p.turn_sign() / p.positive("radius");
  const CircleRun run{[v0, v1, timing](double t) {
                        return smooth_ramp(t, timing.rise_start, timing.rise_end, v0, v1);
                      },
                      constant(curvature), timing.straight_time, timing.ramp_time, timing.duration};
  const double length = vehicle.wheelbase();
  summary["lateral_acceleration_start"] = scalar(v0 * v0 * std::abs(curvature), "m/s^2");
  summary["lateral_acceleration_end"] = scalar(v1 * v1 * std::abs(curvature), "m/s^2");
  add_gradient_summary(summary, vehicle, 0.0);
  summary["ackermann_steering_wheel_angle"] =
      scalar(length * std::abs(curvature) * vehicle.steering_ratio * kDeg, "deg");
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, timing.duration,
                std::move(summary));
}

std::vector<ParamSpec> iso4138_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 100.0, "radius of the CoG's circle"),
      text_param("direction", "left", "'left' or 'right'"),
      number_param("start_speed", "km/h", 20.0, "speed of the turn-in and the first hold"),
      number_param("end_speed", "km/h", 85.0, "speed at the end of the rise"),
  };
  append(params, rise_timing_params("start_speed", "end_speed", "speed"));
  append(params, vehicle_params(SingleTrack{}));
  append(params, car_rig_params(CarRigDefaults{}));
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

SimulationResult run_iso4138_constant_speed(const ScenarioParams& p) {
  const SingleTrack vehicle = vehicle_from(p);
  const Rig rig = car_rig_from(p);
  const double speed = p.positive("speed") * kKmh;
  const double a0 = p.positive("start_lateral_acceleration");
  const double a1 = p.positive("end_lateral_acceleration");
  require_less(p, a0, a1,
               "'start_lateral_acceleration' must be lower than 'end_lateral_acceleration'");
  std::map<std::string, ScalarValue> summary;
  const RiseTiming timing = rise_timing(p, summary);
  const double k0 = p.turn_sign() * a0 / (speed * speed);
  const double k1 = p.turn_sign() * a1 / (speed * speed);
  const CircleRun run{constant(speed),
                      [k0, k1, timing](double t) {
                        return smooth_ramp(t, timing.rise_start, timing.rise_end, k0, k1);
                      },
                      timing.straight_time, timing.ramp_time, timing.duration};
  summary["speed_cog"] = scalar(speed, "m/s");
  summary["lateral_acceleration_start"] = scalar(a0, "m/s^2");
  summary["lateral_acceleration_end"] = scalar(a1, "m/s^2");
  summary["radius_start"] = scalar(1.0 / k0, "m");
  summary["radius_end"] = scalar(1.0 / k1, "m");
  add_gradient_summary(summary, vehicle, 1.0 / (speed * speed));
  return record(p, circle_motion(vehicle, run), rig, vehicle.steering_ratio, timing.duration,
                std::move(summary));
}

std::vector<ParamSpec> iso4138_constant_speed_params() {
  std::vector<ParamSpec> params{
      number_param("speed", "km/h", 100.0, "constant speed of the CoG"),
      text_param("direction", "left", "'left' or 'right'"),
      number_param("start_lateral_acceleration", "m/s^2", 0.3,
                   "lateral acceleration of the turn-in and the first hold"),
      number_param("end_lateral_acceleration", "m/s^2", 5.5,
                   "lateral acceleration at the end of the rise"),
  };
  append(params,
         rise_timing_params("start_lateral_acceleration", "end_lateral_acceleration", "curvature"));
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
  table.push_back({{"iso4138_constant_speed",
                    "Hold a constant speed while the curvature rises slowly, the radius "
                    "decreasing (ISO 4138)",
                    iso4138_constant_speed_params()},
                   run_iso4138_constant_speed});
  table.push_back({{"iso7401_step_steer",
                    "Apply a steering step at constant speed (ISO 7401), single-track dynamics",
                    iso7401_params()},
                   run_iso7401});
  return table;
}

}  // namespace mathchan::sim
