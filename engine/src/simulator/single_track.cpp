#include "simulator/single_track.hpp"

namespace mathchan::sim {

double SingleTrack::understeer_gradient() const { return mass / wheelbase() * (lr / cf - lf / cr); }

double SingleTrack::steady_steer(double v, double kappa) const {
  return wheelbase() * kappa + understeer_gradient() * v * v * kappa;
}

double SingleTrack::steady_sideslip(double v, double kappa) const {
  return kappa * (lr - mass * lf * v * v / (cr * wheelbase()));
}

double SingleTrack::yaw_rate_gain(double v) const {
  return v / (wheelbase() + understeer_gradient() * v * v);
}

void SingleTrack::derivatives(double v, double steer, double beta, double r, double& beta_dot,
                              double& r_dot) const {
  const double front = cf * (steer - beta - lf * r / v);
  const double rear = cr * (-beta + lr * r / v);
  beta_dot = (front + rear) / (mass * v) - r;
  r_dot = (lf * front - lr * rear) / yaw_inertia;
}

}  // namespace mathchan::sim
