// The block interpreter for the baseline instruction set.
#include <cmath>
#include <cstddef>

#include <xsimd/xsimd.hpp>

#include "block_program.hpp"

#define MATHCHAN_RUNNER_NS baseline
#include "block_runner.inc"
