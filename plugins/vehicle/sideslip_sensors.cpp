#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "vehicle/iso_conventions.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/segments.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Operator sideslip_dual_antenna_operator() {
  OperatorInfo info = vehicle_info(
      "sideslip_dual_antenna",
      "Compute the sideslip angle from a dual-antenna true heading and the GPS heading", "deg");
  info.details =
      cat({"β = ν − ψ with ν the ISO course (from `heading`) and ψ the ISO yaw angle "
           "(from `true_head`, the dual-antenna body heading); for two compass inputs "
           "that is True_Head − Heading, the VBOX `Slip_Angle`, wrapped into "
           "(−180°, 180°] so it never jumps by 360° when the two straddle North. The "
           "value belongs to the reference antenna (the one whose course `heading` is). "
           "NaN where an input is NaN and, with a `speed` input, below `min_speed` "
           "(the GPS course is noise when nearly stationary).\n\n",
           kConventionNote});
  info.inputs = {{"true_head", "deg", "body heading from the dual-antenna baseline", false},
                 {"heading", "deg", "course over ground of the reference antenna", false},
                 {"speed", "m/s", "GPS speed; samples below `min_speed` are NaN", true}};
  info.params = {min_speed_param(0.83, "speed below which the sideslip is NaN (about 3 km/h)")};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "sideslip_dual_antenna";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double min_speed = positive(kName, args.params, "min_speed", true);
            const std::vector<double> yaw = iso_values(*args.inputs[0], kDegToRad);
            const std::vector<double> course = iso_values(*args.inputs[1], kDegToRad);
            const ChannelPtr& speed = args.inputs[2];
            std::vector<double> beta(yaw.size(), kNaN);
            for (std::size_t i = 0; i < beta.size(); ++i) {
              if (speed && !(std::abs((*speed)[i]) >= min_speed)) continue;
              beta[i] = wrap_pi(course[i] - yaw[i]) * kRadToDeg;
            }
            return OperatorResult{
                {make_channel(output_name(kName, args), "deg", SignConvention::kIso8855, time,
                              std::move(beta), "sideslip at the reference antenna")},
                {}};
          }};
}

Operator sideslip_optical_operator() {
  OperatorInfo info = vehicle_info(
      "sideslip_optical", "Compute the sideslip angle at a body point from an optical speed sensor",
      "deg");
  info.details =
      cat({"The paper's eq. 4–5 for a two-axis optical sensor (Correvit S-CE) at C "
           "measuring V_L (forward) and V_Q (lateral): "
           "V_x = V_L − y·r, V_y = V_Q + x·r, β = atan2(V_y, V_x), where "
           "(x, y) = (`sensor_to_point_x`, `sensor_to_point_y`) is the position of the "
           "point where β is wanted (usually the CoG) **seen from the sensor**, in "
           "body axes (x forward, y left), and r the ISO yaw rate. If your offsets are "
           "the sensor's position seen from the CoG (as the paper's table gives "
           "x_C, y_C), change both signs. β in degrees, ISO sign; NaN where "
           "V_x < `min_long_speed` (the angle of a slow or reversing body is noise) "
           "and wherever an input is NaN. Two more channels carry V_x and V_y.\n\n",
           kConventionNote});
  info.inputs = {{"v_long", "m/s", "forward speed measured by the sensor (V_L)", false},
                 {"v_lat", "m/s",
                  "lateral speed measured by the sensor (V_Q; sign from the channel's "
                  "convention, ISO = left positive)",
                  false},
                 {"yaw_rate", "deg/s", "yaw rate (sign from the channel's convention)", false}};
  info.params = {{"sensor_to_point_x", "m", 0.0,
                  "forward position of the target point (CoG) relative to the sensor"},
                 {"sensor_to_point_y", "m", 0.0,
                  "leftward position of the target point (CoG) relative to the sensor"},
                 {"min_long_speed", "m/s", 1.0, "forward speed at the point below which β is NaN"}};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "sideslip_optical";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double x = finite(kName, args.params, "sensor_to_point_x");
            const double y = finite(kName, args.params, "sensor_to_point_y");
            const double min_speed = positive(kName, args.params, "min_long_speed", true);
            std::vector<double> vx = scaled_values(*args.inputs[0]);
            std::vector<double> vy = iso_values(*args.inputs[1]);
            const std::vector<double> r = iso_values(*args.inputs[2], kDegToRad);
            std::vector<double> beta(vx.size(), kNaN);
            for (std::size_t i = 0; i < beta.size(); ++i) {
              vx[i] -= y * r[i];
              vy[i] += x * r[i];
              if (vx[i] >= min_speed) beta[i] = std::atan2(vy[i], vx[i]) * kRadToDeg;
            }
            const std::string name = output_name(kName, args);
            return OperatorResult{
                {make_channel(name, "deg", SignConvention::kIso8855, time, std::move(beta),
                              fmt::format("sideslip at x={} m, y={} m from the sensor", x, y)),
                 make_channel(cat({name, ".vx"}), "m/s", SignConvention::kIso8855, time,
                              std::move(vx), "forward velocity of the point"),
                 make_channel(cat({name, ".vy"}), "m/s", SignConvention::kIso8855, time,
                              std::move(vy), "leftward velocity of the point")},
                {}};
          }};
}

}  // namespace mathchan::vehicle
