#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"
#include "support/test_paths.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;
using ::testing::HasSubstr;

TEST(Resample, MatchesReferenceLinearWithNanOutside) {
  const auto c = numerics_case("resample_linear");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto x = channel(c->at("t"), c->at("x"), "m");
  const auto reference = channel(c->at("t_query"), std::vector<double>(4, 0.0), "", "ref");
  const auto y = call_channel("resample", {x, reference});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_TRUE(y->aligned_with(*reference));
  EXPECT_EQ(y->unit(), "m");
  EXPECT_EQ(y->name(), "x");
}

TEST(Resample, LinearIsExactForALineAtAnyQuery) {
  const auto x = channel({0.0, 0.3, 0.4, 1.0}, {1.0, 1.6, 1.8, 3.0});
  const auto ref = channel({0.0, 0.05, 0.31, 0.77, 1.0}, std::vector<double>(5, 0.0));
  expect_near_all(call_channel("resample", {x, ref})->values(), {1.0, 1.1, 1.62, 2.54, 3.0}, 1e-12);
}

TEST(Resample, AngleInterpolatesAcrossNorthAndWrapsBack) {
  const auto heading = channel({0.0, 1.0, 2.0}, {350.0, 10.0, 30.0}, "deg");
  const auto ref = channel({0.25, 0.5, 0.75, 1.5}, std::vector<double>(4, 0.0));
  const auto y = call_channel("resample", {heading, ref}, {{"method", std::string("angle")}});
  expect_near_all(y->values(), {355.0, 0.0, 5.0, 20.0}, 1e-12);
  // Plain linear goes the long way round.
  expect_near_all(call_channel("resample", {heading, ref})->values(), {265.0, 180.0, 95.0, 20.0},
                  1e-12);
}

TEST(Resample, AngleKeepsACentredRangeAndRadians) {
  const auto a = channel({0.0, 1.0}, {170.0, -170.0}, "deg");
  const auto ref = channel({0.25, 0.75}, {0.0, 0.0});
  expect_near_all(call_channel("resample", {a, ref}, {{"method", std::string("angle")}})->values(),
                  {175.0, -175.0}, 1e-12);
  const auto r = channel({0.0, 1.0}, {6.0, 0.2}, "rad");
  const double two_pi = 2.0 * std::acos(-1.0);
  expect_near_all(call_channel("resample", {r, ref}, {{"method", std::string("angle")}})->values(),
                  {6.0 + 0.25 * (0.2 + two_pi - 6.0), 6.0 + 0.75 * (0.2 + two_pi - 6.0) - two_pi},
                  1e-12);
}

TEST(Resample, PreviousAndNearest) {
  const auto flags = channel({0.0, 1.0, 2.0}, {0.0, 1.0, 3.0});
  const auto ref = channel({0.4, 0.6, 1.0, 1.5, 1.9, 2.0}, std::vector<double>(6, 0.0));
  expect_near_all(
      call_channel("resample", {flags, ref}, {{"method", std::string("previous")}})->values(),
      {0, 0, 1, 1, 1, 3}, 0);
  expect_near_all(
      call_channel("resample", {flags, ref}, {{"method", std::string("nearest")}})->values(),
      {0, 1, 1, 1, 3, 3}, 0);
}

TEST(Resample, NanBesideASampleAndAcrossAGap) {
  const auto x = channel({0.0, 0.1, 0.2, 0.3, 5.0, 5.1}, {0, 1, kNaN, 3, 4, 5});
  const auto ref = channel({0.05, 0.15, 0.2, 2.0, 5.05}, std::vector<double>(5, 0.0));
  expect_near_all(call_channel("resample", {x, ref})->values(), {0.5, kNaN, kNaN, kNaN, 4.5},
                  1e-12);
  expect_near_all(call_channel("resample", {x, ref}, {{"max_gap", 10.0}})->values(),
                  {0.5, kNaN, kNaN, 3.0 + (2.0 - 0.3) / 4.7, 4.5}, 1e-12);
}

TEST(Resample, EmptySourceOrEmptyReference) {
  const auto empty = channel({}, {});
  const auto ref = channel({0.0, 1.0}, {0.0, 0.0});
  expect_near_all(call_channel("resample", {empty, ref})->values(), {kNaN, kNaN}, 0);
  EXPECT_EQ(call_channel("resample", {ref, empty})->size(), 0u);
  expect_near_all(call_channel("resample", {channel({0.5}, {7.0}), ref})->values(), {kNaN, kNaN},
                  0);
}

TEST(Resample, AngleOnANonAngleUnitIsRefused) {
  const auto speed = channel({0.0, 1.0}, {1.0, 2.0}, "km/h", "speed");
  try {
    (void)call_channel("resample", {speed, speed}, {{"method", std::string("angle")}});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'speed' has unit 'km/h', which is not an angle"));
  }
}

TEST(TimeShift, DelayMovesTheSignalLater) {
  const auto x = channel({0.0, 0.1, 0.2, 0.3, 0.4}, {0, 1, 2, 3, 4}, "m");
  const auto y = call_channel("time_shift", {x}, {{"delay", 0.15}});
  expect_near_all(y->values(), {kNaN, kNaN, 0.5, 1.5, 2.5}, 1e-12);
  EXPECT_TRUE(y->aligned_with(*x));
  expect_near_all(call_channel("time_shift", {x}, {{"delay", -0.1}})->values(), {1, 2, 3, 4, kNaN},
                  1e-12);
}

TEST(TimeShift, ZeroDelayIsIdentityAndPreviousHolds) {
  const auto x = channel({0.0, 1.0, 2.0}, {5, kNaN, 7});
  expect_near_all(call_channel("time_shift", {x})->values(), {5, kNaN, 7}, 0);
  expect_near_all(
      call_channel("time_shift", {x}, {{"delay", 0.5}, {"method", std::string("previous")}})
          ->values(),
      {kNaN, 5, kNaN}, 0);
}
