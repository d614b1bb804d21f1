#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "vehicle/iso_conventions.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kVectorForm =
    "Rigid planar motion seen from the measurement point M (the GPS antenna) with speed V, yaw "
    "rate r and sideslip β_M, for a body point P at (`dx` forward, `dy` left) of M in body axes: "
    "v_P = (V·cos β_M − r·dy, V·sin β_M + r·dx), |v_P| = |r|·R_P, β_P = atan2(v_P.y, v_P.x), "
    "R_P = sqrt((R_M·sin β_M + dx)² + (R_M·cos β_M − dy)²) with R_M = V/r. These hold at every "
    "instant and in both turn directions (no steady-state assumption, no clockwise-only "
    "formula). Without a `sideslip` input β_M = 0 (e.g. an antenna on the rear axle of a car "
    "at low lateral acceleration); with a one-antenna logger feed the output of `sideslip_gps`, "
    "with a dual-antenna one that of `sideslip_dual_antenna` or VBOX `Slip_Angle`.";

std::vector<InputSpec> point_inputs() {
  return {{"speed", "m/s", "speed over ground of the measurement point M", false},
          {"yaw_rate", "deg/s", "yaw rate of the body (sign from the channel's convention)", false},
          {"sideslip", "deg",
           "sideslip angle at M (ISO: velocity left of the x axis is positive); absent = 0", true}};
}

std::vector<ParamSpec> offset_params() {
  return {{"dx", "m", 0.0, "position of the point P forward of the measurement point M"},
          {"dy", "m", 0.0, "position of the point P to the left of the measurement point M"}};
}

// The inputs in SI and ISO signs: V (m/s), r (rad/s), β_M (rad).
struct PointInputs {
  ScaledSamples speed;
  ScaledSamples yaw_rate;
  ScaledSamples sideslip;
};

PointInputs read_point_inputs(const OperatorArgs& args) {
  const ScaledSamples speed = scaled_samples(*args.inputs.at(0));
  return {
      speed, iso_samples(*args.inputs.at(1), kDegToRad),
      args.inputs.at(2) ? iso_samples(*args.inputs[2], kDegToRad) : ScaledSamples(speed.size())};
}

// Velocity of P in body axes.
struct Velocity {
  double x;
  double y;
};

Velocity point_velocity(const PointInputs& in, std::size_t i, double dx, double dy) {
  return {in.speed[i] * std::cos(in.sideslip[i]) - in.yaw_rate[i] * dy,
          in.speed[i] * std::sin(in.sideslip[i]) + in.yaw_rate[i] * dx};
}

}  // namespace

Operator radius_at_point_operator() {
  OperatorInfo info = vehicle_info(
      "radius_at_point",
      "Translate the radius of turn from the measurement point to any body point", "m");
  info.details =
      cat({kVectorForm,
           "\n\nThe result is signed like `radius_of_turn` (ISO: + for a left turn; its "
           "magnitude is the distance from P to the instantaneous centre of rotation), or "
           "the plain distance with `absolute` = 1. NaN where the motion at M is straight "
           "(|r/V| < `straight_curvature`), below `min_speed` and wherever an input is "
           "NaN.\n\n",
           kConventionNote});
  info.inputs = point_inputs();
  info.params = offset_params();
  info.params.push_back(straight_curvature_param());
  info.params.push_back(min_speed_param(0.5, "speed at M below which no radius is computed"));
  info.params.push_back(
      {"absolute", "", 0.0,
       "1 = return the distance (magnitude of R_P) instead of the signed radius"});
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "radius_at_point";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double dx = finite(kName, args.params, "dx");
            const double dy = finite(kName, args.params, "dy");
            const double straight = positive(kName, args.params, "straight_curvature");
            const double min_speed = positive(kName, args.params, "min_speed", true);
            const bool absolute = flag(kName, args.params, "absolute");
            const PointInputs in = read_point_inputs(args);
            std::vector<double> radius(in.speed.size(), kNaN);
            for (std::size_t i = 0; i < radius.size(); ++i) {
              const double v = in.speed[i];
              const double r = in.yaw_rate[i];
              const double beta = in.sideslip[i];
              if (!std::isfinite(v) || !std::isfinite(r) || !std::isfinite(beta)) continue;
              if (std::abs(v) < min_speed || std::abs(r / v) < straight) continue;
              const double radius_m = v / r;
              const double distance =
                  std::hypot(radius_m * std::sin(beta) + dx, radius_m * std::cos(beta) - dy);
              radius[i] = absolute ? distance : std::copysign(distance, radius_m);
            }
            return OperatorResult{
                {make_channel(output_name(kName, args), "m",
                              absolute ? SignConvention::kNone : SignConvention::kIso8855, time,
                              std::move(radius),
                              fmt::format("radius of turn at dx={} m, dy={} m", dx, dy))},
                {}};
          }};
}

