// Included by fused_radius_baseline.cpp and fused_radius_avx2.cpp with FUSED_RADIUS_NS set.
namespace FUSED_RADIUS_NS {

void radius_chain(const FusedRadiusArrays& a) {
  using Batch = xsimd::batch<double>;
  constexpr double kDx = 3.8;
  constexpr double kDy = 1.2;
  constexpr double kC = 3.99;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double k = 90.0 + std::atan(kDy / kDx) / kDeg;
  std::size_t i = 0;
  for (; i + Batch::size <= a.n; i += Batch::size) {
    const Batch angle =
        Batch(k) - (Batch::load_unaligned(a.true_head + i) - Batch::load_unaligned(a.heading + i));
    const Batch b = (Batch::load_unaligned(a.speed + i) * Batch(0.2777)) /
                    (Batch::load_unaligned(a.yaw + i) * Batch(0.0174));
    angle.store_unaligned(a.angle_a + i);
    b.store_unaligned(a.radius_b + i);
    xsimd::sqrt(Batch(kC * kC) + b * b - Batch(2.0 * kC) * b * xsimd::cos(angle * Batch(kDeg)))
        .store_unaligned(a.radius_a + i);
  }
  for (; i < a.n; ++i) {
    const double angle = k - (a.true_head[i] - a.heading[i]);
    const double b = (a.speed[i] * 0.2777) / (a.yaw[i] * 0.0174);
    a.angle_a[i] = angle;
    a.radius_b[i] = b;
    a.radius_a[i] = std::sqrt(kC * kC + b * b - 2.0 * kC * b * std::cos(angle * kDeg));
  }
}

}  // namespace FUSED_RADIUS_NS
