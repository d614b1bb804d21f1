#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vehicle/iso_conventions.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/segments.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InputSpec speed_input() {
  return {"speed", "m/s", "speed over ground of the measurement point (GPS speed)", false};
}

InputSpec yaw_rate_input() {
  return {"yaw_rate", "deg/s", "yaw rate of the body (sign from the channel's convention)", false};
}

// κ = r/V (1/m, ISO: + for a left turn), NaN below min_speed or for a missing sample.
std::vector<double> yaw_curvature(const OperatorArgs& args, double min_speed) {
  const ScaledSamples v = scaled_samples(*args.inputs.at(0));
  const ScaledSamples r = iso_samples(*args.inputs.at(1), kDegToRad);
  std::vector<double> kappa(v.size(), kNaN);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]) && std::isfinite(r[i]) && std::abs(v[i]) >= min_speed) {
      kappa[i] = r[i] / v[i];
    }
  }
  return kappa;
}

// R = 1/κ in place, NaN where the motion is straight.
std::vector<double> radius_from_curvature(std::vector<double> kappa, double straight) {
  for (double& k : kappa) k = std::isfinite(k) && std::abs(k) >= straight ? 1.0 / k : kNaN;
  return kappa;
}

}  // namespace

Operator radius_of_turn_operator() {
  OperatorInfo info = vehicle_info(
      "radius_of_turn", "Compute the signed radius of turn R = V/r from speed and yaw rate", "m");
  info.details =
      cat({"R = V/r is the distance from the measurement point to the instantaneous "
           "centre of rotation, exact at every instant for a rigid body when V is the "
           "speed of that point (not only in steady state). Computed as R = 1/κ with "
           "κ = r/V; ISO sign: positive for a left (anticlockwise) turn. Where "
           "|κ| < `straight_curvature` the motion is straight and R is NaN (there is no "
           "finite centre); use `curvature` for a channel that stays finite through "
           "straights. NaN also below `min_speed` and wherever an input is NaN.\n\n",
           kConventionNote});
  info.inputs = {speed_input(), yaw_rate_input()};
  info.params = {straight_curvature_param(),
                 min_speed_param(0.5, "speed below which no radius is computed (NaN)")};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "radius_of_turn";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double straight = positive(kName, args.params, "straight_curvature");
            const double min_speed = positive(kName, args.params, "min_speed", true);
            return OperatorResult{
                {make_channel(output_name(kName, args), "m", SignConvention::kIso8855, time,
                              radius_from_curvature(yaw_curvature(args, min_speed), straight),
                              "signed radius of turn, + for a left turn")},
                {}};
          }};
}

Operator curvature_operator() {
  OperatorInfo info = vehicle_info(
      "curvature", "Compute the signed path curvature κ = r/V from speed and yaw rate", "1/m");
  info.details =
      cat({"κ = r/V in 1/m, ISO sign (positive for a left turn); 0 when driving "
           "straight, so it stays finite where the radius does not. NaN below "
           "`min_speed` and wherever an input is NaN.\n\n",
           kConventionNote});
  info.inputs = {speed_input(), yaw_rate_input()};
  info.params = {min_speed_param(0.5, "speed below which no curvature is computed (NaN)")};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "curvature";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double min_speed = positive(kName, args.params, "min_speed", true);
            return OperatorResult{
                {make_channel(output_name(kName, args), "1/m", SignConvention::kIso8855, time,
                              yaw_curvature(args, min_speed), "signed curvature, + left")},
                {}};
          }};
}

