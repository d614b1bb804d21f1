#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "vehicle/iso_conventions.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/segments.hpp"
#include "vehicle/sideslip_estimator.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kMethodText =
    "One-antenna GPS + gyro (Pieniążek, Wolak, Janczur): with ν the ISO course of the antenna "
    "(the compass heading with its sign changed) and ψ the yaw angle, β = ν − ψ, so "
    "β(t) = β(t0) + [ν(t) − ν(t0)] − [ψ(t) − ψ(t0)] with ψ the cumulative trapezoid of the "
    "bias-corrected yaw rate (`method` = `angle`, no derivative of the heading), or the paper's "
    "rate form β = ∫(ν̇ − r) dt with ν̇ by numpy.gradient (`method` = `rate`).\n\n"
    "**Anchor.** β is fixed on a straight-running window, where β ≈ `anchor_sideslip` (0): the "
    "mean of β over the window is set to it, which averages the heading noise. The window is "
    "`t_start`…`t_end` (then only the valid segment holding it is estimated), or found "
    "automatically in each valid segment: the first stretch of at "
    "least `anchor_duration` whose least-squares course slope and yaw-rate standard deviation are "
    "both within `straight_rate`, grown sample by sample while the yaw rate stays within 4 σ of "
    "its mean (σ its noise in the window, at least `straight_rate`/25, at most `straight_rate`), "
    "so it stops at the turn-in. **Gyro bias** = mean yaw rate over "
    "the anchor window (nothing rotates in a straight), subtracted everywhere "
    "(`estimate_bias` = 0 keeps the raw yaw rate). **Drift correction** (`drift_correction` = 1): "
    "where β ≈ `anchor_sideslip` again on a later straight (`drift_t_start`…`drift_t_end`, or "
    "the last automatic straight window at least 3 × `anchor_duration` after the anchor), the "
    "difference is removed linearly in time, i.e. a residual constant bias is removed.\n\n"
    "**Validity.** Nothing is unwrapped, differentiated, integrated or smoothed across a missing "
    "sample, a time step above `max_gap`, a `valid` input of 0 or a speed below `min_speed`: "
    "each valid segment is estimated on its own and needs its own anchor; a segment without one "
    "stays NaN. With `bridge_gaps` > 0 (angle method only) a heading gap of at most that many "
    "seconds inside a stretch of continuous gyro samples is bridged: ψ keeps integrating, the "
    "heading after the gap is unwrapped onto the branch the gyro predicts, and the gap itself "
    "stays NaN. Gyro errors grow with time (0.2 °/s of bias is 6° after 30 s): anchor close to "
    "the part you measure. `smooth` > 0 applies a centred moving average of that length to β "
    "inside each segment. The heading belongs to the antenna, so β is the sideslip *at the "
    "antenna*: use `sideslip_at_point` to move it to the CoG or another point.";

std::vector<ParamSpec> sideslip_params() {
  return {
      {"method", "", std::string("angle"),
       "`angle` (β = ν − ψ + c, no heading derivative) or `rate` (the paper's ∫(ν̇ − r) dt)"},
      {"t_start", "s", kNaN, "start of the straight anchor window; NaN = automatic detection"},
      {"t_end", "s", kNaN, "end of the straight anchor window; NaN = automatic detection"},
      {"anchor_duration", "s", 2.0, "shortest automatically detected straight window"},
      {"straight_rate", "deg/s", 0.5,
       "largest course slope and yaw-rate standard deviation of a straight window"},
      {"anchor_sideslip", "deg", 0.0, "sideslip over the anchor window (0 in a straight)"},
      {"estimate_bias", "", 1.0, "1 = subtract the mean yaw rate over the anchor as gyro bias"},
      {"drift_correction", "", 0.0,
       "1 = remove a linear drift so β ≈ anchor_sideslip on a later straight too"},
      {"drift_t_start", "s", kNaN, "start of the later straight window; NaN = automatic"},
      {"drift_t_end", "s", kNaN, "end of the later straight window; NaN = automatic"},
      min_speed_param(0.83, "speed below which the heading is not used (about 3 km/h)"),
      max_gap_param(),
      {"bridge_gaps", "s", 0.0,
       "longest heading gap bridged by the gyro (angle method); 0 = never bridge"},
      {"smooth", "s", 0.0, "centred moving-average length applied to β; 0 = none"},
  };
}

