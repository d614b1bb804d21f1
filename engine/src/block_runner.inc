// The block interpreter of BlockProgram, compiled once per instruction set: included by
// block_runner_baseline.cpp and block_runner_avx2.cpp with MATHCHAN_RUNNER_NS set. Everything
// here is in an arch-specific namespace and uses raw loops and xsimd batches of that arch only,
// so no inline function compiled for AVX2 can be picked up by the baseline code.

namespace mathchan::detail::MATHCHAN_RUNNER_NS {

namespace {

// Vectorised kernels: xsimd batches, scalar tail through the same batch code.
using Batch = xsimd::batch<double>;
constexpr std::size_t kLanes = Batch::size;

template <typename Op>
void vec1(const double* src, double* dst, std::size_t n, Op op) {
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) op(Batch::load_unaligned(src + i)).store_unaligned(dst + i);
  if (i < n) {
    alignas(64) double tail[kLanes] = {};
    for (std::size_t k = 0; i + k < n; ++k) tail[k] = src[i + k];
    const Batch r = op(Batch::load_aligned(tail));
    r.store_aligned(tail);
    for (std::size_t k = 0; i + k < n; ++k) dst[i + k] = tail[k];
  }
}

// sin and cos for a batch: Cody-Waite reduction by pi/2 in three parts (fdlibm's constants,
// exact products for |x| < 2^20 * pi/2) and fdlibm's kernel polynomials with the reduction's
// tail; within 1 ulp of libm. Larger arguments go through libm sample by sample.
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_2t = 2.02226624879595063154e-21;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kPio2_3t = 8.47842766036889956997e-32;
constexpr double kReductionLimit = 1.6e6;
// 1.5 * 2^52: adding it rounds to an integer k, which then sits in the low mantissa bits.
constexpr double kRoundingShift = 6755399441055744.0;

[[gnu::always_inline]] inline Batch kernel_sin(Batch x, Batch y) {
  const Batch z = x * x;
  const Batch v = z * x;
  const Batch r =
      Batch(8.33333333332248946124e-03) +
      z * (Batch(-1.98412698298579493134e-04) +
           z * (Batch(2.75573137070700676789e-06) +
                z * (Batch(-2.50507602534068634195e-08) + z * Batch(1.58969099521155010221e-10))));
  return x - ((z * (Batch(0.5) * y - v * r) - y) - v * Batch(-1.66666666666666324348e-01));
}

[[gnu::always_inline]] inline Batch kernel_cos(Batch x, Batch y) {
  const Batch z = x * x;
  const Batch r = z * (Batch(4.16666666666666019037e-02) +
                       z * (Batch(-1.38888888888741095749e-03) +
                            z * (Batch(2.48015872894767294178e-05) +
                                 z * (Batch(-2.75573143513906633035e-07) +
                                      z * (Batch(2.08757232129817482790e-09) +
                                           z * Batch(-1.13596475577881948265e-11))))));
  const Batch hz = Batch(0.5) * z;
  const Batch w = Batch(1.0) - hz;
  return w + (((Batch(1.0) - w) - hz) + (z * r - x * y));
}

// phase 0 gives sin, phase 1 gives cos (cos x = sin(x + pi/2): one quadrant further). A batch
// whose lanes share the parity of their quadrant, as the samples of a slowly changing angle do,
// evaluates one kernel polynomial instead of both.
template <int kPhase>
[[gnu::always_inline]] inline Batch sin_cos(Batch x) {
  const Batch shifted = x * Batch(kTwoOverPi) + Batch(kRoundingShift);
  const Batch k = shifted - Batch(kRoundingShift);
  Batch r = x - k * Batch(kPio2_1);
  Batch t = r;
  Batch w = k * Batch(kPio2_2);
  r = t - w;
  w = k * Batch(kPio2_2t) - ((t - r) - w);
  t = r;
  w = k * Batch(kPio2_3);
  r = t - w;
  w = k * Batch(kPio2_3t) - ((t - r) - w);
  const Batch y0 = r - w;
  const Batch y1 = (r - y0) - w;
  // The two low bits of the shifted value are (k + phase) mod 4, also for negative k.
  const Batch quadrant = shifted + Batch(static_cast<double>(kPhase));
  const Batch bit0 = xsimd::bitwise_cast<Batch>(xsimd::batch<std::int64_t>(1));
  const Batch bit1 = xsimd::bitwise_cast<Batch>(xsimd::batch<std::int64_t>(2));
  const auto odd = (quadrant & bit0) != Batch(0.0);
  const auto negative = (quadrant & bit1) != Batch(0.0);
  Batch v;
  if (xsimd::all(odd)) {
    v = kernel_cos(y0, y1);
  } else if (xsimd::none(odd)) {
    v = kernel_sin(y0, y1);
  } else {
    v = xsimd::select(odd, kernel_cos(y0, y1), kernel_sin(y0, y1));
  }
  return xsimd::select(negative, -v, v);
}

// sin (phase 0) or cos (phase 1) of src[0..n) into dst; a batch with an argument beyond the
// reduction's range goes through libm.
template <int kPhase, bool kDegrees>
void trig_block(const double* src, double* dst, std::size_t n) {
  alignas(64) double lanes[kLanes];
  for (std::size_t i = 0; i < n; i += kLanes) {
    const std::size_t m = std::min(kLanes, n - i);
    Batch x;
    if (m == kLanes) {
      x = Batch::load_unaligned(src + i);
    } else {
      for (std::size_t k = 0; k < kLanes; ++k) lanes[k] = k < m ? src[i + k] : 0.0;
      x = Batch::load_aligned(lanes);
    }
    if constexpr (kDegrees) x = x * Batch(kDeg);
    if (xsimd::any(xsimd::abs(x) > Batch(kReductionLimit))) {
      x.store_aligned(lanes);
      for (std::size_t k = 0; k < m; ++k) {
        dst[i + k] = kPhase == 0 ? std::sin(lanes[k]) : std::cos(lanes[k]);
      }
      continue;
    }
    const Batch v = sin_cos<kPhase>(x);
    if (m == kLanes) {
      v.store_unaligned(dst + i);
    } else {
      v.store_aligned(lanes);
      for (std::size_t k = 0; k < m; ++k) dst[i + k] = lanes[k];
    }
  }
}

void vector_kernel(VectorKernel kernel, const double* src, double* dst, std::size_t n) {
  switch (kernel) {
    case VectorKernel::kSin: trig_block<0, false>(src, dst, n); break;
    case VectorKernel::kCos: trig_block<1, false>(src, dst, n); break;
    case VectorKernel::kSinDeg: trig_block<0, true>(src, dst, n); break;
    case VectorKernel::kCosDeg: trig_block<1, true>(src, dst, n); break;
    case VectorKernel::kSqrt: vec1(src, dst, n, [](Batch x) { return xsimd::sqrt(x); }); break;
    case VectorKernel::kAbs: vec1(src, dst, n, [](Batch x) { return xsimd::abs(x); }); break;
    case VectorKernel::kNone: break;
  }
}

template <typename Op>
void binary(BlockSlot& x, const BlockSlot& y, std::size_t n, Op op) {
  double* out = x.buf;
  if (x.scalar && y.scalar) {
    x.value = op(x.value, y.value);
    return;
  }
  if (x.scalar) {
    const double a = x.value;
    const double* b = y.data;
    for (std::size_t i = 0; i < n; ++i) out[i] = op(a, b[i]);
  } else if (y.scalar) {
    const double* a = x.data;
    const double b = y.value;
    for (std::size_t i = 0; i < n; ++i) out[i] = op(a[i], b);
  } else {
    const double* a = x.data;
    const double* b = y.data;
    for (std::size_t i = 0; i < n; ++i) out[i] = op(a[i], b[i]);
  }
  x.scalar = false;
  x.data = out;
}

// Copies a view or a scalar into the slot's own buffer.
void materialise(BlockSlot& s, std::size_t n) {
  if (s.scalar) {
    for (std::size_t i = 0; i < n; ++i) s.buf[i] = s.value;
  } else if (s.data != s.buf) {
    for (std::size_t i = 0; i < n; ++i) s.buf[i] = s.data[i];
  }
  s.scalar = false;
  s.data = s.buf;
}

}  // namespace

