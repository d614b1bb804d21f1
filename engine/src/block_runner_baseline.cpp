// The block interpreter for the baseline instruction set.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

#include "block_program.hpp"

#define MATHCHAN_RUNNER_NS baseline
#include "block_runner.inc"
