#include "expression_functions.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace mathchan::detail {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using F1 = double (*)(double);
using F2 = double (*)(double, double);
using F3 = double (*)(double, double, double);
using FN = double (*)(const double*, int);

template <typename F>
void (*erase(F f))() {
  return reinterpret_cast<void (*)()>(f);
}

double wrap360(double x) {
  double r = std::fmod(x, 360.0);
  if (r < 0.0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}
double wrap180(double x) {
  const double r = wrap360(x);
  return r >= 180.0 ? r - 360.0 : r;
}
std::int64_t to_bits(double x) { return static_cast<std::int64_t>(x); }
bool bit_args_ok(double a, double b) {
  constexpr double kLimit = 9.0e18;
  return std::isfinite(a) && std::isfinite(b) && std::fabs(a) < kLimit && std::fabs(b) < kLimit;
}

// Scalar functions, the reference both evaluation paths agree with.
double f_sin(double x) { return std::sin(x); }
double f_cos(double x) { return std::cos(x); }
double f_tan(double x) { return std::tan(x); }
double f_asin(double x) { return std::asin(x); }
double f_acos(double x) { return std::acos(x); }
double f_atan(double x) { return std::atan(x); }
double f_sinh(double x) { return std::sinh(x); }
double f_cosh(double x) { return std::cosh(x); }
double f_tanh(double x) { return std::tanh(x); }
double f_asinh(double x) { return std::asinh(x); }
double f_acosh(double x) { return std::acosh(x); }
double f_atanh(double x) { return std::atanh(x); }
double f_exp(double x) { return std::exp(x); }
double f_log(double x) { return std::log(x); }
double f_log2(double x) { return std::log2(x); }
double f_log10(double x) { return std::log10(x); }
double f_sqrt(double x) { return std::sqrt(x); }
double f_abs(double x) { return std::fabs(x); }
double f_sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }
double f_floor(double x) { return std::floor(x); }
double f_ceil(double x) { return std::ceil(x); }
double f_round(double x) { return std::round(x); }
double f_rint(double x) { return std::rint(x); }
double f_integer(double x) { return std::trunc(x); }
double f_modf(double x) { return x - std::trunc(x); }
double f_deg(double x) { return x / kDeg; }
double f_rad(double x) { return x * kDeg; }
double f_heaviside(double x) {
  if (std::isnan(x)) return x;
  return x < 0.0 ? 0.0 : (x > 0.0 ? 1.0 : 0.5);
}
double f_isnan(double x) { return std::isnan(x) ? 1.0 : 0.0; }
double f_wrap360(double x) { return wrap360(x); }
double f_wrap180(double x) { return wrap180(x); }
double f_angle_diff(double a, double b) { return wrap180(a - b); }
double f_hypot(double a, double b) { return std::hypot(a, b); }
double f_atan2(double y, double x) { return std::atan2(y, x); }
double f_fmod(double a, double b) { return std::fmod(a, b); }
double f_xor(double a, double b) {
  return bit_args_ok(a, b) ? static_cast<double>(to_bits(a) ^ to_bits(b)) : kNaN;
}
double f_bitand(double a, double b) {
  return bit_args_ok(a, b) ? static_cast<double>(to_bits(a) & to_bits(b)) : kNaN;
}
double f_bitor(double a, double b) {
  return bit_args_ok(a, b) ? static_cast<double>(to_bits(a) | to_bits(b)) : kNaN;
}
double f_not(double x) { return std::isnan(x) ? x : (x == 0.0 ? 1.0 : 0.0); }
double f_neg(double x) { return -x; }
double f_plus(double x) { return x; }
double f_clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
double f_if(double c, double a, double b) { return std::isnan(c) ? c : (c != 0.0 ? a : b); }
double f_min(const double* v, int n) {
  double r = v[0];
  for (int i = 0; i < n; ++i) {
    if (std::isnan(v[i])) return v[i];
    if (v[i] < r) r = v[i];
  }
  return r;
}
double f_max(const double* v, int n) {
  double r = v[0];
  for (int i = 0; i < n; ++i) {
    if (std::isnan(v[i])) return v[i];
    if (v[i] > r) r = v[i];
  }
  return r;
}
double f_sum(const double* v, int n) {
  double r = v[0];
  for (int i = 1; i < n; ++i) r += v[i];
  return r;
}
double f_avg(const double* v, int n) { return f_sum(v, n) / n; }

