#include <cmath>
#include <limits>
#include <vector>

#include "signal/signal_operators.hpp"

namespace mathchan::signal {

namespace {

/// numpy.gradient with edge_order=1 on non-uniform times, applied to each run of finite samples
/// separately so a NaN never leaks into its neighbours' derivative. A run of one sample has no
/// derivative (NaN).
std::vector<double> gradient(std::span<const double> t, std::span<const double> f) {
  const std::size_t n = f.size();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  std::size_t begin = 0;
  while (begin < n) {
    while (begin < n && !std::isfinite(f[begin])) ++begin;
    std::size_t end = begin;
    while (end < n && std::isfinite(f[end])) ++end;
    if (end - begin >= 2) {
      out[begin] = (f[begin + 1] - f[begin]) / (t[begin + 1] - t[begin]);
      out[end - 1] = (f[end - 1] - f[end - 2]) / (t[end - 1] - t[end - 2]);
      for (std::size_t i = begin + 1; i + 1 < end; ++i) {
        const double hs = t[i] - t[i - 1];
        const double hd = t[i + 1] - t[i];
        out[i] = (hs * hs * f[i + 1] + (hd * hd - hs * hs) * f[i] - hd * hd * f[i - 1]) /
                 (hs * hd * (hs + hd));
      }
    }
    begin = end;
  }
  return out;
}

std::string per_second(const std::string& unit) {
  if (unit.empty()) return "1/s";
  if (unit.ends_with("/s")) return unit + "^2";
  return unit + "/s";
}

}  // namespace

Operator derivative_operator() {
  OperatorInfo info;
  info.name = "derivative";
  info.group = "signal";
  info.summary = "Differentiate a channel over time (numpy.gradient, second order inside)";
  info.details =
      "f'_i = [h_s² f_{i+1} + (h_d² − h_s²) f_i − h_d² f_{i−1}] / [h_s h_d (h_s + h_d)] on the "
      "channel's own (possibly uneven) times, one-sided first order at the ends of each run of "
      "valid samples. Keeps the time base and length; NaN stays NaN.";
  info.inputs = {{"x", "", "channel to differentiate", false}};
  info.output_unit = "unit of x per second";
  return {std::move(info), [](const OperatorArgs& args) {
            const ChannelPtr& x = args.inputs.at(0);
            ChannelInfo out;
            out.name = "derivative(" + x->name() + ")";
            out.unit = per_second(x->unit());
            out.convention = x->convention();
            return OperatorResult{
                {Channel::create(std::move(out), x->time_base(),
                                 gradient(x->time_base()->seconds(), x->values()))},
                {}};
          }};
}

}  // namespace mathchan::signal
