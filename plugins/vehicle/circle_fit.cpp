#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "mathchan/error.hpp"
#include "vehicle/operator_support.hpp"
#include "vehicle/segments.hpp"
#include "vehicle/vehicle_operators.hpp"

namespace mathchan::vehicle {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Circle {
  double x;
  double y;
  double radius;
};

// Kåsa's algebraic fit x² + y² + D·x + E·y + F = 0 by linear least squares, on coordinates
// relative to the centroid for conditioning. Throws when the points are (nearly) collinear.
Circle algebraic_fit(const Eigen::ArrayXd& x, const Eigen::ArrayXd& y) {
  const Eigen::Index n = x.size();
  Eigen::MatrixXd a(n, 3);
  a.col(0) = x.matrix();
  a.col(1) = y.matrix();
  a.col(2).setOnes();
  const Eigen::VectorXd b = -(x.square() + y.square()).matrix();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-10);
  const double scale = std::max(x.abs().maxCoeff(), y.abs().maxCoeff());
  if (qr.rank() < 3 || scale == 0.0) {
    throw OperatorError(
        "operator 'circle_fit': the points lie on a straight line or on one spot; no circle "
        "fits them; choose a window where the track curves");
  }
  const Eigen::Vector3d p = qr.solve(b);
  const double cx = -p(0) / 2.0;
  const double cy = -p(1) / 2.0;
  return {cx, cy, std::sqrt(std::max(cx * cx + cy * cy - p(2), 0.0))};
}

