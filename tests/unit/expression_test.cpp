#include "mathchan/expression.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::Dialect;
using mathchan::EvaluationPath;
using mathchan::Expression;
using mathchan::ExpressionError;
using mathchan::ExpressionOptions;
using ::testing::HasSubstr;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

// Samples of three inputs a, b, c: signs, zeros, fractions, large values and NaN.
struct Inputs {
  std::vector<double> a, b, c;
  Inputs() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> wide(-400.0, 400.0);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    a = {0.0, -0.0, 1.0, -1.0, 2.5, -2.5, 0.5, 179.9, -180.0, 360.0, 725.0, 1e-9, 3.0, kNaN};
    b = {1.0, 2.0, 3.0, -3.0, 0.5, 4.0, -0.25, 90.0, 45.0, 7.0, -2.0, 1.0, 0.0, 1.0};
    c = {0.5, -0.5, 0.0, 0.25, 0.75, -1.0, 1.0, 0.1, -0.9, 0.3, 0.6, -0.6, 0.2, 0.4};
    for (int i = 0; i < 1500; ++i) {  // spans several blocks and a partial one
      a.push_back(wide(rng));
      b.push_back(wide(rng));
      c.push_back(unit(rng));
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

std::vector<double> run(const Expression& e, EvaluationPath path) {
  const Inputs& in = inputs();
  std::vector<std::span<const double>> arrays;
  for (const auto& name : e.variables()) {
    if (name == "a") arrays.emplace_back(in.a);
    if (name == "b") arrays.emplace_back(in.b);
    if (name == "c") arrays.emplace_back(in.c);
  }
  EXPECT_EQ(arrays.size(), e.variables().size()) << e.text();
  return e.evaluate(arrays, in.a.size(), path);
}

std::int64_t ulp_distance(double x, double y) {
  if (std::isnan(x) && std::isnan(y)) return 0;
  if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<std::int64_t>::max();
  if (x == y) return 0;
  auto key = [](double v) {
    const auto bits = std::bit_cast<std::int64_t>(v);
    return bits < 0 ? std::numeric_limits<std::int64_t>::min() - bits : bits;
  };
  const std::int64_t d = key(x) - key(y);
  return d < 0 ? -d : d;
}

struct Case {
  const char* text;
  std::function<double(double, double, double)> expected;
  Dialect dialect = Dialect::kStandard;
};

double wrap360(double x) {
  double r = std::fmod(x, 360.0);
  if (r < 0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}
double wrap180(double x) {
  const double r = wrap360(x);
  return r >= 180.0 ? r - 360.0 : r;
}
double truth(bool v) { return v ? 1.0 : 0.0; }
double nan_or(double x, double v) { return std::isnan(x) ? x : v; }
double bits(double x, double y, int op) {
  if (!std::isfinite(x) || !std::isfinite(y)) return kNaN;
  const auto i = static_cast<std::int64_t>(x);
  const auto j = static_cast<std::int64_t>(y);
  return static_cast<double>(op == 0 ? (i & j) : op == 1 ? (i | j) : (i ^ j));
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"a + b", [](double a, double b, double) { return a + b; }},
      {"a - b", [](double a, double b, double) { return a - b; }},
      {"a * b", [](double a, double b, double) { return a * b; }},
      {"a / b", [](double a, double b, double) { return a / b; }},
      {"a ^ 2", [](double a, double, double) { return a * a; }},
      {"c ^ b", [](double, double b, double c) { return std::pow(c, b); }},
      {"-a", [](double a, double, double) { return -a; }},
      {"2 * a + 1", [](double a, double, double) { return a * 2 + 1; }},
      {"a % b", [](double a, double b, double) { return std::fmod(a, b); }},
      {"a < b", [](double a, double b, double) { return truth(a < b); }},
      {"a <= b", [](double a, double b, double) { return truth(a <= b); }},
      {"a > b", [](double a, double b, double) { return truth(a > b); }},
      {"a >= b", [](double a, double b, double) { return truth(a >= b); }},
      {"a == b", [](double a, double b, double) { return truth(a == b); }},
      {"a != b", [](double a, double b, double) { return truth(a != b); }},
      {"a&&b", [](double a, double b, double) { return truth(a != 0 && b != 0); }},
      {"a||c", [](double a, double, double c) { return truth(a != 0 || c != 0); }},
      {"!a", [](double a, double, double) { return nan_or(a, truth(a == 0)); }},
      {"a & b", [](double a, double b, double) { return bits(a, b, 0); }},
      {"a | b", [](double a, double b, double) { return bits(a, b, 1); }},
      {"xor(a, b)", [](double a, double b, double) { return bits(a, b, 2); }},
      {"a > b ? a : b", [](double a, double b, double) { return a > b ? a : b; }},
      {"if(a > b, a, b)",
       [](double a, double b, double) { return nan_or(a > b ? a : b, a > b ? a : b); }},
      {"abs(a)", [](double a, double, double) { return std::fabs(a); }},
      {"sign(a)", [](double a, double, double) { return a > 0   ? 1.0
                                                        : a < 0 ? -1.0
                                                                : a; }},
      {"min(a, b)", [](double a, double b, double) { return nan_or(a, std::min(a, b)); }},
      {"max(a, b, 3)",
       [](double a, double b, double) {
         return nan_or(a, std::max({a, b, 3.0}));
       }},
      {"hypot(a, b)", [](double a, double b, double) { return std::hypot(a, b); }},
      {"atan2(a, b)", [](double a, double b, double) { return std::atan2(a, b); }},
      {"deg(c)", [](double, double, double c) { return c / kDeg; }},
      {"rad(a)", [](double a, double, double) { return a * kDeg; }},
      {"clamp(a, -10, 10)",
       [](double a, double, double) { return a < -10 ? -10 : (a > 10 ? 10 : a); }},
      {"heaviside(a)",
       [](double a, double, double) {
         return nan_or(a, a < 0 ? 0.0 : a > 0 ? 1.0 : 0.5);
       }},
      {"integer(a)", [](double a, double, double) { return std::trunc(a); }},
      {"modf(a)", [](double a, double, double) { return a - std::trunc(a); }},
      {"floor(a)", [](double a, double, double) { return std::floor(a); }},
      {"ceil(a)", [](double a, double, double) { return std::ceil(a); }},
      {"round(a)", [](double a, double, double) { return std::round(a); }},
      {"wrap360(a)", [](double a, double, double) { return wrap360(a); }},
      {"wrap180(a)", [](double a, double, double) { return wrap180(a); }},
      {"angle_diff(a, b)", [](double a, double b, double) { return wrap180(a - b); }},
      {"sqrt(abs(a))", [](double a, double, double) { return std::sqrt(std::fabs(a)); }},
      {"sin(a)", [](double a, double, double) { return std::sin(a); }},
      {"cos(a)", [](double a, double, double) { return std::cos(a); }},
      {"tan(c)", [](double, double, double c) { return std::tan(c); }},
      {"asin(c)", [](double, double, double c) { return std::asin(c); }},
      {"acos(c)", [](double, double, double c) { return std::acos(c); }},
      {"atan(a)", [](double a, double, double) { return std::atan(a); }},
      {"exp(c)", [](double, double, double c) { return std::exp(c); }},
      {"log(abs(a))", [](double a, double, double) { return std::log(std::fabs(a)); }},
      {"log10(abs(a))", [](double a, double, double) { return std::log10(std::fabs(a)); }},
      {"isnan(a)", [](double a, double, double) { return truth(std::isnan(a)); }},
      {"G * PI", [](double, double, double) { return 9.80665 * std::numbers::pi; }},
      {"SIN(a)", [](double a, double, double) { return std::sin(a * kDeg); }, Dialect::kVbox},
      {"Cos(a)", [](double a, double, double) { return std::cos(a * kDeg); }, Dialect::kVbox},
      {"TAN(c)", [](double, double, double c) { return std::tan(c * kDeg); }, Dialect::kVbox},
      {"ARCTAN(c)", [](double, double, double c) { return std::atan(c) / kDeg; }, Dialect::kVbox},
      {"ARCSIN(c)", [](double, double, double c) { return std::asin(c) / kDeg; }, Dialect::kVbox},
      {"ARCCOS(c)", [](double, double, double c) { return std::acos(c) / kDeg; }, Dialect::kVbox},
      {"ATAN2(a, b)", [](double a, double b, double) { return std::atan2(a, b) / kDeg; },
       Dialect::kVbox},
      {"SQRT(ABS(a))", [](double a, double, double) { return std::sqrt(std::fabs(a)); },
       Dialect::kVbox},
      {"LOG(ABS(a))", [](double a, double, double) { return std::log10(std::fabs(a)); },
       Dialect::kVbox},
      {"LN(ABS(a))", [](double a, double, double) { return std::log(std::fabs(a)); },
       Dialect::kVbox},
      {"INT(a)", [](double a, double, double) { return std::trunc(a); }, Dialect::kVbox},
      {"EXP(c)", [](double, double, double c) { return std::exp(c); }, Dialect::kVbox},
      {"MIN(a, b)", [](double a, double b, double) { return nan_or(a, std::min(a, b)); },
       Dialect::kVbox},
      {"SQRT((3.99^2)+(b^2)-2*3.99*b*cos(a))",
       [](double a, double b,
          double) { return std::sqrt(3.99 * 3.99 + b * b - 2 * 3.99 * b * std::cos(a * kDeg)); },
       Dialect::kVbox},
  };
  return all;
}

Expression compile(const Case& c) {
  ExpressionOptions options;
  options.dialect = c.dialect;
  return Expression(c.text, options);
}

ExpressionError error_of(const std::string& text, ExpressionOptions options = {}) {
  try {
    Expression e(text, std::move(options));
  } catch (const ExpressionError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for '" << text << "'";
  return ExpressionError("none");
}

}  // namespace

TEST(Expression, EveryFunctionAndOperatorMatchesDirectComputation) {
  const Inputs& in = inputs();
  for (const Case& c : cases()) {
    const Expression e = compile(c);
    const std::vector<double> got = run(e, EvaluationPath::kMuparser);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double want = c.expected(in.a[i], in.b[i], in.c[i]);
      ASSERT_LE(ulp_distance(got[i], want), 0)
          << c.text << " at a=" << in.a[i] << " b=" << in.b[i] << " c=" << in.c[i] << ": got "
          << got[i] << ", want " << want;
    }
  }
}

