#include "simulator/profile.hpp"

namespace mathchan::sim {

double smooth_step(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (x * (x * 6.0 - 15.0) + 10.0);
}

double smooth_ramp(double t, double t0, double t1, double from, double to) {
  if (t1 <= t0) return t < t0 ? from : to;
  return from + (to - from) * smooth_step((t - t0) / (t1 - t0));
}

}  // namespace mathchan::sim