void run_block(const BlockProgram::Instr* code, std::size_t count, BlockSlot* stack,
               const double* const* inputs, std::size_t start, std::size_t len) {
  using Code = BlockProgram::Code;
  double* args[64];
  std::size_t top = 0;  // number of entries on the stack
  for (std::size_t k = 0; k < count; ++k) {
    const BlockProgram::Instr& in = code[k];
    switch (in.code) {
      case Code::kVar: {
        BlockSlot& s = stack[top++];
        s.scalar = false;
        s.data = inputs[in.var] + start;
        break;
      }
      case Code::kVal: {
        BlockSlot& s = stack[top++];
        s.scalar = true;
        s.value = in.a;
        break;
      }
      case Code::kVarMul:
      case Code::kVarPow2:
      case Code::kVarPow3:
      case Code::kVarPow4: {
        BlockSlot& s = stack[top++];
        const double* x = inputs[in.var] + start;
        double* o = s.buf;
        if (in.code == Code::kVarMul) {
          const double a = in.a;
          const double b = in.b;
          for (std::size_t i = 0; i < len; ++i) o[i] = x[i] * a + b;
        } else if (in.code == Code::kVarPow2) {
          for (std::size_t i = 0; i < len; ++i) o[i] = x[i] * x[i];
        } else if (in.code == Code::kVarPow3) {
          for (std::size_t i = 0; i < len; ++i) o[i] = x[i] * x[i] * x[i];
        } else {
          for (std::size_t i = 0; i < len; ++i) o[i] = x[i] * x[i] * x[i] * x[i];
        }
        s.scalar = false;
        s.data = o;
        break;
      }
      case Code::kFunc: {
        const std::size_t argc = static_cast<std::size_t>(in.argc);
        const std::size_t first = top - argc;
        if (in.fn->vector != VectorKernel::kNone) {
          // One argument, read where it is (an input's view or a buffer), result in the buffer.
          BlockSlot& s = stack[first];
          if (s.scalar) materialise(s, len);
          vector_kernel(in.fn->vector, s.data, s.buf, len);
          s.data = s.buf;
          top = first + 1;
          break;
        }
        for (std::size_t j = 0; j < argc; ++j) {
          BlockSlot& s = stack[first + j];
          if (j == 0 || s.scalar) materialise(s, len);
          args[j] = const_cast<double*>(s.data);
        }
        in.fn->kernel(args, in.argc, len);
        top = first + 1;
        break;
      }
      default: {
        BlockSlot& x = stack[top - 2];
        const BlockSlot& y = stack[top - 1];
        --top;
        switch (in.code) {
          case Code::kLe: binary(x, y, len, [](double a, double b) { return a <= b ? 1.0 : 0.0; }); break;
          case Code::kGe: binary(x, y, len, [](double a, double b) { return a >= b ? 1.0 : 0.0; }); break;
          case Code::kNeq: binary(x, y, len, [](double a, double b) { return a != b ? 1.0 : 0.0; }); break;
          case Code::kEq: binary(x, y, len, [](double a, double b) { return a == b ? 1.0 : 0.0; }); break;
          case Code::kLt: binary(x, y, len, [](double a, double b) { return a < b ? 1.0 : 0.0; }); break;
          case Code::kGt: binary(x, y, len, [](double a, double b) { return a > b ? 1.0 : 0.0; }); break;
          case Code::kAdd: binary(x, y, len, [](double a, double b) { return a + b; }); break;
          case Code::kSub: binary(x, y, len, [](double a, double b) { return a - b; }); break;
          case Code::kMul: binary(x, y, len, [](double a, double b) { return a * b; }); break;
          case Code::kDiv: binary(x, y, len, [](double a, double b) { return a / b; }); break;
          case Code::kPow: binary(x, y, len, [](double a, double b) { return std::pow(a, b); }); break;
          case Code::kLand:
            binary(x, y, len, [](double a, double b) { return ((a != 0.0) & (b != 0.0)) ? 1.0 : 0.0; });
            break;
          default:
            binary(x, y, len, [](double a, double b) { return ((a != 0.0) | (b != 0.0)) ? 1.0 : 0.0; });
            break;
        }
        break;
      }
    }
  }
}

}  // namespace mathchan::detail::MATHCHAN_RUNNER_NS