Operator speed_at_point_operator() {
  OperatorInfo info = vehicle_info(
      "speed_at_point",
      "Translate the speed over ground from the measurement point to any body point", "m/s");
  info.details = cat({kVectorForm,
                      "\n\nThe main output is |v_P| (m/s); two more channels carry the body-axis "
                      "components v_P.x (forward) and v_P.y (left). Defined in straights too; NaN "
                      "wherever an input is NaN.\n\n",
                      kConventionNote});
  info.inputs = point_inputs();
  info.params = offset_params();
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "speed_at_point";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double dx = finite(kName, args.params, "dx");
            const double dy = finite(kName, args.params, "dy");
            const PointInputs in = read_point_inputs(args);
            const std::size_t n = in.speed.size();
            std::vector<double> speed(n), vx(n), vy(n);
            for (std::size_t i = 0; i < n; ++i) {
              const Velocity v = point_velocity(in, i, dx, dy);
              vx[i] = v.x;
              vy[i] = v.y;
              speed[i] = std::hypot(v.x, v.y);
            }
            const std::string name = output_name(kName, args);
            return OperatorResult{
                {make_channel(name, "m/s", SignConvention::kNone, time, std::move(speed),
                              fmt::format("speed at dx={} m, dy={} m", dx, dy)),
                 make_channel(cat({name, ".vx"}), "m/s", SignConvention::kIso8855, time,
                              std::move(vx), "forward velocity of the point in body axes"),
                 make_channel(cat({name, ".vy"}), "m/s", SignConvention::kIso8855, time,
                              std::move(vy), "leftward velocity of the point in body axes")},
                {}};
          }};
}

Operator sideslip_at_point_operator() {
  OperatorInfo info = vehicle_info(
      "sideslip_at_point",
      "Translate the sideslip angle from the measurement point to any body point", "deg");
  info.details = cat({kVectorForm,
                      "\n\nβ_P in degrees, ISO sign (velocity left of the x axis positive), in "
                      "(−180°, 180°]. NaN where |v_P| < `min_speed` (the direction of a nearly "
                      "stationary point is noise) and wherever an input is NaN.\n\n",
                      kConventionNote});
  info.inputs = point_inputs();
  info.params = offset_params();
  info.params.push_back(min_speed_param(0.5, "speed of the point below which its sideslip is NaN"));
  return {
      std::move(info), [](const OperatorArgs& args) {
        constexpr std::string_view kName = "sideslip_at_point";
        const TimeBasePtr& time = common_time_base(kName, args);
        const double dx = finite(kName, args.params, "dx");
        const double dy = finite(kName, args.params, "dy");
        const double min_speed = positive(kName, args.params, "min_speed", true);
        const PointInputs in = read_point_inputs(args);
        std::vector<double> beta(in.speed.size(), kNaN);
        for (std::size_t i = 0; i < beta.size(); ++i) {
          const Velocity v = point_velocity(in, i, dx, dy);
          if (std::hypot(v.x, v.y) >= min_speed) beta[i] = std::atan2(v.y, v.x) * kRadToDeg;
        }
        return OperatorResult{
            {make_channel(output_name(kName, args), "deg", SignConvention::kIso8855, time,
                          std::move(beta), fmt::format("sideslip at dx={} m, dy={} m", dx, dy))},
            {}};
      }};
}

