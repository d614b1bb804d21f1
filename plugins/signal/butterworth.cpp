#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "signal/signal_kernels.hpp"

namespace mathchan::signal {

namespace {

using Complex = std::complex<double>;

// numpy.poly: coefficients of prod(z - root), highest power first.
std::vector<Complex> poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& root : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= c[i] * root;
    }
    c = std::move(next);
  }
  return c;
}

Complex product(const std::vector<Complex>& values, double shift, double sign) {
  Complex p = 1.0;
  for (const Complex& v : values) p *= shift + sign * v;
  return p;
}

}  // namespace

FilterCoefficients butter(int order, double wn, FilterType type) {
  if (order < 1) throw std::invalid_argument("the filter order must be at least 1");
  if (!(wn > 0.0 && wn < 1.0)) {
    throw std::invalid_argument("the cutoff must lie strictly between 0 and the Nyquist frequency");
  }
  // Analog prototype (scipy buttap): poles on the left unit half circle, no zeros, gain 1.
  std::vector<Complex> zeros;
  std::vector<Complex> poles;
  for (int m = -order + 1; m < order; m += 2) {
    poles.push_back(-std::exp(Complex(0.0, std::numbers::pi * m / (2.0 * order))));
  }
  double gain = 1.0;
  // Pre-warping for the bilinear transform with fs = 2 (frequencies relative to Nyquist).
  const double fs = 2.0;
  const double warped = 2.0 * fs * std::tan(std::numbers::pi * wn / fs);
  if (type == FilterType::kLowpass) {
    for (Complex& p : poles) p *= warped;
    gain *= std::pow(warped, order);
  } else {
    gain *= std::real(product(zeros, 0.0, -1.0) / product(poles, 0.0, -1.0));
    for (Complex& p : poles) p = warped / p;
    zeros.assign(static_cast<std::size_t>(order), Complex(0.0));
  }
  // Bilinear transform (scipy bilinear_zpk).
  const double fs2 = 2.0 * fs;
  gain *= std::real(product(zeros, fs2, -1.0) / product(poles, fs2, -1.0));
  for (Complex& z : zeros) z = (fs2 + z) / (fs2 - z);
  for (Complex& p : poles) p = (fs2 + p) / (fs2 - p);
  zeros.resize(poles.size(), Complex(-1.0));
  const auto b = poly(zeros);
  const auto a = poly(poles);
  FilterCoefficients f;
  for (const Complex& c : b) f.b.push_back(gain * c.real());
  for (const Complex& c : a) f.a.push_back(c.real());
  return f;
}

}  // namespace mathchan::signal
