#pragma once

namespace mathchan::sim {

/// Linear single-track ("bicycle") model of a car in ISO 8855 axes, constant speed. Angles in
/// rad, lengths in m, forces in N. Defaults: Abe's textbook car.
struct SingleTrack {
  double mass = 1500.0;          ///< kg
  double yaw_inertia = 2500.0;   ///< kg m^2
  double lf = 1.1;               ///< CoG to front axle, m
  double lr = 1.6;               ///< CoG to rear axle, m
  double cf = 110000.0;          ///< front axle cornering stiffness, N/rad
  double cr = 120000.0;          ///< rear axle cornering stiffness, N/rad
  double steering_ratio = 16.0;  ///< steering-wheel angle / road-wheel angle

  [[nodiscard]] double wheelbase() const { return lf + lr; }
  /// Understeer gradient K: road-wheel angle = L*kappa + K*a_y, in rad/(m/s^2).
  [[nodiscard]] double understeer_gradient() const;
  /// Steady-state road-wheel angle for path curvature `kappa` (1/m) at speed `v` (m/s).
  [[nodiscard]] double steady_steer(double v, double kappa) const;
  /// Steady-state sideslip at the CoG for path curvature `kappa` at speed `v`.
  [[nodiscard]] double steady_sideslip(double v, double kappa) const;
  /// Steady-state yaw rate per road-wheel angle at speed `v`, 1/s.
  [[nodiscard]] double yaw_rate_gain(double v) const;

  /// Time derivatives of sideslip and yaw rate for road-wheel angle `steer` at speed `v`.
  void derivatives(double v, double steer, double beta, double r, double& beta_dot,
                   double& r_dot) const;
};

}  // namespace mathchan::sim