Operator path_radius_operator() {
  OperatorInfo info = vehicle_info(
      "path_radius", "Compute the GPS path radius V/(dν/dt) from speed and heading", "m");
  info.details =
      cat({"The radius of curvature of the antenna's path: R = V/ν̇ with ν the ISO "
           "course (the compass heading with its sign changed). The heading is "
           "unwrapped and differentiated only inside valid segments (heading and speed "
           "present, speed at least `min_speed`, no time step above `max_gap`), so "
           "nothing reaches across a dropout or a stop. With `window` = 0 the rate is "
           "numpy.gradient (second order inside a segment); with `window` > 0 it is the "
           "least-squares slope over a centred window of that length, which is less "
           "noisy. Equal to `radius_of_turn` in steady state, noisier, and only valid at "
           "the antenna. Signed like `radius_of_turn` (+ left); NaN where "
           "|κ| < `straight_curvature`. A second channel carries the path curvature "
           "ν̇/V (1/m).\n\n",
           kConventionNote});
  info.inputs = {speed_input(),
                 {"heading", "deg", "course over ground of the antenna (GPS heading)", false}};
  info.params = {straight_curvature_param(),
                 min_speed_param(0.83, "speed below which the heading is not used (about 3 km/h)"),
                 {"window", "s", 0.0,
                  "length of the centred least-squares window for the heading rate; 0 = "
                  "numpy.gradient"},
                 max_gap_param()};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "path_radius";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double straight = positive(kName, args.params, "straight_curvature");
            const double min_speed = positive(kName, args.params, "min_speed", true);
            const double window = positive(kName, args.params, "window", true);
            const double max_gap =
                resolve_max_gap(positive(kName, args.params, "max_gap", true), *time);
            const std::vector<double> v = scaled_values(*args.inputs[0]);
            std::vector<double> course = iso_values(*args.inputs[1], kDegToRad);
            std::vector<bool> valid(v.size());
            for (std::size_t i = 0; i < v.size(); ++i) {
              valid[i] =
                  std::isfinite(v[i]) && std::isfinite(course[i]) && std::abs(v[i]) >= min_speed;
            }
            const auto t = time->seconds();
            std::vector<double> rate(v.size(), kNaN);
            for (const Segment& segment : valid_segments(t, valid, max_gap)) {
              unwrap(course, segment);
              if (window > 0.0) {
                windowed_slope(t, course, segment, window, rate);
              } else {
                gradient(t, course, segment, rate);
              }
            }
            std::vector<double> kappa(v.size(), kNaN);
            for (std::size_t i = 0; i < v.size(); ++i) {
              if (std::isfinite(rate[i])) kappa[i] = rate[i] / v[i];
            }
            std::vector<double> radius = radius_from_curvature(kappa, straight);
            const std::string name = output_name(kName, args);
            return OperatorResult{
                {make_channel(name, "m", SignConvention::kIso8855, time, std::move(radius),
                              "signed GPS path radius, + for a left turn"),
                 make_channel(cat({name, ".curvature"}), "1/m", SignConvention::kIso8855, time,
                              std::move(kappa), "signed GPS path curvature, + left")},
                {}};
          }};
}

Operator lateral_acceleration_operator() {
  OperatorInfo info = vehicle_info(
      "lateral_acceleration",
      "Compute the centripetal lateral acceleration a_y = V·r from speed and yaw rate", "m/s^2");
  info.details =
      cat({"a_y = V·r in m/s², ISO sign (positive to the left, i.e. in a left turn), as "
           "ISO 4138 defines it for steady-state circular driving. It leaves out the "
           "V·dβ/dt term, so it differs from an accelerometer during transients; NaN "
           "wherever an input is NaN.\n\n",
           kConventionNote});
  info.inputs = {speed_input(), yaw_rate_input()};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "lateral_acceleration";
            const TimeBasePtr& time = common_time_base(kName, args);
            std::vector<double> a = scaled_values(*args.inputs[0]);
            const std::vector<double> r = iso_values(*args.inputs[1], kDegToRad);
            for (std::size_t i = 0; i < a.size(); ++i) a[i] *= r[i];
            return OperatorResult{
                {make_channel(output_name(kName, args), "m/s^2", SignConvention::kIso8855, time,
                              std::move(a), "lateral acceleration V·r, + left")},
                {}};
          }};
}

}  // namespace mathchan::vehicle