// Levenberg–Marquardt on the geometric residuals d_i = |p_i − c| − R.
Circle geometric_fit(const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, Circle c, int& iterations) {
  const Eigen::Index n = x.size();
  auto residuals = [&](const Circle& k) {
    return (((x - k.x).square() + (y - k.y).square()).sqrt() - k.radius).eval();
  };
  Eigen::ArrayXd d = residuals(c);
  double cost = d.square().sum();
  double lambda = 1e-3;
  for (iterations = 0; iterations < 200; ++iterations) {
    const Eigen::ArrayXd rho = ((x - c.x).square() + (y - c.y).square()).sqrt().max(1e-300);
    Eigen::MatrixXd j(n, 3);
    j.col(0) = (-(x - c.x) / rho).matrix();
    j.col(1) = (-(y - c.y) / rho).matrix();
    j.col(2).setConstant(-1.0);
    const Eigen::Matrix3d jtj = j.transpose() * j;
    const Eigen::Vector3d g = j.transpose() * d.matrix();
    bool improved = false;
    for (int attempt = 0; attempt < 30 && !improved; ++attempt) {
      Eigen::Matrix3d m = jtj;
      m.diagonal() += lambda * jtj.diagonal();
      const Eigen::Vector3d step = m.ldlt().solve(-g);
      const Circle trial{c.x + step(0), c.y + step(1), c.radius + step(2)};
      const Eigen::ArrayXd trial_d = residuals(trial);
      const double trial_cost = trial_d.square().sum();
      if (trial_cost <= cost) {
        const double change = step.norm();
        c = trial;
        d = trial_d;
        const double old_cost = cost;
        cost = trial_cost;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        if (change <= 1e-12 * (1.0 + std::abs(c.radius)) || old_cost - cost <= 1e-30) {
          return c;
        }
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return c;
}

}  // namespace

Operator circle_fit_operator() {
  OperatorInfo info = vehicle_info(
      "circle_fit", "Fit a circle to a track of x/y positions (algebraic, then geometric)", "m");
  info.details =
      "Fits the points (x_i, y_i) inside [`t_start`, `t_end`] (NaN = the whole log; samples "
      "with a NaN coordinate are skipped) first algebraically (Kåsa: linear least squares on "
      "x² + y² + D·x + E·y + F = 0), then geometrically: Levenberg–Marquardt on the distances "
      "|p_i − c| − R, which is unbiased on short arcs where the algebraic fit is not. Feed it "
      "`local_east`/`local_north` of an antenna at the point of interest, e.g. a trailer's "
      "rear corner for UN R79. Values: `centre_x`, `centre_y`, `radius` (in the unit of the "
      "inputs), `rms_residual` (RMS of |p_i − c| − R), `arc_deg` (angle swept about the centre "
      "by the points in time order; above 360 for more than one lap), `points` (samples used). "
      "The channel is each sample's residual |p_i − c| − R (NaN outside the window). Fewer than "
      "3 points or collinear points are an error.";
  info.inputs = {{"x", "m", "east (or any planar) coordinate of the track", false},
                 {"y", "m", "north (or the other planar) coordinate of the track", false}};
  info.params = {{"t_start", "s", kNaN, "first time used; NaN = from the start"},
                 {"t_end", "s", kNaN, "last time used; NaN = to the end"}};
  return {std::move(info), [](const OperatorArgs& args) {
            constexpr std::string_view kName = "circle_fit";
            const TimeBasePtr& time = common_time_base(kName, args);
            const Channel& xs = *args.inputs[0];
            const Channel& ys = *args.inputs[1];
            double t_start = args.params.number("t_start");
            double t_end = args.params.number("t_end");
            if (std::isnan(t_start)) t_start = -std::numeric_limits<double>::infinity();
            if (std::isnan(t_end)) t_end = std::numeric_limits<double>::infinity();
            std::vector<std::size_t> used;
            for (std::size_t i = 0; i < xs.size(); ++i) {
              const double t = (*time)[i];
              if (t >= t_start && t <= t_end && std::isfinite(xs[i]) && std::isfinite(ys[i])) {
                used.push_back(i);
              }
            }
            if (used.size() < 3) {
              throw OperatorError(fmt::format(
                  "operator 'circle_fit': needs at least 3 points with both coordinates inside "
                  "the window; got {}; widen 't_start'/'t_end' or check channels '{}' and '{}'",
                  used.size(), xs.name(), ys.name()));
            }
            const auto m = static_cast<Eigen::Index>(used.size());
            Eigen::ArrayXd x(m), y(m);
            for (Eigen::Index k = 0; k < m; ++k) {
              x(k) = xs[used[static_cast<std::size_t>(k)]];
              y(k) = ys[used[static_cast<std::size_t>(k)]];
            }
            const double mx = x.mean();
            const double my = y.mean();
            x -= mx;
            y -= my;
            int iterations = 0;
            Circle c = geometric_fit(x, y, algebraic_fit(x, y), iterations);
            const Eigen::ArrayXd d = ((x - c.x).square() + (y - c.y).square()).sqrt() - c.radius;
            std::vector<double> angle(used.size());
            for (std::size_t k = 0; k < used.size(); ++k) {
              const auto e = static_cast<Eigen::Index>(k);
              angle[k] = std::atan2(y(e) - c.y, x(e) - c.x);
            }
            unwrap(angle, Segment{0, angle.size()});
            const auto [lo, hi] = std::minmax_element(angle.begin(), angle.end());
            std::vector<double> residual(xs.size(), kNaN);
            for (std::size_t k = 0; k < used.size(); ++k) {
              residual[used[k]] = d(static_cast<Eigen::Index>(k));
            }
            OperatorResult out;
            out.channels = {make_channel(output_name(kName, args), xs.unit(), SignConvention::kNone,
                                         time, std::move(residual),
                                         "distance to the fitted circle minus its radius")};
            out.values = {{"centre_x", {c.x + mx, xs.unit()}},
                          {"centre_y", {c.y + my, xs.unit()}},
                          {"radius", {std::abs(c.radius), xs.unit()}},
                          {"rms_residual", {std::sqrt(d.square().mean()), xs.unit()}},
                          {"arc_deg", {(*hi - *lo) * kRadToDeg, "deg"}},
                          {"points", {static_cast<double>(used.size()), ""}},
                          {"iterations", {static_cast<double>(iterations), ""}}};
            return out;
          }};
}

}  // namespace mathchan::vehicle
