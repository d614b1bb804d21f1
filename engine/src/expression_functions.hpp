#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace mathchan::detail {

// How a function maps the dimensions of its arguments to the dimension of its result.
enum class DimensionRule {
  kSame,           // f(x) has the dimension of x (abs, floor, ...)
  kAllSame,        // every argument and the result share one dimension (min, max, hypot, clamp)
  kDimensionless,  // result is a pure number, arguments anything (sign, isnan, comparisons)
  kAngleIn,        // argument is an angle or a number; result a number (sin, cos, tan)
  kAngleOut,       // argument is a number (or two of one dimension); result an angle (atan2)
  kPureNumber,     // argument must be a number; result a number (exp, log)
  kSqrt,           // halves every exponent
  kIf,             // first argument anything, the other two and the result share a dimension
  kBitwise,        // integers: anything in, number out
};

// One block kernel: `slots[0..argc)` hold the arguments for `n` samples; the result goes into
// slots[0].
using BlockKernel = void (*)(double* const* slots, int argc, std::size_t n);

// A vectorised block kernel of the block runner (block_runner.inc), or none: then `kernel`.
enum class VectorKernel { kNone, kSin, kCos, kSinDeg, kCosDeg, kSqrt, kAbs };

// A function callable from expressions. `raw` is the scalar function pointer muparser stores in
// its bytecode; argc < 0 means variadic with at least -argc arguments.
struct FunctionDef {
  std::string_view name;
  int argc;
  void (*raw)();
  DimensionRule rule;
  BlockKernel kernel;
  bool exact;  // the block kernels give the scalar function's result bit for bit
  VectorKernel vector = VectorKernel::kNone;
};

// Every function of the standard dialect (muparser's built-ins are replaced by these).
std::span<const FunctionDef> standard_functions();
// VBOX Tools functions that differ from the standard ones (degrees), keyed by lower-case name.
std::span<const FunctionDef> vbox_functions();
// Binary operators added to muparser: %, &, | (as FunctionDefs with argc 2), and unary "!".
std::span<const FunctionDef> extra_operators();

// Kernels of the built-in operators of muparser's bytecode.
void kernel_pow(double* base, const double* exponent, std::size_t n);

}  // namespace mathchan::detail
