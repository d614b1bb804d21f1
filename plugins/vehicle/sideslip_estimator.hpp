#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

// The one-antenna sideslip estimate of Pieniążek, Wolak and Janczur: with ν the ISO course of the
// antenna and ψ the yaw angle, β = ν − ψ, so β(t) = β(t0) + [ν(t) − ν(t0)] − [ψ(t) − ψ(t0)], ψ the
// integrated, bias-corrected gyro. Shared by `sideslip_gps` and `radius_at_point_one_antenna`.
namespace mathchan::vehicle {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

enum class SideslipMethod {
  kAngle,  ///< β = ν − ψ + c: no derivative of the heading
  kRate,   ///< the paper's form: β = ∫(ν̇ − r) dt + c, ν̇ by numpy.gradient
};

/// Everything in SI units (s, rad, rad/s, m/s) and ISO signs.
struct SideslipGpsOptions {
  SideslipMethod method = SideslipMethod::kAngle;
  double t_start = kUnset;  ///< manual anchor window; both unset = automatic detection
  double t_end = kUnset;
  double anchor_duration = 2.0;  ///< shortest automatic anchor window
  double straight_rate = 0.0;    ///< |course slope| and yaw-rate spread allowed in a straight
  double anchor_sideslip = 0.0;  ///< β averaged over the anchor window
  bool estimate_bias = true;     ///< bias = mean yaw rate over the anchor window
  bool drift_correction = false;
  double drift_t_start = kUnset;  ///< manual end window; both unset = automatic detection
  double drift_t_end = kUnset;
  double max_gap = std::numeric_limits<double>::infinity();
  double bridge = 0.0;  ///< longest heading gap bridged by the gyro (angle method only)
  double smooth = 0.0;  ///< centred moving average of the result, seconds
};

struct SideslipGpsResult {
  std::vector<double> sideslip;  ///< rad; NaN where no estimate
  std::vector<double> yaw_rate;  ///< bias- and drift-corrected ISO yaw rate, rad/s; NaN likewise
  double gyro_bias = kUnset;     ///< rad/s removed, of the first anchored segment
  double anchor_start = kUnset;  ///< s, first anchored segment
  double anchor_end = kUnset;
  double drift_rate = kUnset;  ///< rad/s added back by the drift correction (first segment)
  std::size_t anchored_segments = 0;
  std::size_t unanchored_segments = 0;
};

/// `course` is the ISO course in rad (any branch: it is unwrapped here), `yaw_rate` the ISO yaw
/// rate in rad/s, `heading_ok[i]` whether the course may be used at i (present, fast enough,
/// valid); a NaN yaw rate also ends a segment. Throws OperatorError (naming `op`) when a manual
/// window is not inside one valid segment or when nothing could be anchored.
[[nodiscard]] SideslipGpsResult estimate_sideslip_gps(std::string_view op,
                                                      std::span<const double> t,
                                                      std::vector<double> course,
                                                      std::span<const double> yaw_rate,
                                                      const std::vector<bool>& heading_ok,
                                                      const SideslipGpsOptions& options);

}  // namespace mathchan::vehicle
