#include <algorithm>
#include <cmath>
#include <limits>

#include "signal/signal_kernels.hpp"

namespace mathchan::signal {

std::vector<Segment> valid_segments(std::span<const double> t, std::span<const double> x,
                                    double max_gap) {
  std::vector<Segment> out;
  const std::size_t n = t.size();
  const auto valid = [&](std::size_t i) { return x.empty() || std::isfinite(x[i]); };
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !valid(i)) ++i;
    if (i == n) break;
    Segment s{i, i + 1};
    while (s.end < n && valid(s.end) && t[s.end] - t[s.end - 1] <= max_gap) ++s.end;
    out.push_back(s);
    i = s.end;
  }
  return out;
}

double resolve_max_gap(std::span<const double> t, double requested, double median_factor) {
  if (requested > 0.0) return requested;
  if (t.size() < 2) return std::numeric_limits<double>::infinity();
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return median_factor * *middle;
}

}  // namespace mathchan::signal