TEST(Expression, BlockKernelsAgreeWithMuparser) {
  const Inputs& in = inputs();
  for (const Case& c : cases()) {
    const Expression e = compile(c);
    if (std::string_view(c.text).find('?') != std::string_view::npos) {
      EXPECT_FALSE(e.has_block_kernels()) << c.text;
      continue;
    }
    ASSERT_TRUE(e.has_block_kernels()) << c.text;
    const std::vector<double> reference = run(e, EvaluationPath::kMuparser);
    const std::vector<double> fast = run(e, EvaluationPath::kBlockKernels);
    // Vectorised sin/cos/tan/atan/exp/log may differ from libm by 2 ulp; all else bit for bit.
    const std::string text = c.text;
    const bool transcendental =
        text.find("sin(") != std::string::npos || text.find("cos(") != std::string::npos ||
        text.find("SIN(") != std::string::npos || text.find("Cos(") != std::string::npos ||
        text.find("TAN(") != std::string::npos || text.find("tan(") != std::string::npos ||
        text.find("ARCTAN(") != std::string::npos || text.find("atan(") != std::string::npos ||
        text.find("exp(") != std::string::npos || text.find("EXP(") != std::string::npos ||
        text.find("log(") != std::string::npos || text.find("LN(") != std::string::npos;
    const std::int64_t allowed = transcendental ? 2 : 0;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_LE(ulp_distance(fast[i], reference[i]), allowed)
          << c.text << " at a=" << in.a[i] << ": " << fast[i] << " vs " << reference[i];
    }
  }
}

