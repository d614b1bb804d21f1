#pragma once

namespace mathchan::sim {

/// 6x^5 - 15x^4 + 10x^3 on [0, 1], clamped outside: a blend with continuous first and second
/// derivatives, so yaw acceleration and lateral acceleration have no spikes.
[[nodiscard]] double smooth_step(double x);

/// `from` before `t0`, `to` after `t1`, a smooth_step blend between (a step when t1 <= t0).
[[nodiscard]] double smooth_ramp(double t, double t0, double t1, double from, double to);

}  // namespace mathchan::sim
