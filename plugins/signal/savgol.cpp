#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "mathchan/error.hpp"
#include "signal/operator_support.hpp"
#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

// Weights w with  w·x = d^deriv/du^deriv p(u_eval)  for the least-squares polynomial p of
// `polyorder` through (u_j, x_j). Abscissas should be scaled to about [-1, 1].
Eigen::RowVectorXd fit_weights(const Eigen::VectorXd& u, double u_eval, int polyorder, int deriv) {
  const Eigen::Index rows = u.size();
  const Eigen::Index cols = polyorder + 1;
  Eigen::MatrixXd vander(rows, cols);
  for (Eigen::Index j = 0; j < rows; ++j) {
    double power = 1.0;
    for (Eigen::Index m = 0; m < cols; ++m) {
      vander(j, m) = power;
      power *= u(j);
    }
  }
  // Row of the deriv-th derivative of the monomials at u_eval.
  Eigen::RowVectorXd basis = Eigen::RowVectorXd::Zero(cols);
  for (int m = deriv; m <= polyorder; ++m) {
    double factor = 1.0;
    for (int k = 0; k < deriv; ++k) factor *= m - k;
    basis(m) = factor * std::pow(u_eval, m - deriv);
  }
  const Eigen::MatrixXd pseudo_inverse =
      vander.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(rows, rows));
  return basis * pseudo_inverse;
}

double dot(const Eigen::RowVectorXd& w, std::span<const double> x) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < w.size(); ++j) sum += w(j) * x[static_cast<std::size_t>(j)];
  return sum;
}

}  // namespace

void savgol_uniform(std::span<const double> x, int window, int polyorder, int deriv, double delta,
                    std::span<double> out) {
  const auto w = static_cast<std::size_t>(window);
  const std::size_t n = x.size();
  const int half = window / 2;
  const double scale = std::max(half, 1);
  const double to_time = std::pow(scale * delta, -deriv);
  Eigen::VectorXd u(window);
  for (int j = 0; j < window; ++j) u(j) = (j - half) / scale;
  const Eigen::RowVectorXd centre = fit_weights(u, 0.0, polyorder, deriv) * to_time;
  std::vector<double> c(centre.data(), centre.data() + centre.size());
  for (std::size_t i = static_cast<std::size_t>(half); i + static_cast<std::size_t>(half) < n;
       ++i) {
    const double* xi = x.data() + i - static_cast<std::size_t>(half);
    double sum = 0.0;
    for (std::size_t j = 0; j < w; ++j) sum += c[j] * xi[j];
    out[i] = sum;
  }
  const auto first = x.subspan(0, w);
  const auto last = x.subspan(n - w, w);
  for (int k = 0; k < half; ++k) {
    const auto left = static_cast<std::size_t>(k);
    const auto right = n - static_cast<std::size_t>(half) + left;
    out[left] = dot(fit_weights(u, (k - half) / scale, polyorder, deriv), first) * to_time;
    out[right] = dot(fit_weights(u, (k + 1) / scale, polyorder, deriv), last) * to_time;
  }
}

void savgol_nonuniform(std::span<const double> t, std::span<const double> x, int window,
                       int polyorder, int deriv, std::span<double> out) {
  const auto w = static_cast<std::size_t>(window);
  const std::size_t n = x.size();
  const auto half = w / 2;
  Eigen::VectorXd u(window);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t start = std::min(i > half ? i - half : 0, n - w);
    const double centre = 0.5 * (t[start] + t[start + w - 1]);
    const double scale = w > 1 ? 0.5 * (t[start + w - 1] - t[start]) : 1.0;
    for (std::size_t j = 0; j < w; ++j)
      u(static_cast<Eigen::Index>(j)) = (t[start + j] - centre) / scale;
    out[i] = dot(fit_weights(u, (t[i] - centre) / scale, polyorder, deriv), x.subspan(start, w)) *
             std::pow(scale, -deriv);
  }
}

std::vector<double> savgol_segments(std::string_view op, const Channel& x,
                                    const std::vector<Segment>& segments, const Parameters& params,
                                    int deriv) {
  const int window = integer_param(op, params, "window", 1, 100001);
  const int polyorder = integer_param(op, params, "polyorder", 0, 20);
  if (window % 2 == 0) {
    throw OperatorError(fmt::format(
        "operator '{}': parameter 'window' must be odd (samples centred on each output), got {}",
        op, window));
  }
  if (polyorder >= window) {
    throw OperatorError(
        fmt::format("operator '{}': parameter 'polyorder' ({}) must be less than "
                    "'window' ({})",
                    op, polyorder, window));
  }
  std::vector<double> y = nan_values(x.size());
  if (deriv > polyorder) {
    for (const Segment& s : segments) {
      if (s.size() >= static_cast<std::size_t>(window)) {
        std::fill(y.begin() + static_cast<std::ptrdiff_t>(s.begin),
                  y.begin() + static_cast<std::ptrdiff_t>(s.end), 0.0);
      }
    }
    return y;
  }
  const auto t = x.time_base()->seconds();
  for (const Segment& s : segments) {
    if (s.size() < static_cast<std::size_t>(window)) continue;
    const auto ts = t.subspan(s.begin, s.size());
    const auto xs = x.values().subspan(s.begin, s.size());
    const auto ys = std::span<double>(y).subspan(s.begin, s.size());
    const double delta =
        s.size() > 1 ? (ts.back() - ts.front()) / static_cast<double>(s.size() - 1) : 1.0;
    bool even = true;
    for (std::size_t i = 1; i < ts.size() && even; ++i) {
      even = std::abs(ts[i] - ts[i - 1] - delta) <= 1e-6 * delta;
    }
    if (even) {
      savgol_uniform(xs, window, polyorder, deriv, delta, ys);
    } else {
      savgol_nonuniform(ts, xs, window, polyorder, deriv, ys);
    }
  }
  return y;
}

Operator savgol_operator() {
  OperatorInfo info;
  info.name = "savgol";
  info.group = "signal";
  info.summary = "Smooth or differentiate a channel with a Savitzky–Golay filter";
  info.details =
      "scipy.signal.savgol_filter(x, window, polyorder, deriv, delta, mode='interp') on each "
      "segment (finite samples without a time gap): the least-squares polynomial of `polyorder` "
      "over the `window` samples centred on each output, or its `deriv`-th derivative in units "
      "per second^deriv; the first and last window/2 outputs come from the polynomial fitted to "
      "the first and last window. Evenly sampled segments use scipy's convolution; on uneven "
      "times the polynomial is fitted in time. A segment shorter than the window gives NaN.";
  info.inputs = {{"x", "", "channel to filter", false}};
  info.params = {{"window", "samples", 11.0, "window length, odd"},
                 {"polyorder", "", 3.0, "polynomial order, below window"},
                 {"deriv", "", 0.0, "order of the derivative (0 = smoothing)"},
                 max_gap_param(5.0)};
  info.output_unit = "unit of x per second^deriv";
  return {std::move(info), [](const OperatorArgs& args) {
            const Channel& x = *args.inputs.at(0);
            const int deriv = integer_param("savgol", args.params, "deriv", 0, 20);
            const auto segments = channel_segments(x, args.params, 5.0);
            std::string unit = x.unit();
            for (int k = 0; k < deriv; ++k) unit = per_second(unit);
            return OperatorResult{
                {output_channel(x, "savgol(" + x.name() + ")", unit,
                                savgol_segments("savgol", x, segments, args.params, deriv),
                                deriv == 0)},
                {}};
          }};
}

}  // namespace mathchan::signal