TEST(Expression, AutoPathFallsBackToMuparserForTernary) {
  const Expression e("a > b ? a : b", {});
  EXPECT_FALSE(e.has_block_kernels());
  const auto got = run(e, EvaluationPath::kAuto);
  EXPECT_EQ(got[3], -1.0);  // a=-1, b=-3
  EXPECT_THROW((void)run(e, EvaluationPath::kBlockKernels), ExpressionError);
}

TEST(Expression, ListsReferencesWithAliasesAndUnitRequests) {
  ExpressionOptions options;
  options.dialect = Dialect::kVbox;
  options.aliases = {{"YK", "True_Head"}, {"D", "Heading"}};
  options.constants = {{"dx", 1.0}, {"dy", 0.5}};
  const Expression e("90-(yk-D)+ARCTAN(dy/dx) + Speed[m/s] + Speed", options);
  ASSERT_EQ(e.references().size(), 4u);
  EXPECT_EQ(e.references()[0].channel, "True_Head");
  EXPECT_EQ(e.references()[1].channel, "Heading");
  EXPECT_EQ(e.references()[2].channel, "Speed");
  EXPECT_EQ(e.references()[2].unit, "m/s");
  EXPECT_EQ(e.references()[3].unit, "");
  EXPECT_EQ(e.used_constants(), (std::map<std::string, double>{{"dx", 1.0}, {"dy", 0.5}}));
}

