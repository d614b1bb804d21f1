#pragma once

#include <cstddef>

// The app note's radius-a chain as one hand-written loop with xsimd's vectorised cos, the
// "fused C++" contestant of expression_bench: reads true heading, heading (deg), speed (km/h)
// and yaw rate (deg/s), writes angle A, radius b and radius a. One copy is compiled for the
// baseline instruction set and one for AVX2 + FMA.
struct FusedRadiusArrays {
  const double* true_head;
  const double* heading;
  const double* speed;
  const double* yaw;
  double* angle_a;
  double* radius_b;
  double* radius_a;
  std::size_t n;
};

namespace fused_baseline {
void radius_chain(const FusedRadiusArrays& a);
}
namespace fused_avx2 {
void radius_chain(const FusedRadiusArrays& a);
}
