#include <cmath>
#include <cstddef>
#include <numbers>

#include <xsimd/xsimd.hpp>

#include "fused_radius.hpp"

#define FUSED_RADIUS_NS fused_baseline
#include "fused_radius.inc"
