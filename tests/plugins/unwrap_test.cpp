#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"
#include "support/test_paths.hpp"

using mathchan::ChannelPtr;
using mathchan::SignConvention;
using namespace mathchan::test;

TEST(Unwrap, MatchesNumpyUnwrapDegrees) {
  const auto c = numerics_case("unwrap_degrees");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto x = numbers(c->at("x"));
  const auto y = call_channel("unwrap", {channel(uniform_times(x.size(), 10.0), x, "deg")});
  expect_near_all(y->values(), numbers(c->at("y")), 1e-9);
  EXPECT_EQ(y->unit(), "deg");
}

TEST(Unwrap, RadiansAreConvertedAndUnwrappedInDegrees) {
  const auto x = channel({0, 1, 2}, {3.0, -3.0, 3.1}, "rad");
  const double k = 180.0 / std::numbers::pi;
  expect_near_all(call_channel("unwrap", {x})->values(),
                  {3.0 * k, (2.0 * std::numbers::pi - 3.0) * k, 3.1 * k}, 1e-9);
}

TEST(Unwrap, ExactlyHalfPeriodStepIsKeptWithoutRate) {
  const auto x = channel({0, 1, 2}, {10.0, 190.0, 10.0}, "deg");
  expect_near_all(call_channel("unwrap", {x})->values(), {10.0, 190.0, 10.0}, 0);
}

TEST(Unwrap, RatePicksTheBranchOfAnExactlyHalfPeriodStep) {
  // Heading 10° -> 190° in 1 s: +180° or −180°? A clockwise rate of −180°/s says −180°.
  const auto x = channel({0, 1}, {10.0, 190.0}, "deg", "heading", SignConvention::kCompass);
  const auto backwards = on_time_base(x, {-180.0, -180.0}, "yaw_rate", "deg/s");
  expect_near_all(call_channel("unwrap", {x, backwards})->values(), {10.0, -170.0}, 1e-12);
  const auto forwards = on_time_base(x, {180.0, 180.0}, "yaw_rate", "deg/s");
  expect_near_all(call_channel("unwrap", {x, forwards})->values(), {10.0, 190.0}, 1e-12);
}

TEST(Unwrap, RateFollowsAFastTurnThatPlainUnwrapGetsWrong) {
  // 250°/s sampled at 1 Hz: each step is +250°, which plain unwrapping folds to −110°.
  std::vector<double> t{0, 1, 2, 3};
  std::vector<double> x{0, 250, 140, 30};
  const auto heading = channel(t, x, "deg");
  const auto rate = on_time_base(heading, {250, 250, 250, 250}, "r", "deg/s");
  expect_near_all(call_channel("unwrap", {heading, rate})->values(), {0, 250, 500, 750}, 1e-12);
  expect_near_all(call_channel("unwrap", {heading})->values(), {0, -110, -220, -330}, 1e-12);
}

TEST(Unwrap, IsoRateIsTurnedRoundForACompassHeading) {
  const auto x = channel({0, 1}, {10.0, 190.0}, "deg", "heading", SignConvention::kCompass);
  const auto iso = on_time_base(x, {180.0, 180.0}, "yaw_iso", "deg/s");
  const auto iso_rate = iso->with_info([&] {
    auto i = iso->info();
    i.convention = SignConvention::kIso8855;
    return i;
  }());
  expect_near_all(call_channel("unwrap", {x, iso_rate})->values(), {10.0, -170.0}, 1e-12);
  expect_near_all(
      call_channel("unwrap", {x, iso_rate}, {{"rate_sign", std::string("same")}})->values(),
      {10.0, 190.0}, 1e-12);
}

TEST(Unwrap, WithoutRateEachSegmentStartsAtItsRawValue) {
  const auto x = channel({0, 1, 2, 3, 4}, {350, 10, kNaN, 20, 30}, "deg");
  expect_near_all(call_channel("unwrap", {x})->values(), {350, 370, kNaN, 20, 30}, 1e-12);
}

TEST(Unwrap, RateBridgesADropoutOfTheAngle) {
  // The heading drops out for two samples while the gyro keeps turning at 100°/s.
  const auto x = channel({0, 1, 2, 3, 4}, {300, 40, kNaN, kNaN, 340}, "deg");
  const auto rate = on_time_base(x, {100, 100, 100, 100, 100}, "r", "deg/s");
  expect_near_all(call_channel("unwrap", {x, rate})->values(), {300, 400, kNaN, kNaN, 700}, 1e-12);
}

TEST(Unwrap, ZeroOneSamplesAndAllNan) {
  EXPECT_EQ(call_channel("unwrap", {channel({}, {})})->size(), 0u);
  expect_near_all(call_channel("unwrap", {channel({0}, {720})})->values(), {720}, 0);
  expect_near_all(call_channel("unwrap", {channel({0, 1}, {kNaN, kNaN})})->values(), {kNaN, kNaN},
                  0);
}

TEST(Unwrap, CustomPeriod) {
  const auto x = channel({0, 1, 2}, {170, -170, -10}, "deg");
  expect_near_all(call_channel("unwrap", {x}, {{"period", 180.0}})->values(), {170, 190, 170},
                  1e-12);
}
