#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal/signal_kernels.hpp"
#include "signal_test_support.hpp"
#include "support/test_paths.hpp"

using mathchan::ChannelPtr;
using mathchan::OperatorError;
using namespace mathchan::test;
using ::testing::HasSubstr;

namespace {

ChannelPtr reference_signal() {
  const auto all = numerics();
  return channel(all->at("t"), all->at("x"), "m");
}

double cubic(double t) { return 2.0 * t * t * t - 3.0 * t * t + 0.5 * t - 1.0; }
double cubic_slope(double t) { return 6.0 * t * t - 6.0 * t + 0.5; }
double cubic_curvature(double t) { return 12.0 * t - 6.0; }

}  // namespace

TEST(Savgol, MatchesScipySmoothingWindow11Order3) {
  const auto c = numerics_case("savgol_11_3_smooth");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y =
      call_channel("savgol", {reference_signal()}, {{"window", 11.0}, {"polyorder", 3.0}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "m");
}

TEST(Savgol, MatchesScipyFirstDerivativeWindow11Order3) {
  const auto c = numerics_case("savgol_11_3_deriv1");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y = call_channel("savgol", {reference_signal()}, {{"deriv", 1.0}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "m/s");
}

TEST(Savgol, DerivativeOperatorWithSavgolMethodMatchesScipy) {
  const auto c = numerics_case("savgol_11_3_deriv1");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y =
      call_channel("derivative", {reference_signal()}, {{"method", std::string("savgol")}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
}

struct SavgolCase {
  int window;
  int polyorder;
  bool even_times;
};

class SavgolSweep : public ::testing::TestWithParam<SavgolCase> {};

// A least-squares polynomial of order >= 3 reproduces a cubic exactly, edges included.
TEST_P(SavgolSweep, ReproducesACubicAndItsDerivatives) {
  const auto [window, polyorder, even] = GetParam();
  std::vector<double> t = uniform_times(60, 50.0, -0.3);
  if (!even) {
    for (std::size_t i = 0; i < t.size(); ++i)
      t[i] += 0.006 * std::sin(1.7 * static_cast<double>(i));
  }
  std::vector<double> x;
  for (double ti : t) x.push_back(cubic(ti));
  const auto c = channel(t, x, "m");
  const std::map<std::string, mathchan::ParamValue, std::less<>> base{
      {"window", static_cast<double>(window)}, {"polyorder", static_cast<double>(polyorder)}};
  auto with_deriv = [&](double d) {
    auto p = base;
    p["deriv"] = d;
    return call_channel("savgol", {c}, p);
  };
  const auto y0 = with_deriv(0.0);
  const auto y1 = with_deriv(1.0);
  const auto y2 = with_deriv(2.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR((*y0)[i], cubic(t[i]), 1e-9) << i;
    EXPECT_NEAR((*y1)[i], cubic_slope(t[i]), 1e-7) << i;
    EXPECT_NEAR((*y2)[i], cubic_curvature(t[i]), 1e-5) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(WindowsOrdersAndSpacing, SavgolSweep,
                         ::testing::Values(SavgolCase{5, 3, true}, SavgolCase{11, 3, true},
                                           SavgolCase{21, 4, true}, SavgolCase{31, 5, true},
                                           SavgolCase{7, 3, false}, SavgolCase{15, 4, false},
                                           SavgolCase{25, 3, false}));

TEST(Savgol, NonUniformFitEqualsUniformKernelOnEvenTimes) {
  const auto t = uniform_times(40, 100.0);
  std::vector<double> x;
  for (std::size_t i = 0; i < t.size(); ++i)
    x.push_back(std::sin(0.37 * static_cast<double>(i)) + 0.1 * static_cast<double>(i % 3));
  std::vector<double> a(40);
  std::vector<double> b(40);
  for (int deriv : {0, 1, 2}) {
    mathchan::signal::savgol_uniform(x, 9, 3, deriv, 0.01, a);
    mathchan::signal::savgol_nonuniform(t, x, 9, 3, deriv, b);
    for (std::size_t i = 0; i < 40; ++i)
      EXPECT_NEAR(a[i], b[i], 1e-8 * std::pow(100.0, deriv)) << i;
  }
}

TEST(Savgol, WindowOneOrderZeroIsIdentity) {
  const auto x = channel({0, 1, 2}, {3, -1, 4});
  expect_near_all(call_channel("savgol", {x}, {{"window", 1.0}, {"polyorder", 0.0}})->values(),
                  {3, -1, 4}, 1e-15);
}

TEST(Savgol, DerivativeAbovePolyorderIsZero) {
  const auto x = channel(uniform_times(7, 10.0), {1, 5, 2, 8, 3, 9, 4});
  expect_near_all(
      call_channel("savgol", {x}, {{"window", 5.0}, {"polyorder", 1.0}, {"deriv", 2.0}})->values(),
      std::vector<double>(7, 0.0), 0.0);
}

TEST(Savgol, SegmentShorterThanWindowIsNanAndOthersAreFiltered) {
  std::vector<double> x(30, 2.0);
  x[5] = kNaN;  // leaves a 5-sample segment in front, too short for window 11
  const auto y = call_channel("savgol", {channel(uniform_times(30, 10.0), x)});
  for (std::size_t i = 0; i < 6; ++i) EXPECT_TRUE(std::isnan((*y)[i])) << i;
  for (std::size_t i = 6; i < 30; ++i) EXPECT_NEAR((*y)[i], 2.0, 1e-12) << i;
}

TEST(Savgol, ZeroOneTwoSamplesAndAllNan) {
  EXPECT_EQ(call_channel("savgol", {channel({}, {})})->size(), 0u);
  const std::map<std::string, mathchan::ParamValue, std::less<>> small{{"window", 1.0},
                                                                       {"polyorder", 0.0}};
  expect_near_all(call_channel("savgol", {channel({0}, {5})}, small)->values(), {5.0}, 0);
  expect_near_all(call_channel("savgol", {channel({0, 1}, {5, 6})})->values(), {kNaN, kNaN}, 0);
  expect_near_all(call_channel("savgol", {channel({0, 1}, {kNaN, kNaN})}, small)->values(),
                  {kNaN, kNaN}, 0);
}

TEST(Savgol, RejectsEvenWindowAndTooHighOrder) {
  const auto x = channel(uniform_times(20, 10.0), std::vector<double>(20, 1.0));
  try {
    (void)call_channel("savgol", {x}, {{"window", 10.0}});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'savgol': parameter 'window' must be odd"));
  }
  try {
    (void)call_channel("savgol", {x}, {{"window", 5.0}, {"polyorder", 5.0}});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter 'polyorder' (5) must be less than 'window' (5)"));
  }
  EXPECT_THROW((void)call_channel("savgol", {x}, {{"window", 2.5}}), OperatorError);
}
