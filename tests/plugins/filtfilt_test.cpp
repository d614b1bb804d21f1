#include <cmath>
#include <numbers>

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
  return channel(all->at("t"), all->at("x"), "deg/s");
}

// Amplitude of the middle half of a channel (steady part, away from the ends).
double middle_amplitude(const mathchan::Channel& y) {
  double peak = 0.0;
  for (std::size_t i = y.size() / 4; i < 3 * y.size() / 4; ++i)
    peak = std::max(peak, std::abs(y[i]));
  return peak;
}

ChannelPtr sine(double frequency, double rate, std::size_t n) {
  auto t = uniform_times(n, rate);
  std::vector<double> x;
  for (double ti : t) x.push_back(std::sin(2.0 * std::numbers::pi * frequency * ti));
  return channel(t, x);
}

}  // namespace

TEST(Filtfilt, MatchesScipyPaddingThroughLowpass) {
  const auto c = numerics_case("filtfilt_butter4_5hz_scipy_pad");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y = call_channel("lowpass", {reference_signal()}, {{"order", 4.0}, {"cutoff", 5.0}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "deg/s");
}

TEST(Filtfilt, MatchesMatlabPaddingThroughLowpass) {
  const auto c = numerics_case("filtfilt_butter4_5hz_matlab_pad");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y = call_channel("lowpass", {reference_signal()},
                              {{"cutoff", 5.0}, {"padding", std::string("matlab")}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
}

TEST(Filtfilt, MatchesScipyThroughCoefficients) {
  const auto design = numerics_case("butter_design_order4_5hz");
  MATHCHAN_REQUIRE_SHARED(design);
  const auto y = call_channel("filtfilt", {reference_signal()},
                              {{"b", coefficient_text(numbers(design->at("b")))},
                               {"a", coefficient_text(numbers(design->at("a")))}});
  expect_near_all(y->values(), numbers(numerics_case("filtfilt_butter4_5hz_scipy_pad")->at("y")),
                  1e-9);
}

TEST(Filtfilt, ZeroPhaseGainAtCutoffIsHalfWithoutPhaseShift) {
  // Forward and backward square the magnitude: 1/√2 becomes 1/2 (−6 dB), with no phase shift.
  const auto x = sine(4.0, 200.0, 4000);
  const auto y = call_channel("lowpass", {x}, {{"cutoff", 4.0}, {"order", 4.0}});
  for (std::size_t i = 1000; i < 3000; ++i) EXPECT_NEAR((*y)[i], 0.5 * (*x)[i], 2e-3) << i;
}

TEST(Filtfilt, ZeroPhaseMinus3DbPointLiesAt090OfCutoffForOrder4) {
  // |H|² = 1/√2 ⇔ (f/fc)^8 = √2 − 1 ⇒ f ≈ 0.896 fc for a bilinear design at low fc/fs.
  const double f = 10.0 * std::pow(std::sqrt(2.0) - 1.0, 1.0 / 8.0);
  const auto y = call_channel("lowpass", {sine(f, 1000.0, 20000)}, {{"cutoff", 10.0}});
  EXPECT_NEAR(middle_amplitude(*y), 1.0 / std::sqrt(2.0), 2e-3);
}

TEST(Filtfilt, CausalGainAtCutoffIsMinus3Db) {
  const auto y =
      call_channel("lowpass", {sine(4.0, 200.0, 4000)}, {{"cutoff", 4.0}, {"zero_phase", 0.0}});
  EXPECT_NEAR(middle_amplitude(*y), 1.0 / std::sqrt(2.0), 2e-3);
}

TEST(Filtfilt, HighpassRemovesOffsetAndKeepsFastSine) {
  auto t = uniform_times(4000, 200.0);
  std::vector<double> x;
  for (double ti : t) x.push_back(5.0 + std::sin(2.0 * std::numbers::pi * 20.0 * ti));
  const auto y = call_channel("highpass", {channel(t, x)}, {{"cutoff", 1.0}});
  for (std::size_t i = 1000; i < 3000; ++i) EXPECT_NEAR((*y)[i], x[i] - 5.0, 1e-3) << i;
}

TEST(Filtfilt, EachSegmentIsFilteredOnItsOwn) {
  // A constant on each side of a NaN run: the filter must not mix the two levels.
  std::vector<double> x(100, 1.0);
  for (std::size_t i = 50; i < 100; ++i) x[i] = 9.0;
  for (std::size_t i = 48; i < 52; ++i) x[i] = kNaN;
  const auto y =
      call_channel("lowpass", {channel(uniform_times(100, 100.0), x)}, {{"cutoff", 5.0}});
  for (std::size_t i = 0; i < 48; ++i) EXPECT_NEAR((*y)[i], 1.0, 1e-9) << i;
  for (std::size_t i = 48; i < 52; ++i) EXPECT_TRUE(std::isnan((*y)[i]));
  for (std::size_t i = 52; i < 100; ++i) EXPECT_NEAR((*y)[i], 9.0, 1e-9) << i;
}

TEST(Filtfilt, SplitsAtATimeGap) {
  auto t = uniform_times(60, 100.0);
  for (std::size_t i = 30; i < 60; ++i) t[i] += 2.0;
  std::vector<double> x(60, -3.0);
  for (std::size_t i = 30; i < 60; ++i) x[i] = 4.0;
  const auto y = call_channel("lowpass", {channel(t, x)}, {{"cutoff", 5.0}});
  EXPECT_NEAR((*y)[29], -3.0, 1e-9);
  EXPECT_NEAR((*y)[30], 4.0, 1e-9);
}

TEST(Filtfilt, SegmentNotLongerThanPaddingIsNan) {
  // Order 4: scipy padding is 15 samples, so 15 samples cannot be filtered, 16 can.
  const auto y15 =
      call_channel("lowpass", {channel(uniform_times(15, 100.0), std::vector<double>(15, 1.0))},
                   {{"cutoff", 5.0}});
  for (double v : y15->values()) EXPECT_TRUE(std::isnan(v));
  const auto y16 =
      call_channel("lowpass", {channel(uniform_times(16, 100.0), std::vector<double>(16, 1.0))},
                   {{"cutoff", 5.0}});
  for (double v : y16->values()) EXPECT_NEAR(v, 1.0, 1e-12);
}

TEST(Filtfilt, ZeroOneTwoSamplesAndAllNan) {
  const std::map<std::string, mathchan::ParamValue, std::less<>> p{{"cutoff", 5.0}};
  EXPECT_EQ(call_channel("lowpass", {channel({}, {})}, p)->size(), 0u);
  expect_near_all(call_channel("lowpass", {channel({0.0}, {1.0})}, p)->values(), {kNaN}, 0);
  expect_near_all(call_channel("lowpass", {channel({0.0, 0.01}, {1.0, 2.0})}, p)->values(),
                  {kNaN, kNaN}, 0);
  expect_near_all(call_channel("lowpass", {channel({0.0, 0.01}, {kNaN, kNaN})}, p)->values(),
                  {kNaN, kNaN}, 0);
}

TEST(Filtfilt, CutoffMustBeGivenAndBelowNyquist) {
  const auto x = channel(uniform_times(100, 100.0), std::vector<double>(100, 1.0));
  try {
    (void)call_channel("lowpass", {x});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'lowpass': set parameter 'cutoff' to the cutoff "
                                    "frequency in Hz (above 0); got 0"));
  }
  try {
    (void)call_channel("highpass", {x}, {{"cutoff", 60.0}});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cutoff 60 Hz of channel 'x' must be below the Nyquist "
                                    "frequency 50 Hz"));
  }
}

TEST(Filtfilt, UnevenSamplingIsRefusedWithTheTime) {
  auto t = uniform_times(100, 100.0);
  for (std::size_t i = 50; i < 100; ++i) t[i] -= 0.006;
  try {
    (void)call_channel("lowpass", {channel(t, std::vector<double>(100, 1.0))}, {{"cutoff", 5.0}});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'x' is not evenly sampled between 0.49 s and"));
    EXPECT_THAT(e.what(), HasSubstr("with 'resample' first"));
  }
}
