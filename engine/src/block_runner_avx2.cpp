// The block interpreter for AVX2 + FMA (chosen at run time when the CPU has them).
#include <cmath>
#include <cstddef>

#include <xsimd/xsimd.hpp>

#include "block_program.hpp"

#define MATHCHAN_RUNNER_NS avx2
#include "block_runner.inc"