TEST(Expression, ConstantsAreCompiledIn) {
  ExpressionOptions options;
  options.constants = {{"k", 2.5}};
  const Expression e("k * a", options);
  const auto got = run(e, EvaluationPath::kAuto);
  EXPECT_EQ(got[2], 2.5);
}

TEST(Expression, OperatorCallsBecomeVariables) {
  ExpressionOptions options;
  options.is_operator = [](std::string_view name) { return name == "derivative" || name == "lp"; };
  const Expression e("-(derivative(lp(heading, 2.5), order=2)) + x", options);
  ASSERT_EQ(e.calls().size(), 1u);
  const auto& call = e.calls()[0];
  EXPECT_EQ(call.op, "derivative");
  EXPECT_EQ(call.offset, 2u);
  ASSERT_EQ(call.arguments.size(), 2u);
  EXPECT_EQ(call.arguments[0].text, "lp(heading, 2.5)");
  EXPECT_EQ(call.arguments[0].offset, 13u);
  EXPECT_EQ(call.arguments[1].name, "order");
  EXPECT_EQ(call.arguments[1].text, "2");
  ASSERT_EQ(e.variables().size(), 2u);
  EXPECT_EQ(e.variables()[0], "x");
  EXPECT_EQ(e.variables()[1], call.variable);
}

TEST(Expression, ErrorsPointAtTheColumn) {
  ExpressionOptions options;
  options.location = {"radius.ch", 7, 20};
  EXPECT_THAT(error_of("a + sinn(b)", options).what(),
              HasSubstr("radius.ch:7:24: unknown function 'sinn' (did you mean"));
  EXPECT_THAT(error_of("a + (b", options).what(), HasSubstr("radius.ch:7:26: missing parenthesis"));
  EXPECT_THAT(error_of("a +* b", options).what(),
              HasSubstr("radius.ch:7:23: unexpected operator \"*\""));
  EXPECT_THAT(error_of("a[furlong]", options).what(),
              HasSubstr("radius.ch:7:22: unknown unit 'furlong'"));
  EXPECT_THAT(error_of("", options).what(), HasSubstr("the expression is empty"));
  EXPECT_THAT(error_of("a, b", options).what(), HasSubstr("exactly one result"));
}

