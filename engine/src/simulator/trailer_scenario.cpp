#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "simulator/profile.hpp"
#include "simulator/scenario_support.hpp"

namespace mathchan::sim {

namespace {

/// Distance of a body point `d` (from the coupling) to the centre of the coupling's steady
/// circle of signed `radius` when the coupling's sideslip is `beta`.
double corner_radius(double radius, double beta, const Eigen::Vector2d& d) {
  const Eigen::Vector2d centre{-radius * std::sin(beta), radius * std::cos(beta)};
  return (d - centre).norm();
}

/// The coupling sideslip at which the corner's radius is `target`, searched from `from` in the
/// direction that swings the rear outwards.
double sideslip_for_corner_radius(const ScenarioParams& p, double radius, double from,
                                  double direction, const Eigen::Vector2d& d, double target) {
  double near = from;
  double far = from + direction * 0.6;
  const double f_near = corner_radius(radius, near, d) - target;
  const double f_far = corner_radius(radius, far, d) - target;
  if (f_near > 0.0 || f_far < 0.0) {
    throw UsageError(fmt::format(
        "scenario '{}': a corner radius growth of {} m cannot be reached with this trailer; "
        "lower 'growth' or change the geometry",
        p.scenario(), p.number("growth")));
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (near + far);
    if (corner_radius(radius, mid, d) - target < 0.0) {
      near = mid;
    } else {
      far = mid;
    }
  }
  return 0.5 * (near + far);
}

SimulationResult run_un_r79(const ScenarioParams& p) {
  const double sign = p.turn_sign();
  const double radius = p.positive("radius");
  const double to_axle = p.positive("coupling_to_axle");
  const double overhang = p.non_negative("axle_to_rear");
  const double half = p.positive("half_width");
  const double cog_ahead = p.number("cog_ahead_of_axle");
  require_less(p, to_axle, radius, "'coupling_to_axle' must be shorter than 'radius'");
  const double v_low = p.positive("low_speed") * kKmh;
  const double v_high = p.positive("high_speed") * kKmh;
  require_less(p, v_low, v_high, "'low_speed' must be lower than 'high_speed'");
  const double growth = p.non_negative("growth");
  const double low_time = p.positive("low_time");
  const double transition = p.non_negative("transition_time");
  const double high_start = low_time + transition;
  const double duration = high_start + p.positive("high_time");

  Rig rig;
  const double rear_x = -cog_ahead - overhang;
  rig.points = {
      {"cog", {0.0, 0.0}},
      {"coupling", {to_axle - cog_ahead, 0.0}},
      {"axle", {-cog_ahead, 0.0}},
      {"rear_outer_corner", {rear_x, -sign * half}},
      {"rear_inner_corner", {rear_x, sign * half}},
      {"antenna", {p.number("antenna_x"), p.number("antenna_y")}},
      {"imu", {p.number("imu_x"), p.number("imu_y")}},
  };
  rig.dual_antenna = p.flag("dual_antenna");
  rig.steering = false;

  const Eigen::Vector2d coupling = rig.at("coupling");
  const Eigen::Vector2d corner = rig.at("rear_outer_corner") - coupling;
  const double signed_radius = sign * radius;
  const double beta_low =
      sign * std::atan2(to_axle, std::sqrt(radius * radius - to_axle * to_axle));
  const double r5 = corner_radius(signed_radius, beta_low, corner);
  const double beta_high =
      sideslip_for_corner_radius(p, signed_radius, beta_low, -sign, corner, r5 + growth);
  const double r25 = corner_radius(signed_radius, beta_high, corner);

  PrescribedPath path;
  auto speed = [v_low, v_high, low_time, high_start](double t) {
    return smooth_ramp(t, low_time, high_start, v_low, v_high);
  };
  path.speed = speed;
  path.curvature = [signed_radius](double) { return 1.0 / signed_radius; };
  path.sideslip = [speed, v_low, v_high, beta_low, beta_high](double t) {
    const double v = speed(t);
    const double share = (v * v - v_low * v_low) / (v_high * v_high - v_low * v_low);
    return beta_low + (beta_high - beta_low) * share;
  };
  path.path_point = coupling;
  path.initial_course = std::numbers::pi / 2.0;
  const Motion motion =
      make_prescribed_motion(std::move(path), kMotionStart, duration, kMotionStep);

  std::map<std::string, ScalarValue> summary;
  summary["R5"] = scalar(r5, "m");
  summary["R25"] = scalar(r25, "m");
  summary["R25_minus_R5"] = scalar(r25 - r5, "m");
  summary["low_speed_end"] = scalar(low_time, "s");
  summary["high_speed_start"] = scalar(high_start, "s");
  summary["radius_coupling"] = scalar(signed_radius, "m");
  summary["sideslip_coupling_low"] = scalar(beta_low * kDeg, "deg");
  summary["sideslip_coupling_high"] = scalar(beta_high * kDeg, "deg");
  return record(p, motion, rig, 1.0, duration, std::move(summary));
}

std::vector<ParamSpec> un_r79_params() {
  std::vector<ParamSpec> params{
      number_param("radius", "m", 25.0, "radius of the coupling's circle"),
      text_param("direction", "left", "'left' (anticlockwise) or 'right' (clockwise)"),
      number_param("low_speed", "km/h", 5.0, "speed of the first steady part"),
      number_param("high_speed", "km/h", 25.0, "speed of the second steady part (25 +- 1)"),
      number_param("growth", "m", 0.55,
                   "how much the rear outer corner's circle grows from low to high speed"),
      number_param("low_time", "s", 30.0, "steady circle at low_speed"),
      number_param("transition_time", "s", 10.0, "smooth speed change"),
      number_param("high_time", "s", 30.0, "steady circle at high_speed"),
      number_param("coupling_to_axle", "m", 5.0, "coupling to trailer axle"),
      number_param("axle_to_rear", "m", 2.0, "trailer axle to the rear edge"),
      number_param("half_width", "m", 1.25, "half the trailer width"),
      number_param("cog_ahead_of_axle", "m", 0.5,
                   "trailer CoG (the body origin) ahead of the axle"),
      number_param("antenna_x", "m", -1.0, "GPS antenna on the trailer, forward of its CoG"),
      number_param("antenna_y", "m", 0.0, "GPS antenna on the trailer, left of its CoG"),
      number_param("imu_x", "m", 0.3, "IMU on the trailer, forward of its CoG"),
      number_param("imu_y", "m", 0.0, "IMU on the trailer, left of its CoG"),
  };
  append(params, sensor_params(SensorDefaults{}));
  return params;
}

}  // namespace

ScenarioEntry trailer_scenario() {
  return {{"un_r79_trailer",
           "Circle a trailer at 5 km/h then 25 km/h on a 25 m circle while its rear outer corner "
           "swings out by a chosen amount (UN R79 6.3.2)",
           un_r79_params()},
          run_un_r79};
}

}  // namespace mathchan::sim