SideslipGpsOptions read_options(std::string_view op, const Parameters& params,
                                const TimeBase& time) {
  SideslipGpsOptions o;
  const std::string& method = params.text("method");
  if (method == "angle") {
    o.method = SideslipMethod::kAngle;
  } else if (method == "rate") {
    o.method = SideslipMethod::kRate;
  } else {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'method' must be 'angle' or 'rate', got '{}'", op, method));
  }
  o.t_start = params.number("t_start");
  o.t_end = params.number("t_end");
  o.anchor_duration = positive(op, params, "anchor_duration");
  o.straight_rate = positive(op, params, "straight_rate") * kDegToRad;
  o.anchor_sideslip = finite(op, params, "anchor_sideslip") * kDegToRad;
  o.estimate_bias = flag(op, params, "estimate_bias");
  o.drift_correction = flag(op, params, "drift_correction");
  o.drift_t_start = params.number("drift_t_start");
  o.drift_t_end = params.number("drift_t_end");
  o.max_gap = resolve_max_gap(positive(op, params, "max_gap", true), time);
  o.bridge = positive(op, params, "bridge_gaps", true);
  o.smooth = positive(op, params, "smooth", true);
  return o;
}

// Whether the heading may be used at each sample: present, speed (if given) at least
// min_speed, validity (if given) non-zero.
std::vector<bool> heading_usable(const Channel& heading, const ChannelPtr& speed,
                                 const ChannelPtr& valid, double min_speed) {
  std::vector<bool> ok(heading.size());
  for (std::size_t i = 0; i < ok.size(); ++i) {
    bool usable = std::isfinite(heading[i]);
    if (speed) usable = usable && std::isfinite((*speed)[i]) && std::abs((*speed)[i]) >= min_speed;
    if (valid) usable = usable && std::isfinite((*valid)[i]) && (*valid)[i] != 0.0;
    ok[i] = usable;
  }
  return ok;
}

std::map<std::string, ScalarValue> diagnostics(const SideslipGpsResult& r) {
  return {{"gyro_bias", {r.gyro_bias * kRadToDeg, "deg/s"}},
          {"anchor_start", {r.anchor_start, "s"}},
          {"anchor_end", {r.anchor_end, "s"}},
          {"drift_rate", {r.drift_rate * kRadToDeg, "deg/s"}},
          {"anchored_segments", {static_cast<double>(r.anchored_segments), ""}},
          {"unanchored_segments", {static_cast<double>(r.unanchored_segments), ""}}};
}

constexpr const char* kDiagnostics =
    "Values: `gyro_bias` (deg/s, ISO sign, removed from the yaw rate), `anchor_start`, "
    "`anchor_end` (s), `drift_rate` (deg/s added back by the drift correction, NaN without one) "
    "of the first anchored segment, and the counts `anchored_segments`, `unanchored_segments`.";

std::vector<double> to_degrees(std::vector<double> values) {
  for (double& v : values) v *= kRadToDeg;
  return values;
}

}  // namespace

Operator sideslip_gps_operator() {
  OperatorInfo info = vehicle_info(
      "sideslip_gps",
      "Estimate the sideslip angle at the antenna from one-antenna GPS heading and gyro", "deg");
  info.details = cat({kMethodText,
                      "\n\nOutputs: β at the antenna (deg, ISO: velocity left of the x axis "
                      "positive, in (−180°, 180°]) and, as a second channel, the corrected ISO yaw "
                      "rate (deg/s) the estimate used; feed both to `radius_at_point` or "
                      "`sideslip_at_point`. ",
                      kDiagnostics, "\n\n", kConventionNote});
  info.inputs = {{"heading", "deg", "course over ground of the antenna (GPS heading)", false},
                 {"yaw_rate", "deg/s", "gyro yaw rate (sign from the channel's convention)", false},
                 {"speed", "m/s", "GPS speed; samples below `min_speed` are not used", true},
                 {"valid", "", "validity (e.g. a GPS-fix mask): 0 or NaN = not used", true}};
  info.params = sideslip_params();
  return {
      std::move(info), [](const OperatorArgs& args) {
        constexpr std::string_view kName = "sideslip_gps";
        const TimeBasePtr& time = common_time_base(kName, args);
        const SideslipGpsOptions options = read_options(kName, args.params, *time);
        const double min_speed = positive(kName, args.params, "min_speed", true);
        const std::vector<bool> ok =
            heading_usable(*args.inputs[0], args.inputs[2], args.inputs[3], min_speed);
        const std::vector<double> yaw_rate = iso_values(*args.inputs[1], kDegToRad);
        SideslipGpsResult r = estimate_sideslip_gps(
            kName, time->seconds(), iso_values(*args.inputs[0], kDegToRad), yaw_rate, ok, options);
        const std::string name = output_name(kName, args);
        OperatorResult out;
        out.channels = {make_channel(name, "deg", SignConvention::kIso8855, time,
                                     to_degrees(std::move(r.sideslip)),
                                     "sideslip at the antenna from one-antenna GPS and gyro"),
                        make_channel(cat({name, ".yaw_rate"}), "deg/s", SignConvention::kIso8855,
                                     time, to_degrees(std::move(r.yaw_rate)),
                                     "bias-corrected ISO yaw rate used by the sideslip estimate")};
        out.values = diagnostics(r);
        return out;
      }};
}

