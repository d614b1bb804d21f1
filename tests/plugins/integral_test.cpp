#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"
#include "support/test_paths.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;

TEST(Integral, MatchesScipyCumulativeTrapezoid) {
  const auto c = numerics_case("cumulative_trapezoid");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto all = numerics();
  const auto y = call_channel("integral", {channel(all->at("t"), all->at("x"), "m/s")});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "m");
}

TEST(Integral, ExactForLinearIntegrandOnUnevenSteps) {
  const std::vector<double> t{0.0, 0.1, 0.35, 0.4, 0.9, 1.0};
  std::vector<double> x;
  for (double ti : t) x.push_back(3.0 * ti - 1.0);
  const auto y = call_channel("integral", {channel(t, x)}, {{"start", 2.0}});
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR((*y)[i], 2.0 + 1.5 * t[i] * t[i] - t[i], 1e-12) << i;
  }
}

TEST(Integral, QuadraticErrorIsTheTrapezoidRuleError) {
  // ∫ t² dt by trapezoids of width h over [0, T] overestimates by T h² / 6.
  const double h = 0.01;
  const auto t = uniform_times(101, 1.0 / h);
  std::vector<double> x;
  for (double ti : t) x.push_back(ti * ti);
  const auto y = call_channel("integral", {channel(t, x)});
  EXPECT_NEAR((*y)[100], 1.0 / 3.0 + h * h / 6.0, 1e-12);
}

TEST(Integral, ResetConditionRestartsAtStart) {
  const auto x = channel({0, 1, 2, 3, 4}, std::vector<double>(5, 1.0), "deg/s");
  const auto reset = on_time_base(x, {0, 0, 1, 0, 0});
  const auto y = call_channel("integral", {x, reset}, {{"start", 10.0}});
  expect_near_all(y->values(), {10, 11, 10, 11, 12}, 1e-15);
  EXPECT_EQ(y->unit(), "deg");
}

TEST(Integral, NanRunIsNotIntegratedAcrossAndCarriesOn) {
  const auto x = channel({0, 1, 2, 3, 4, 5}, {1, 1, kNaN, kNaN, 1, 1});
  expect_near_all(call_channel("integral", {x})->values(), {0, 1, kNaN, kNaN, 1, 2}, 1e-15);
  expect_near_all(
      call_channel("integral", {x}, {{"after_gap", std::string("restart")}, {"start", 5.0}})
          ->values(),
      {5, 6, kNaN, kNaN, 5, 6}, 1e-15);
}

TEST(Integral, TimeGapIsNotIntegratedAcross) {
  const auto x = channel({0.0, 0.1, 0.2, 5.0, 5.1}, {1, 1, 1, 1, 1});
  expect_near_all(call_channel("integral", {x})->values(), {0, 0.1, 0.2, 0.2, 0.3}, 1e-12);
}

TEST(Integral, ZeroOneTwoSamplesAndAllNan) {
  EXPECT_EQ(call_channel("integral", {channel({}, {})})->size(), 0u);
  expect_near_all(call_channel("integral", {channel({0}, {4})})->values(), {0.0}, 0);
  expect_near_all(call_channel("integral", {channel({0, 2}, {1, 3})})->values(), {0.0, 4.0}, 0);
  expect_near_all(call_channel("integral", {channel({0, 2}, {kNaN, kNaN})})->values(), {kNaN, kNaN},
                  0);
}

TEST(Integral, ResetOnAnotherTimeBaseIsRefused) {
  const auto x = channel({0, 1}, {1, 1});
  const auto other = channel({0, 1}, {0, 0}, "", "brake");
  try {
    (void)call_channel("integral", {x, other});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("input 'reset' (channel 'brake') is not on the "
                                               "time base of 'x'; bring it there first with the "
                                               "'resample' operator"));
  }
}
