#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

// The numerical kernels behind the signal operators, on plain arrays. Each works on one valid
// segment (finite samples, no time gap); the operators split channels into segments first. They
// follow numpy/scipy definitions so that results agree to rounding.
namespace mathchan::signal {

/// A half-open index range [begin, end) of a channel.
struct Segment {
  std::size_t begin = 0;
  std::size_t end = 0;
  [[nodiscard]] std::size_t size() const noexcept { return end - begin; }
};

/// Maximal runs of finite samples of `x` in which no time step exceeds `max_gap` seconds.
/// `x` empty means "every sample is valid" (split on time gaps only).
[[nodiscard]] std::vector<Segment> valid_segments(std::span<const double> t,
                                                  std::span<const double> x, double max_gap);

/// `requested` when it is > 0; otherwise `median_factor` times the median time step of `t`
/// (infinity for fewer than two samples).
[[nodiscard]] double resolve_max_gap(std::span<const double> t, double requested,
                                     double median_factor);

/// numpy.gradient(x, t) with edge_order=1: second-order central differences on uneven steps,
/// one-sided first order at both ends. One sample gives NaN. `out` has x.size() elements.
void gradient(std::span<const double> t, std::span<const double> x, std::span<double> out);

/// scipy.integrate.cumulative_trapezoid(y, t, initial=0) plus `start`.
void cumulative_trapezoid(std::span<const double> t, std::span<const double> y, double start,
                          std::span<double> out);

/// numpy.unwrap(x, period=period): steps larger than half a period are folded back by whole
/// periods; an exactly-half-period step is kept as it is (numpy's rule). out[0] = x[0].
void unwrap(std::span<const double> x, double period, std::span<double> out);

/// Savitzky–Golay filter on evenly spaced samples, scipy.signal.savgol_filter(..., mode='interp'):
/// a least-squares polynomial of `polyorder` over each `window` samples (odd, > polyorder,
/// <= x.size()), the `deriv`-th derivative divided by delta^deriv; the first and last window/2
/// outputs come from the polynomial fitted to the first and last window.
void savgol_uniform(std::span<const double> x, int window, int polyorder, int deriv, double delta,
                    std::span<double> out);

/// The same least-squares definition on uneven times: each output is the `deriv`-th derivative,
/// at t_i, of the polynomial fitted to the `window` samples centred on i (the first or last
/// window near the ends). Equals savgol_uniform on even times.
void savgol_nonuniform(std::span<const double> t, std::span<const double> x, int window,
                       int polyorder, int deriv, std::span<double> out);

/// Numerator b and denominator a of a digital filter, a[0] = 1.
struct FilterCoefficients {
  std::vector<double> b;
  std::vector<double> a;
};

enum class FilterType { kLowpass, kHighpass };

/// scipy.signal.butter(order, wn, btype): analog Butterworth prototype, low-/high-pass
/// transform to the pre-warped frequency, bilinear transform. `wn` is the -3 dB frequency as a
/// fraction of the Nyquist frequency, 0 < wn < 1; order >= 1. Throws std::invalid_argument.
[[nodiscard]] FilterCoefficients butter(int order, double wn, FilterType type);

/// scipy.signal.lfilter_zi(b, a): the state for which a step input of 1 is already at steady
/// state. Size max(len(a), len(b)) - 1.
[[nodiscard]] std::vector<double> lfilter_zi(const FilterCoefficients& f);

/// scipy.signal.lfilter(b, a, x, zi) (direct form II transposed); `zi` empty means zero initial
/// state. `out` has x.size() elements and may alias `x`.
void lfilter(const FilterCoefficients& f, std::span<const double> x, std::span<const double> zi,
             std::span<double> out);

/// scipy.signal.filtfilt(b, a, x, padtype='odd', padlen=padlen): odd extension by `padlen`
/// samples at each end, forward pass from lfilter_zi times the first sample, backward pass from
/// lfilter_zi times the last output, padding removed. Requires x.size() > padlen.
void filtfilt(const FilterCoefficients& f, std::span<const double> x, std::size_t padlen,
              std::span<double> out);

/// How resample and time_shift read a value between samples.
enum class Interpolation { kLinear, kAngle, kPrevious, kNearest };

/// "linear", "angle", "previous", "nearest"; throws std::invalid_argument otherwise.
[[nodiscard]] Interpolation interpolation_from_string(const std::string& name);

/// Values of (t, x) at the sorted times `query`: NaN outside [t.front(), t.back()], NaN between
/// two samples further apart than `max_gap` or when a sample used is NaN. kAngle interpolates
/// the unwrapped angle (period `period`) and wraps the result back into the range the source
/// used ([0, period) or [-period/2, period/2)), or leaves it unwrapped if the source was.
void resample(std::span<const double> t, std::span<const double> x, std::span<const double> query,
              Interpolation method, double max_gap, double period, std::span<double> out);

}  // namespace mathchan::signal
