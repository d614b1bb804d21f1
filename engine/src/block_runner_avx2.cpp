// The block interpreter for AVX2 + FMA (chosen at run time when the CPU has them).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

#include "block_program.hpp"

#define MATHCHAN_RUNNER_NS avx2
#include "block_runner.inc"
