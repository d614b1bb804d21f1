#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;

TEST(GpsValid, CountsSatellitesWithoutTheVboxFlags) {
  // 7 sats + 128 DGPS = 135; 3 sats + 64 brake = 67; 5 sats + 32 = 37.
  const auto sats = channel({0, 1, 2, 3, 4}, {135, 67, 37, kNaN, 4});
  expect_near_all(call_channel("gps_valid", {sats})->values(), {1, 0, 1, 0, 1}, 0);
  expect_near_all(
      call_channel("gps_valid", {sats}, {{"strip_flags", 0.0}, {"min_sats", 40.0}})->values(),
      {1, 1, 0, 0, 0}, 0);
}

TEST(GpsValid, FixQualityMustReachTheMinimum) {
  const auto sats = channel({0, 1, 2, 3}, {9, 9, 9, 9});
  const auto fix = on_time_base(sats, {4, 1, 0, kNaN}, "solution_type");
  expect_near_all(call_channel("gps_valid", {sats, fix})->values(), {1, 1, 0, 0}, 0);
  expect_near_all(call_channel("gps_valid", {sats, fix}, {{"min_fix", 4.0}})->values(),
                  {1, 0, 0, 0}, 0);
}

TEST(SpeedValid, ThresholdInKmhAfterUnitConversion) {
  const auto kmh = channel({0, 1, 2, 3}, {2.0, 3.0, 50.0, kNaN}, "km/h");
  expect_near_all(call_channel("speed_valid", {kmh})->values(), {0, 1, 1, 0}, 0);
  const auto ms = channel({0, 1, 2}, {0.5, 1.0, 10.0}, "m/s");  // 1.8, 3.6, 36 km/h
  expect_near_all(call_channel("speed_valid", {ms})->values(), {0, 1, 1}, 0);
  expect_near_all(call_channel("speed_valid", {ms}, {{"min_speed", 5.0}})->values(), {0, 0, 1}, 0);
}

TEST(GapValid, MarksNanRunsAndAMarginBesideGaps) {
  const auto t = uniform_times(10, 10.0);
  std::vector<double> x(10, 1.0);
  x[5] = kNaN;
  const auto c = channel(t, x);
  expect_near_all(call_channel("gap_valid", {c})->values(), {1, 1, 1, 1, 1, 0, 1, 1, 1, 1}, 0);
  expect_near_all(call_channel("gap_valid", {c}, {{"margin", 0.15}})->values(),
                  {1, 1, 1, 0, 0, 0, 0, 0, 1, 1}, 0);
}

TEST(GapValid, TimeGapsAndShortSegments) {
  const auto c =
      channel({0.0, 0.1, 0.2, 0.3, 3.0, 3.1, 6.0, 6.1, 6.2, 6.3}, std::vector<double>(10, 2.0));
  expect_near_all(call_channel("gap_valid", {c}, {{"min_duration", 0.25}})->values(),
                  {1, 1, 1, 1, 0, 0, 1, 1, 1, 1}, 0);
}

TEST(ApplyMask, ReplacesMaskedSamplesByNan) {
  const auto x = channel({0, 1, 2, 3}, {5, 6, 7, 8}, "deg", "heading");
  const auto mask = on_time_base(x, {1, 0, kNaN, 1}, "valid");
  const auto y = call_channel("apply_mask", {x, mask});
  expect_near_all(y->values(), {5, kNaN, kNaN, 8}, 0);
  EXPECT_EQ(y->name(), "heading");
  EXPECT_EQ(y->unit(), "deg");
}

TEST(ApplyMask, MaskedSpansBecomeSegmentsForLaterOperators) {
  const auto speed = channel({0, 1, 2, 3, 4, 5}, {10, 10, 1, 1, 10, 10}, "km/h");
  const auto heading = on_time_base(speed, {350, 10, 170, 350, 20, 40}, "heading", "deg");
  const auto valid = call_channel("speed_valid", {speed});
  const auto masked = call_channel("apply_mask", {heading, valid});
  expect_near_all(call_channel("unwrap", {masked})->values(), {350, 370, kNaN, kNaN, 20, 40}, 0);
}

TEST(ApplyMask, MaskOnAnotherTimeBaseIsRefused) {
  const auto x = channel({0, 1}, {1, 2});
  EXPECT_THROW((void)call_channel("apply_mask", {x, channel({0, 1}, {1, 1})}),
               mathchan::OperatorError);
}
