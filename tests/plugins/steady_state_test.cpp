#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;
using ::testing::HasSubstr;

TEST(SteadyState, MarksWindowsLongEnoughWithinTolerance) {
  // 10 Hz: ramp, then 2 s level at 50 ± 0.3, then ramp.
  const auto t = uniform_times(60, 10.0);
  std::vector<double> x;
  for (std::size_t i = 0; i < 60; ++i) {
    if (i < 20)
      x.push_back(30.0 + static_cast<double>(i));
    else if (i < 41)
      x.push_back(50.0 + 0.3 * std::sin(static_cast<double>(i)));
    else
      x.push_back(50.0 + 2.0 * static_cast<double>(i - 40));
  }
  const auto speed = channel(t, x, "km/h");
  const auto y = call_channel("steady_state", {speed}, {{"tolerance_a", 0.5}, {"duration", 1.5}});
  for (std::size_t i = 0; i < 60; ++i) {
    const bool expected = i >= 20 && i < 41;
    EXPECT_EQ((*y)[i], expected ? 1.0 : 0.0) << i;
  }
  const auto none =
      call_channel("steady_state", {speed}, {{"tolerance_a", 0.5}, {"duration", 2.5}});
  for (double v : none->values()) EXPECT_EQ(v, 0.0);
}

TEST(SteadyState, EveryChannelMustBeSteady) {
  const auto t = uniform_times(30, 10.0);
  std::vector<double> a(30, 5.0);
  std::vector<double> b(30, 1.0);
  for (std::size_t i = 15; i < 30; ++i) b[i] = 1.0 + 0.5 * static_cast<double>(i - 15);
  const auto ca = channel(t, a);
  const auto cb = on_time_base(ca, b, "b");
  const auto y = call_channel("steady_state", {ca, cb},
                              {{"tolerance_a", 0.1}, {"tolerance_b", 0.3}, {"duration", 1.0}});
  for (std::size_t i = 0; i < 30; ++i) EXPECT_EQ((*y)[i], i <= 16 ? 1.0 : 0.0) << i;
}

TEST(SteadyState, NanAndGapsBreakWindows) {
  std::vector<double> x(20, 3.0);
  x[10] = kNaN;
  const auto y = call_channel("steady_state", {channel(uniform_times(20, 10.0), x)},
                              {{"tolerance_a", 1.0}, {"duration", 0.95}});
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ((*y)[i], 0.0) << i;  // 0.9 s either side
  const auto z = call_channel("steady_state", {channel(uniform_times(20, 10.0), x)},
                              {{"tolerance_a", 1.0}, {"duration", 0.85}});
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ((*z)[i], i < 10 ? 1.0 : 0.0) << i;  // 0.8 s after
}

TEST(SteadyState, ZeroAndOneSample) {
  EXPECT_EQ(call_channel("steady_state", {channel({}, {})}, {{"tolerance_a", 1.0}})->size(), 0u);
  expect_near_all(
      call_channel("steady_state", {channel({0}, {1})}, {{"tolerance_a", 1.0}, {"duration", 0.0}})
          ->values(),
      {1.0}, 0);
}

TEST(SteadyState, ToleranceOfAGivenChannelIsRequired) {
  const auto a = channel({0, 1}, {1, 1}, "", "speed");
  const auto b = on_time_base(a, {1, 1}, "yaw");
  try {
    (void)call_channel("steady_state", {a, b}, {{"tolerance_a", 1.0}});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("set parameter 'tolerance_b' to the allowed deviation of "
                                    "channel 'yaw'"));
  }
}