TEST(Expression, VboxNamesAreNotStandardNames) {
  EXPECT_THAT(error_of("ARCTAN(a)").what(), HasSubstr("unknown function 'ARCTAN'"));
}

TEST(Expression, BuiltInConstantsCannotBeRedefined) {
  ExpressionOptions options;
  options.constants = {{"G", 9.81}};
  EXPECT_THAT(error_of("G", options).what(), HasSubstr("constant 'G' is built in"));
}

TEST(Expression, WrongArrayCountIsAnError) {
  const Expression e("a + b", {});
  const std::vector<double> one(3, 1.0);
  const std::vector<std::span<const double>> arrays{one};
  EXPECT_THROW((void)e.evaluate(arrays, 3), ExpressionError);
}

TEST(Expression, EvaluatedTogetherAChainGivesWhatEachGivesAlone) {
  const Inputs& in = inputs();
  const std::size_t n = in.a.size();
  const Expression first("a * 3 + 1", {});
  const Expression second("sin(t) * b", {});
  const Expression third("u - t / c", {});
  // first alone is exact arithmetic: check it against C++ directly.
  std::vector<std::span<const double>> arrays{in.a};
  const auto t = first.evaluate(arrays, n, EvaluationPath::kBlockKernels);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(ulp_distance(t[i], in.a[i] * 3 + 1), 0);
  arrays = {t, in.b};
  const auto u = second.evaluate(arrays, n, EvaluationPath::kBlockKernels);
  arrays = {u, t, in.c};
  const auto v = third.evaluate(arrays, n, EvaluationPath::kBlockKernels);

  const std::vector<mathchan::ExpressionTask> tasks{
      {&first, {{in.a, std::nullopt}}},
      {&second, {{{}, 0}, {in.b, std::nullopt}}},
      {&third, {{{}, 1}, {{}, 0}, {in.c, std::nullopt}}},
  };
  const auto together = mathchan::evaluate_together(tasks, n);
  ASSERT_EQ(together.size(), 3u);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(ulp_distance(together[0][i], t[i]), 0) << i;
    ASSERT_EQ(ulp_distance(together[1][i], u[i]), 0) << i;
    ASSERT_EQ(ulp_distance(together[2][i], v[i]), 0) << i;
  }
}

