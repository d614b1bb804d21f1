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
  return channel(all->at("t"), all->at("x"), "m/s");
}

}  // namespace

TEST(Lfilter, MatchesScipyButter2CausalThroughCoefficients) {
  const auto design = numerics_case("butter_design_order2_5hz");
  MATHCHAN_REQUIRE_SHARED(design);
  const auto expected = numbers(numerics_case("lfilter_butter2_5hz_causal")->at("y"));
  const auto y = call_channel("lfilter", {reference_signal()},
                              {{"b", coefficient_text(numbers(design->at("b")))},
                               {"a", coefficient_text(numbers(design->at("a")))}});
  expect_near_all(y->values(), expected, 1e-9);
}

TEST(Lfilter, MatchesScipyButter2CausalThroughLowpass) {
  const auto c = numerics_case("lfilter_butter2_5hz_causal");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto y = call_channel("lowpass", {reference_signal()},
                              {{"order", 2.0}, {"cutoff", 5.0}, {"zero_phase", 0.0}});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "m/s");
}

TEST(Lfilter, FirOfEqualWeightsIsARunningMeanFromZeroState) {
  const auto x = channel({0, 1, 2, 3, 4}, {3, 6, 9, 12, 15});
  const auto y = call_channel("lfilter", {x}, {{"b", std::string("0.5, 0.5")}});
  EXPECT_THAT(y->values(), ::testing::ElementsAre(1.5, 4.5, 7.5, 10.5, 13.5));
}

TEST(Lfilter, NormalisesByFirstDenominatorCoefficient) {
  // y[n] = x[n] + 0.5 y[n-1], written with a[0] = 2.
  const auto x = channel({0, 1, 2, 3}, {1, 0, 0, 0});
  const auto y =
      call_channel("lfilter", {x}, {{"b", std::string("2")}, {"a", std::string("2 -1")}});
  EXPECT_THAT(y->values(), ::testing::ElementsAre(1.0, 0.5, 0.25, 0.125));
}

TEST(Lfilter, SteadyInitialStateHasNoStartTransientOnAConstant) {
  const auto x = channel(uniform_times(50, 100.0), std::vector<double>(50, 7.25));
  const auto y = call_channel(
      "lowpass", {x},
      {{"cutoff", 3.0}, {"zero_phase", 0.0}, {"initial_state", std::string("steady")}});
  for (double v : y->values()) EXPECT_NEAR(v, 7.25, 1e-9);
}

TEST(Lfilter, RestartsFromZeroStateAfterANanRun) {
  const auto x = channel({0, 1, 2, 3, 4, 5}, {2, 2, kNaN, kNaN, 2, 2});
  const auto y = call_channel("lfilter", {x}, {{"b", std::string("0.5, 0.5")}});
  expect_near_all(y->values(), {1.0, 2.0, kNaN, kNaN, 1.0, 2.0}, 0.0);
}

TEST(Lfilter, ZeroOneAndTwoSamples) {
  const std::map<std::string, mathchan::ParamValue, std::less<>> p{{"b", std::string("0.5 0.5")}};
  EXPECT_EQ(call_channel("lfilter", {channel({}, {})}, p)->size(), 0u);
  expect_near_all(call_channel("lfilter", {channel({0}, {4})}, p)->values(), {2.0}, 0.0);
  expect_near_all(call_channel("lfilter", {channel({0, 1}, {4, 2})}, p)->values(), {2.0, 3.0}, 0.0);
}

TEST(Lfilter, AllNanStaysNan) {
  const auto y =
      call_channel("lfilter", {channel({0, 1, 2}, {kNaN, kNaN, kNaN})}, {{"b", std::string("1")}});
  expect_near_all(y->values(), {kNaN, kNaN, kNaN}, 0.0);
}

TEST(Lfilter, BadCoefficientTextNamesTheColumn) {
  try {
    (void)call_channel("lfilter", {channel({0, 1}, {1, 2})}, {{"b", std::string("0.5, x")}});
    FAIL();
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'lfilter': parameter 'b' must be a list of numbers "
                                    "like '0.2, 0.4, 0.2'; cannot read '0.5, x' at column 6"));
  }
  EXPECT_THROW((void)call_channel("lfilter", {channel({0, 1}, {1, 2})}), OperatorError);
}