Operator radius_at_point_one_antenna_operator() {
  OperatorInfo info = vehicle_info(
      "radius_at_point_one_antenna",
      "Compute the radius of turn at a body point from a one-antenna GPS logger with a gyro", "m");
  info.details =
      cat({"What `radius_at_point` does with a dual-antenna sideslip, done with the sideslip a "
           "one-antenna logger can give: β at the antenna from `sideslip_gps` (same parameters), "
           "then R_P = sqrt((R_M·sin β + dx)² + (R_M·cos β − dy)²) with R_M = V/r, using the "
           "bias-corrected yaw rate of the estimate for r as well (a 0.03 °/s bias is 0.15 % of "
           "a 20 °/s turn). Signed like `radius_of_turn` (+ left), or |R_P| with `absolute` = 1; "
           "NaN in straights (|r/V| < `straight_curvature`) and wherever the sideslip estimate "
           "is NaN. More channels: the sideslip at the antenna, the sideslip at the point "
           "(both deg) and the corrected yaw rate (deg/s).\n\n",
           kMethodText, "\n\n", kDiagnostics, "\n\n", kConventionNote});
  info.inputs = {{"speed", "m/s", "GPS speed of the antenna", false},
                 {"heading", "deg", "course over ground of the antenna (GPS heading)", false},
                 {"yaw_rate", "deg/s", "gyro yaw rate (sign from the channel's convention)", false},
                 {"valid", "", "validity (e.g. a GPS-fix mask): 0 or NaN = not used", true}};
  info.params = {{"dx", "m", 0.0, "position of the point P forward of the antenna"},
                 {"dy", "m", 0.0, "position of the point P to the left of the antenna"},
                 straight_curvature_param(),
                 {"absolute", "", 0.0,
                  "1 = return the distance (magnitude of R_P) instead of the signed radius"}};
  for (auto& p : sideslip_params()) info.params.push_back(std::move(p));
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "radius_at_point_one_antenna";
            const TimeBasePtr& time = common_time_base(kName, args);
            const double dx = finite(kName, args.params, "dx");
            const double dy = finite(kName, args.params, "dy");
            const double straight = positive(kName, args.params, "straight_curvature");
            const bool absolute = flag(kName, args.params, "absolute");
            const SideslipGpsOptions options = read_options(kName, args.params, *time);
            const double min_speed = positive(kName, args.params, "min_speed", true);
            const std::vector<bool> ok =
                heading_usable(*args.inputs[1], args.inputs[0], args.inputs[3], min_speed);
            const std::vector<double> speed = scaled_values(*args.inputs[0]);
            const SideslipGpsResult r = estimate_sideslip_gps(
                kName, time->seconds(), iso_values(*args.inputs[1], kDegToRad),
                iso_values(*args.inputs[2], kDegToRad), ok, options);
            const std::size_t n = speed.size();
            std::vector<double> radius(n, kNaN), beta_point(n, kNaN);
            for (std::size_t i = 0; i < n; ++i) {
              const double v = speed[i];
              const double yaw = r.yaw_rate[i];
              const double beta = r.sideslip[i];
              if (!std::isfinite(v) || !std::isfinite(yaw) || !std::isfinite(beta)) continue;
              const double vx = v * std::cos(beta) - yaw * dy;
              const double vy = v * std::sin(beta) + yaw * dx;
              if (std::hypot(vx, vy) >= min_speed) beta_point[i] = std::atan2(vy, vx);
              if (std::abs(yaw / v) < straight) continue;
              const double radius_m = v / yaw;
              const double distance =
                  std::hypot(radius_m * std::sin(beta) + dx, radius_m * std::cos(beta) - dy);
              radius[i] = absolute ? distance : std::copysign(distance, radius_m);
            }
            const std::string name = output_name(kName, args);
            OperatorResult out;
            out.channels = {
                make_channel(
                    name, "m", absolute ? SignConvention::kNone : SignConvention::kIso8855, time,
                    std::move(radius),
                    fmt::format("radius of turn at dx={} m, dy={} m from one antenna", dx, dy)),
                make_channel(cat({name, ".sideslip"}), "deg", SignConvention::kIso8855, time,
                             to_degrees(r.sideslip), "sideslip at the antenna (sideslip_gps)"),
                make_channel(cat({name, ".sideslip_at_point"}), "deg", SignConvention::kIso8855,
                             time, to_degrees(std::move(beta_point)), "sideslip at the point"),
                make_channel(cat({name, ".yaw_rate"}), "deg/s", SignConvention::kIso8855, time,
                             to_degrees(r.yaw_rate), "bias-corrected ISO yaw rate")};
            out.values = diagnostics(r);
            return out;
          }};
}

}  // namespace mathchan::vehicle