TEST(Expression, EvaluatedTogetherRefusesWhatItCannotRun) {
  const std::vector<double> x(10, 1.0);
  const Expression add("a + 1", {});
  const Expression ternary("a > 0 ? 1 : 2", {});
  auto message = [&](const std::vector<mathchan::ExpressionTask>& tasks) -> std::string {
    try {
      (void)mathchan::evaluate_together(tasks, x.size());
    } catch (const ExpressionError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_THAT(
      message({{&add, {{{}, 0}}}}),
      HasSubstr("'a + 1': input 'a' is the result of task 0, which is not an earlier task"));
  EXPECT_THAT(message({{&add, {{x, std::nullopt}}}, {&add, {{{}, 1}}}}),
              HasSubstr("task 1, which is not an earlier task"));
  EXPECT_THAT(message({{&add, {}}}), HasSubstr("'a + 1' needs 1 input arrays, got 0"));
  EXPECT_THAT(message({{&add, {{std::span<const double>(x).first(4), std::nullopt}}}}),
              HasSubstr("'a + 1': input 'a' has 4 samples, expected 10"));
  EXPECT_THAT(message({{&ternary, {{x, std::nullopt}}}}),
              HasSubstr("uses a construct the block kernels do not run"));
  EXPECT_THAT(message({{&add, {{x, std::nullopt}}}, {nullptr, {}}}),
              HasSubstr("task 1 has no expression"));
}

TEST(ExpressionUnits, FlagsAddingSpeedToYawRate) {
  const Expression e("Speed + YawRate", {});
  const auto check = e.check_units({"km/h", "deg/s"});
  ASSERT_EQ(check.problems.size(), 1u);
  EXPECT_THAT(check.problems[0],
              HasSubstr("adding 'Speed' (length/time) and 'YawRate' (angle/time)"));
  EXPECT_FALSE(check.dimension.has_value());
}

TEST(ExpressionUnits, RadiusFromSpeedOverYawRateIsALength) {
  const Expression e("Speed[m/s] / YawRate[rad/s]", {});
  const auto check = e.check_units({"m/s", "rad/s"});
  EXPECT_TRUE(check.problems.empty());
  ASSERT_TRUE(check.dimension.has_value());
  EXPECT_EQ(check.dimension->exponents[0], 1);
  EXPECT_EQ(check.dimension->exponents[2], 0);
}

TEST(ExpressionUnits, NumbersAdaptAndSquareRootsHalve) {
  const Expression e("sqrt(3.99^2 + b^2 - 2*3.99*b*cos(a))", {});
  const auto check = e.check_units({"m", "deg"});
  EXPECT_TRUE(check.problems.empty());
  ASSERT_TRUE(check.dimension.has_value());
  EXPECT_EQ(check.dimension->exponents[0], 1);
}

TEST(ExpressionUnits, WholePowersMultiplyTheExponentsUpToAnyRealUnit) {
  const auto cubed = Expression("a^3 * b", {}).check_units({"m", "s"});
  ASSERT_TRUE(cubed.dimension.has_value());
  EXPECT_EQ(cubed.dimension->exponents[0], 3);  // m^3 s
  // A power beyond any unit leaves the dimension unknown (and must not overflow).
  for (const char* text : {"a^1e32", "(a^100)^100", "a^-1e300"}) {
    const auto check = Expression(text, {}).check_units({"m"});
    EXPECT_FALSE(check.dimension.has_value()) << text;
    EXPECT_TRUE(check.problems.empty()) << text;
  }
}

TEST(ExpressionUnits, TrigOfASpeedIsFlagged) {
  const Expression e("cos(Speed)", {});
  const auto check = e.check_units({"km/h"});
  ASSERT_EQ(check.problems.size(), 1u);
  EXPECT_THAT(check.problems[0], HasSubstr("'cos' of 'Speed' (length/time)"));
}

TEST(ExpressionUnits, UnknownUnitMeansUnknownDimension) {
  const Expression e("a + b", {});
  const auto check = e.check_units({"", "m"});
  EXPECT_TRUE(check.problems.empty());
  EXPECT_FALSE(check.dimension.has_value());
}

TEST(Expression, VectorisedSineAndCosineStayWithinTwoUlpOfLibm) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-2.0e6, 2.0e6);
  std::uniform_int_distribution<int> quadrant(-4000, 4000);
  std::uniform_real_distribution<double> tiny(-1e-6, 1e-6);
  std::vector<double> x;
  for (int i = 0; i < 20000; ++i) {
    x.push_back(wide(rng));
    x.push_back(quadrant(rng) * std::numbers::pi / 2 + tiny(rng));  // near the zeros
    x.push_back(quadrant(rng) * 90.0);                              // exact degrees
  }
  // A slow sweep, as an angle channel changes: whole batches share a quadrant (one kernel
  // polynomial), a few straddle two.
  for (int i = 0; i < 20000; ++i) x.push_back(-500.0 + 0.05 * i);
  const std::vector<std::span<const double>> arrays{x};
  for (const char* text : {"sin(x)", "cos(x)"}) {
    for (const Dialect dialect : {Dialect::kStandard, Dialect::kVbox}) {
      ExpressionOptions options;
      options.dialect = dialect;
      const Expression e(text, options);
      const auto fast = e.evaluate(arrays, x.size(), EvaluationPath::kBlockKernels);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double arg = dialect == Dialect::kVbox ? x[i] * kDeg : x[i];
        const double want = text[0] == 's' ? std::sin(arg) : std::cos(arg);
        ASSERT_LE(ulp_distance(fast[i], want), 2) << text << " x=" << x[i];
      }
    }
  }
}