Operator radius_cosine_rule_operator() {
  OperatorInfo info =
      vehicle_info("radius_cosine_rule",
                   "Compute the radius at a body point with the app note's cosine rule", "m");
  info.details =
      cat({"Racelogic's 'Calculating Radius of Turn from Yaw Rate' maths channels, for "
           "comparison with existing VBOX Tools results: b = V/YawRate (YawRate "
           "positive clockwise), A = 90° − (True_Head − Heading) + atan(dy/dx) in "
           "degrees, a = sqrt(c² + b² − 2·c·b·cos A) with c = sqrt(dx² + dy²). "
           "True_Head − Heading is the ISO sideslip (VBOX `Slip_Angle`); absent = 0. "
           "The app note gives it for **right-hand (clockwise) runs** and asks to "
           "invert b and swap the headings for anticlockwise ones; computed as here, "
           "with b keeping the sign of V/YawRate (negative in a left turn), the same "
           "formula holds in both directions. It needs points ahead of the antenna "
           "(`dx` > 0: it uses atan(dy/dx), not atan2). Prefer `radius_at_point`, "
           "which is the same for those points and also right for any other point, "
           "and signed. With `app_note_constants` = 1, V and the yaw "
           "rate are converted with the app note's 0.2777 and 0.0174 (speed in km/h, "
           "yaw rate in deg/s), which makes b 0.28 % too large, exactly as VBOX Tools "
           "computes it. Unsigned; NaN where the yaw rate is 0 or an input is NaN.\n\n",
           kConventionNote});
  info.inputs = point_inputs();
  info.params = {
      {"dx", "m", 1.0,
       "distance of the point P ahead of the antenna (the app note's dx, must be > 0)"},
      {"dy", "m", 0.0, "distance of the point P to the left of the antenna (the app note's dy)"},
      {"app_note_constants", "", 0.0,
       "1 = convert units with the app note's 0.2777 and 0.0174 like VBOX Tools"}};
  return {
      std::move(info), [](const OperatorArgs& args) {
        constexpr std::string_view kName = "radius_cosine_rule";
        const TimeBasePtr& time = common_time_base(kName, args);
        const double dx = finite(kName, args.params, "dx");
        const double dy = finite(kName, args.params, "dy");
        if (dx <= 0.0) {
          throw OperatorError(fmt::format(
              "operator 'radius_cosine_rule': parameter 'dx' must be > 0 (the app note's "
              "form only works for points ahead of the antenna), got {}; use "
              "'radius_at_point' for other points",
              dx));
        }
        const bool app_note = flag(kName, args.params, "app_note_constants");
        const PointInputs in = read_point_inputs(args);
        const double c = std::hypot(dx, dy);
        const double angle_offset = std::atan(dy / dx) * kRadToDeg;
        std::vector<double> radius(in.speed.size(), kNaN);
        for (std::size_t i = 0; i < radius.size(); ++i) {
          const double yaw_rate_clockwise = -in.yaw_rate[i];
          const double b =
              app_note ? (in.speed[i] * 3.6 * 0.2777) / (yaw_rate_clockwise * kRadToDeg * 0.0174)
                       : in.speed[i] / yaw_rate_clockwise;
          const double angle_a = 90.0 - in.sideslip[i] * kRadToDeg + angle_offset;
          const double a = std::sqrt(c * c + b * b - 2.0 * c * b * std::cos(angle_a * kDegToRad));
          if (std::isfinite(a)) radius[i] = a;
        }
        return OperatorResult{{make_channel(output_name(kName, args), "m", SignConvention::kNone,
                                            time, std::move(radius), "app note radius a")},
                              {}};
      }};
}

}  // namespace mathchan::vehicle
