#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;

TEST(Previous, ShiftsBySamplesWithinASegment) {
  const auto x = channel({0, 1, 2, 3, 4, 5}, {10, 11, 12, kNaN, 14, 15});
  expect_near_all(call_channel("previous", {x})->values(), {kNaN, 10, 11, kNaN, kNaN, 14}, 0);
  expect_near_all(call_channel("previous", {x}, {{"count", 2.0}})->values(),
                  {kNaN, kNaN, 10, kNaN, kNaN, kNaN}, 0);
}

TEST(Previous, DoesNotReachAcrossATimeGap) {
  const auto x = channel({0.0, 0.1, 0.2, 9.0, 9.1}, {1, 2, 3, 4, 5});
  expect_near_all(call_channel("previous", {x})->values(), {kNaN, 1, 2, kNaN, 4}, 0);
}

TEST(Previous, ZeroAndOneSample) {
  EXPECT_EQ(call_channel("previous", {channel({}, {})})->size(), 0u);
  expect_near_all(call_channel("previous", {channel({0}, {1})})->values(), {kNaN}, 0);
}

TEST(Hold, FillsNanWithTheLastValidValue) {
  const auto x = channel({0, 1, 2, 3, 4}, {kNaN, 2, kNaN, kNaN, 5});
  expect_near_all(call_channel("hold", {x})->values(), {kNaN, 2, 2, 2, 5}, 0);
  expect_near_all(call_channel("hold", {x}, {{"max_hold", 1.5}})->values(), {kNaN, 2, 2, kNaN, 5},
                  0);
}

TEST(Hold, SampleAndHoldFollowsWhileConditionIsTrue) {
  const auto x = channel({0, 1, 2, 3, 4, 5}, {1, 2, 3, 4, 5, 6});
  const auto trigger = on_time_base(x, {0, 1, 1, 0, kNaN, 1});
  expect_near_all(call_channel("hold", {x, trigger})->values(), {kNaN, 2, 3, 3, 3, 6}, 0);
}

TEST(Hold, AllNanStaysNan) {
  expect_near_all(call_channel("hold", {channel({0, 1}, {kNaN, kNaN})})->values(), {kNaN, kNaN}, 0);
}

TEST(Latch, SetsAndResets) {
  const auto set = channel({0, 1, 2, 3, 4, 5, 6}, {0, 1, 0, 0, 1, 1, 0});
  const auto reset = on_time_base(set, {0, 0, 0, 1, 1, 0, 0});
  expect_near_all(call_channel("latch", {set, reset})->values(), {0, 1, 1, 0, 0, 1, 1}, 0);
  expect_near_all(call_channel("latch", {set})->values(), {0, 1, 1, 1, 1, 1, 1}, 0);
}

TEST(Latch, NanIsFalseAndInitialStateIsUsed) {
  const auto set = channel({0, 1, 2}, {kNaN, kNaN, kNaN});
  expect_near_all(call_channel("latch", {set})->values(), {0, 0, 0}, 0);
  expect_near_all(call_channel("latch", {set}, {{"initial", 1.0}})->values(), {1, 1, 1}, 0);
  EXPECT_THROW((void)call_channel("latch", {set}, {{"initial", 0.5}}), mathchan::OperatorError);
}
