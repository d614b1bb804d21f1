#include <algorithm>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "signal/signal_kernels.hpp"

namespace mathchan::signal {

namespace {

// b and a of equal length with a[0] = 1 (scipy normalises the same way).
FilterCoefficients normalised(const FilterCoefficients& f) {
  if (f.a.empty() || f.b.empty() || f.a[0] == 0.0) {
    throw std::invalid_argument("a filter needs a non-empty b and a with a[0] != 0");
  }
  FilterCoefficients g = f;
  const std::size_t n = std::max(g.a.size(), g.b.size());
  g.a.resize(n, 0.0);
  g.b.resize(n, 0.0);
  const double a0 = f.a[0];
  if (a0 != 1.0) {
    for (double& v : g.b) v /= a0;
    for (double& v : g.a) v /= a0;
  }
  return g;
}

// Direct form II transposed with the order known at compile time, so that the state lives in
// registers; the same arithmetic, in the same order, as the general loop below.
template <std::size_t Order>
void lfilter_fixed(const double* b, const double* a, double* state, std::span<const double> x,
                   std::span<double> out) {
  double z[Order];
  std::copy(state, state + Order, z);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    const double yi = z[0] + b[0] * xi;
    for (std::size_t k = 0; k + 1 < Order; ++k) z[k] = z[k + 1] + xi * b[k + 1] - yi * a[k + 1];
    z[Order - 1] = xi * b[Order] - yi * a[Order];
    out[i] = yi;
  }
}

}  // namespace

std::vector<double> lfilter_zi(const FilterCoefficients& f) {
  const FilterCoefficients g = normalised(f);
  const auto n = static_cast<Eigen::Index>(g.a.size());
  if (n < 2) return {};
  // (I - companion(a)^T) zi = b[1:] - a[1:] b[0]
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n - 1, n - 1);
  for (Eigen::Index i = 0; i < n - 1; ++i) {
    m(i, 0) += g.a[static_cast<std::size_t>(i + 1)];
    if (i + 1 < n - 1) m(i, i + 1) -= 1.0;
  }
  Eigen::VectorXd rhs(n - 1);
  for (Eigen::Index i = 0; i < n - 1; ++i) {
    const auto k = static_cast<std::size_t>(i + 1);
    rhs(i) = g.b[k] - g.a[k] * g.b[0];
  }
  const Eigen::VectorXd zi = m.partialPivLu().solve(rhs);
  return {zi.data(), zi.data() + zi.size()};
}

void lfilter(const FilterCoefficients& f, std::span<const double> x, std::span<const double> zi,
             std::span<double> out) {
  const FilterCoefficients g = normalised(f);
  const std::size_t order = g.a.size() - 1;
  std::vector<double> z(order, 0.0);
  if (!zi.empty()) {
    if (zi.size() != order) throw std::invalid_argument("lfilter: zi has the wrong length");
    std::copy(zi.begin(), zi.end(), z.begin());
  }
  const double* b = g.b.data();
  const double* a = g.a.data();
  if (order == 0) {
    for (std::size_t i = 0; i < x.size(); ++i) out[i] = b[0] * x[i];
    return;
  }
  switch (order) {
    case 1:
      return lfilter_fixed<1>(b, a, z.data(), x, out);
    case 2:
      return lfilter_fixed<2>(b, a, z.data(), x, out);
    case 3:
      return lfilter_fixed<3>(b, a, z.data(), x, out);
    case 4:
      return lfilter_fixed<4>(b, a, z.data(), x, out);
    case 5:
      return lfilter_fixed<5>(b, a, z.data(), x, out);
    case 6:
      return lfilter_fixed<6>(b, a, z.data(), x, out);
    case 8:
      return lfilter_fixed<8>(b, a, z.data(), x, out);
    default:
      break;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    const double yi = z[0] + b[0] * xi;
    for (std::size_t k = 0; k + 1 < order; ++k) z[k] = z[k + 1] + xi * b[k + 1] - yi * a[k + 1];
    z[order - 1] = xi * b[order] - yi * a[order];
    out[i] = yi;
  }
}

void filtfilt(const FilterCoefficients& f, std::span<const double> x, std::size_t padlen,
              std::span<double> out) {
  const std::size_t n = x.size();
  if (n <= padlen) {
    throw std::invalid_argument("filtfilt needs more samples than the padding length");
  }
  // Odd extension: 2 x[0] - x[padlen..1], x, 2 x[n-1] - x[n-2..n-1-padlen].
  std::vector<double> ext(n + 2 * padlen);
  for (std::size_t i = 0; i < padlen; ++i) ext[i] = 2.0 * x[0] - x[padlen - i];
  std::copy(x.begin(), x.end(), ext.begin() + static_cast<std::ptrdiff_t>(padlen));
  for (std::size_t i = 0; i < padlen; ++i) ext[padlen + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
  const std::vector<double> zi = lfilter_zi(f);
  std::vector<double> state(zi.size());
  for (std::size_t k = 0; k < zi.size(); ++k) state[k] = zi[k] * ext.front();
  lfilter(f, ext, state, ext);
  std::reverse(ext.begin(), ext.end());
  for (std::size_t k = 0; k < zi.size(); ++k) state[k] = zi[k] * ext.front();
  lfilter(f, ext, state, ext);
  for (std::size_t i = 0; i < n; ++i) out[i] = ext[ext.size() - 1 - padlen - i];
}

}  // namespace mathchan::signal
