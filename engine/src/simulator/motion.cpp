#include "simulator/motion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "simulator/single_track.hpp"

namespace mathchan::sim {

namespace {

constexpr double kDifferenceStep = 1e-4;  // s, for derivatives of prescribed profiles

double first_derivative(const std::function<double(double)>& f, double t) {
  return (f(t + kDifferenceStep) - f(t - kDifferenceStep)) / (2.0 * kDifferenceStep);
}

double second_derivative(const std::function<double(double)>& f, double t) {
  return (f(t + kDifferenceStep) - 2.0 * f(t) + f(t - kDifferenceStep)) /
         (kDifferenceStep * kDifferenceStep);
}

StateVector axpy(const StateVector& y, double a, const StateVector& k) {
  StateVector out{};
  for (std::size_t i = 0; i < y.size(); ++i) out[i] = y[i] + a * k[i];
  return out;
}

}  // namespace

Eigen::Vector2d RigidState::velocity_at(const Eigen::Vector2d& p) const {
  return {u - r * p.y(), w + r * p.x()};
}

Eigen::Vector2d RigidState::acceleration_at(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d origin{u_dot - r * w, w_dot + r * u};
  return origin + Eigen::Vector2d{-r_dot * p.y(), r_dot * p.x()} - r * r * p;
}

Eigen::Vector2d RigidState::to_earth(const Eigen::Vector2d& body) const {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * body.x() - s * body.y(), s * body.x() + c * body.y()};
}

Eigen::Vector2d RigidState::position_of(const Eigen::Vector2d& p) const {
  return Eigen::Vector2d{east, north} + to_earth(p);
}

Motion::Motion(MotionModel model, StateVector initial, double t_begin, double t_end, double step)
    : model_(std::move(model)), t_begin_(t_begin), t_end_(t_end), step_(step) {
  const auto count = static_cast<std::size_t>(std::ceil((t_end - t_begin) / step - 1e-9)) + 1;
  nodes_.reserve(count + 1);
  nodes_.push_back(initial);
  for (std::size_t k = 1; k <= count; ++k) {
    const double t = t_begin_ + static_cast<double>(k - 1) * step_;
    nodes_.push_back(this->step(t, nodes_.back(), step_));
  }
}

StateVector Motion::step(double t, const StateVector& y, double h) const {
  const StateVector k1 = model_.derive(t, y);
  const StateVector k2 = model_.derive(t + h / 2.0, axpy(y, h / 2.0, k1));
  const StateVector k3 = model_.derive(t + h / 2.0, axpy(y, h / 2.0, k2));
  const StateVector k4 = model_.derive(t + h, axpy(y, h, k3));
  StateVector out{};
  for (std::size_t i = 0; i < y.size(); ++i) {
    out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  return out;
}

RigidState Motion::at(double t) const {
  if (!(t >= t_begin_ - 1e-9 && t <= t_end_ + step_)) {
    throw std::out_of_range("simulated motion asked for a time outside its range");
  }
  const double position = std::max(0.0, (t - t_begin_) / step_);
  auto k = static_cast<std::size_t>(std::floor(position + 1e-9));
  k = std::min(k, nodes_.size() - 1);
  const double t_node = t_begin_ + static_cast<double>(k) * step_;
  const double dt = t - t_node;
  const StateVector y = std::abs(dt) < 1e-12 ? nodes_[k] : step(t_node, nodes_[k], dt);
  RigidState state = model_.evaluate(t, y);
  state.t = t;
  return state;
}

Motion make_prescribed_motion(PrescribedPath path, double t_begin, double t_end, double step) {
  auto shared = std::make_shared<const PrescribedPath>(std::move(path));
  MotionModel model;
  model.derive = [shared](double t, const StateVector& y) {
    const double v = shared->speed(t);
    return StateVector{v * shared->curvature(t), v * std::cos(y[0]), v * std::sin(y[0]), 0.0, 0.0};
  };
  model.evaluate = [shared](double t, const StateVector& y) {
    const PrescribedPath& p = *shared;
    const double v = p.speed(t);
    const double kappa = p.curvature(t);
    const double beta = p.sideslip(t);
    const double v_dot = first_derivative(p.speed, t);
    const double kappa_dot = first_derivative(p.curvature, t);
    const double beta_dot = first_derivative(p.sideslip, t);
    const double beta_ddot = second_derivative(p.sideslip, t);
    RigidState s;
    s.yaw = y[0] - beta;
    s.r = v * kappa - beta_dot;
    s.r_dot = v_dot * kappa + v * kappa_dot - beta_ddot;
    const double u0 = v * std::cos(beta);
    const double w0 = v * std::sin(beta);
    const double u0_dot = v_dot * std::cos(beta) - v * std::sin(beta) * beta_dot;
    const double w0_dot = v_dot * std::sin(beta) + v * std::cos(beta) * beta_dot;
    const Eigen::Vector2d& p0 = p.path_point;
    s.u = u0 + s.r * p0.y();
    s.w = w0 - s.r * p0.x();
    s.u_dot = u0_dot + s.r_dot * p0.y();
    s.w_dot = w0_dot - s.r_dot * p0.x();
    s.east = y[1];
    s.north = y[2];
    const Eigen::Vector2d offset = s.to_earth(p0);
    s.east -= offset.x();
    s.north -= offset.y();
    s.steer = p.steer ? p.steer(t) : std::numeric_limits<double>::quiet_NaN();
    return s;
  };
  const double course0 = shared->initial_course;
  const StateVector initial{course0, shared->initial_position.x(), shared->initial_position.y(),
                            0.0, 0.0};
  return Motion(std::move(model), initial, t_begin, t_end, step);
}

Motion make_single_track_motion(const SingleTrack& vehicle, std::function<double(double)> speed,
                                std::function<double(double)> steer, double initial_course,
                                double t_begin, double t_end, double step) {
  MotionModel model;
  model.derive = [vehicle, speed, steer](double t, const StateVector& y) {
    const double v = speed(t);
    double beta_dot = 0.0;
    double r_dot = 0.0;
    vehicle.derivatives(v, steer(t), y[3], y[4], beta_dot, r_dot);
    const double course = y[0] + y[3];
    return StateVector{y[4], v * std::cos(course), v * std::sin(course), beta_dot, r_dot};
  };
  model.evaluate = [vehicle, speed, steer](double t, const StateVector& y) {
    const double v = speed(t);
    const double v_dot = first_derivative(speed, t);
    const double delta = steer(t);
    double beta_dot = 0.0;
    double r_dot = 0.0;
    vehicle.derivatives(v, delta, y[3], y[4], beta_dot, r_dot);
    RigidState s;
    s.yaw = y[0];
    s.east = y[1];
    s.north = y[2];
    const double beta = y[3];
    s.r = y[4];
    s.r_dot = r_dot;
    s.u = v * std::cos(beta);
    s.w = v * std::sin(beta);
    s.u_dot = v_dot * std::cos(beta) - v * std::sin(beta) * beta_dot;
    s.w_dot = v_dot * std::sin(beta) + v * std::cos(beta) * beta_dot;
    s.steer = delta;
    return s;
  };
  return Motion(std::move(model), StateVector{initial_course, 0.0, 0.0, 0.0, 0.0}, t_begin, t_end,
                step);
}

}  // namespace mathchan::sim