// VBOX Tools: angles in degrees.
double v_sin(double x) { return std::sin(x * kDeg); }
double v_cos(double x) { return std::cos(x * kDeg); }
double v_tan(double x) { return std::tan(x * kDeg); }
double v_asin(double x) { return std::asin(x) / kDeg; }
double v_acos(double x) { return std::acos(x) / kDeg; }
double v_atan(double x) { return std::atan(x) / kDeg; }
double v_atan2(double y, double x) { return std::atan2(y, x) / kDeg; }

// Generic kernels: the scalar function per sample (bit for bit).
template <F1 f>
void loop1(double* const* s, int, std::size_t n) {
  double* a = s[0];
  for (std::size_t i = 0; i < n; ++i) a[i] = f(a[i]);
}
template <F2 f>
void loop2(double* const* s, int, std::size_t n) {
  double* a = s[0];
  const double* b = s[1];
  for (std::size_t i = 0; i < n; ++i) a[i] = f(a[i], b[i]);
}
template <F3 f>
void loop3(double* const* s, int, std::size_t n) {
  double* a = s[0];
  const double* b = s[1];
  const double* c = s[2];
  for (std::size_t i = 0; i < n; ++i) a[i] = f(a[i], b[i], c[i]);
}
template <FN f>
void loopn(double* const* s, int argc, std::size_t n) {
  double args[64] = {};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < argc; ++k) args[k] = s[k][i];
    s[0][i] = f(args, argc);
  }
}

using R = DimensionRule;

const FunctionDef kStandard[] = {
    {"sin", 1, erase(&f_sin), R::kAngleIn, &loop1<f_sin>, false, VectorKernel::kSin},
    {"cos", 1, erase(&f_cos), R::kAngleIn, &loop1<f_cos>, false, VectorKernel::kCos},
    {"tan", 1, erase(&f_tan), R::kAngleIn, &loop1<f_tan>, true},
    {"asin", 1, erase(&f_asin), R::kAngleOut, &loop1<f_asin>, true},
    {"acos", 1, erase(&f_acos), R::kAngleOut, &loop1<f_acos>, true},
    {"atan", 1, erase(&f_atan), R::kAngleOut, &loop1<f_atan>, true},
    {"sinh", 1, erase(&f_sinh), R::kPureNumber, &loop1<f_sinh>, true},
    {"cosh", 1, erase(&f_cosh), R::kPureNumber, &loop1<f_cosh>, true},
    {"tanh", 1, erase(&f_tanh), R::kPureNumber, &loop1<f_tanh>, true},
    {"asinh", 1, erase(&f_asinh), R::kPureNumber, &loop1<f_asinh>, true},
    {"acosh", 1, erase(&f_acosh), R::kPureNumber, &loop1<f_acosh>, true},
    {"atanh", 1, erase(&f_atanh), R::kPureNumber, &loop1<f_atanh>, true},
    {"exp", 1, erase(&f_exp), R::kPureNumber, &loop1<f_exp>, true},
    {"log", 1, erase(&f_log), R::kPureNumber, &loop1<f_log>, true},
    {"ln", 1, erase(&f_log), R::kPureNumber, &loop1<f_log>, true},
    {"log2", 1, erase(&f_log2), R::kPureNumber, &loop1<f_log2>, true},
    {"log10", 1, erase(&f_log10), R::kPureNumber, &loop1<f_log10>, true},
    {"sqrt", 1, erase(&f_sqrt), R::kSqrt, &loop1<f_sqrt>, true, VectorKernel::kSqrt},
    {"abs", 1, erase(&f_abs), R::kSame, &loop1<f_abs>, true, VectorKernel::kAbs},
    {"sign", 1, erase(&f_sign), R::kDimensionless, &loop1<f_sign>, true},
    {"floor", 1, erase(&f_floor), R::kSame, &loop1<f_floor>, true},
    {"ceil", 1, erase(&f_ceil), R::kSame, &loop1<f_ceil>, true},
    {"round", 1, erase(&f_round), R::kSame, &loop1<f_round>, true},
    {"rint", 1, erase(&f_rint), R::kSame, &loop1<f_rint>, true},
    {"integer", 1, erase(&f_integer), R::kSame, &loop1<f_integer>, true},
    {"modf", 1, erase(&f_modf), R::kSame, &loop1<f_modf>, true},
    {"deg", 1, erase(&f_deg), R::kAngleOut, &loop1<f_deg>, true},
    {"rad", 1, erase(&f_rad), R::kAngleOut, &loop1<f_rad>, true},
    {"heaviside", 1, erase(&f_heaviside), R::kDimensionless, &loop1<f_heaviside>, true},
    {"isnan", 1, erase(&f_isnan), R::kDimensionless, &loop1<f_isnan>, true},
    {"wrap360", 1, erase(&f_wrap360), R::kSame, &loop1<f_wrap360>, true},
    {"wrap180", 1, erase(&f_wrap180), R::kSame, &loop1<f_wrap180>, true},
    {"angle_diff", 2, erase(&f_angle_diff), R::kAllSame, &loop2<f_angle_diff>, true},
    {"hypot", 2, erase(&f_hypot), R::kAllSame, &loop2<f_hypot>, true},
    {"atan2", 2, erase(&f_atan2), R::kAngleOut, &loop2<f_atan2>, true},
    {"fmod", 2, erase(&f_fmod), R::kAllSame, &loop2<f_fmod>, true},
    {"xor", 2, erase(&f_xor), R::kBitwise, &loop2<f_xor>, true},
    {"clamp", 3, erase(&f_clamp), R::kAllSame, &loop3<f_clamp>, true},
    {"if", 3, erase(&f_if), R::kIf, &loop3<f_if>, true},
    {"min", -1, erase(&f_min), R::kAllSame, &loopn<f_min>, true},
    {"max", -1, erase(&f_max), R::kAllSame, &loopn<f_max>, true},
    {"sum", -1, erase(&f_sum), R::kAllSame, &loopn<f_sum>, true},
    {"avg", -1, erase(&f_avg), R::kAllSame, &loopn<f_avg>, true},
};

const FunctionDef kVbox[] = {
    {"sin", 1, erase(&v_sin), R::kAngleIn, &loop1<v_sin>, false, VectorKernel::kSinDeg},
    {"cos", 1, erase(&v_cos), R::kAngleIn, &loop1<v_cos>, false, VectorKernel::kCosDeg},
    {"tan", 1, erase(&v_tan), R::kAngleIn, &loop1<v_tan>, true},
    {"asin", 1, erase(&v_asin), R::kAngleOut, &loop1<v_asin>, true},
    {"arcsin", 1, erase(&v_asin), R::kAngleOut, &loop1<v_asin>, true},
    {"acos", 1, erase(&v_acos), R::kAngleOut, &loop1<v_acos>, true},
    {"arccos", 1, erase(&v_acos), R::kAngleOut, &loop1<v_acos>, true},
    {"atan", 1, erase(&v_atan), R::kAngleOut, &loop1<v_atan>, true},
    {"arctan", 1, erase(&v_atan), R::kAngleOut, &loop1<v_atan>, true},
    {"atan2", 2, erase(&v_atan2), R::kAngleOut, &loop2<v_atan2>, true},
    {"log", 1, erase(&f_log10), R::kPureNumber, &loop1<f_log10>, true},
    {"int", 1, erase(&f_integer), R::kSame, &loop1<f_integer>, true},
};

const FunctionDef kOperators[] = {
    {"%", 2, erase(&f_fmod), R::kAllSame, &loop2<f_fmod>, true},
    {"&", 2, erase(&f_bitand), R::kBitwise, &loop2<f_bitand>, true},
    {"|", 2, erase(&f_bitor), R::kBitwise, &loop2<f_bitor>, true},
    {"!", 1, erase(&f_not), R::kDimensionless, &loop1<f_not>, true},
    {"-", 1, erase(&f_neg), R::kSame, &loop1<f_neg>, true},
    {"+", 1, erase(&f_plus), R::kSame, &loop1<f_plus>, true},
};

}  // namespace

std::span<const FunctionDef> standard_functions() { return kStandard; }
std::span<const FunctionDef> vbox_functions() { return kVbox; }
std::span<const FunctionDef> extra_operators() { return kOperators; }

void kernel_pow(double* base, const double* exponent, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) base[i] = std::pow(base[i], exponent[i]);
}

}  // namespace mathchan::detail
