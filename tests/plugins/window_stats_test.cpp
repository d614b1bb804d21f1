#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;

TEST(WindowStats, MeasureTableOverAWindow) {
  const auto x = channel({0.0, 0.5, 1.0, 1.5, 2.0, 2.5}, {9, 2, 4, kNaN, 6, 1}, "m");
  const auto r = call("window_stats", {x}, {{"start", 0.4}, {"end", 2.0}});
  EXPECT_TRUE(r.channels.empty());
  const auto& v = r.values;
  EXPECT_EQ(v.at("count").value, 3.0);
  EXPECT_EQ(v.at("start").value, 2.0);
  EXPECT_EQ(v.at("end").value, 6.0);
  EXPECT_EQ(v.at("difference").value, 4.0);
  EXPECT_EQ(v.at("max").value, 6.0);
  EXPECT_EQ(v.at("min").value, 2.0);
  EXPECT_DOUBLE_EQ(v.at("average").value, 4.0);
  EXPECT_DOUBLE_EQ(v.at("std").value, std::sqrt(8.0 / 3.0));
  EXPECT_DOUBLE_EQ(v.at("duration").value, 1.5);
  EXPECT_DOUBLE_EQ(v.at("start_time").value, 0.5);
  EXPECT_DOUBLE_EQ(v.at("end_time").value, 2.0);
  EXPECT_EQ(v.at("average").unit, "m");
  EXPECT_EQ(v.at("duration").unit, "s");
  EXPECT_EQ(v.at("count").unit, "");
}

TEST(WindowStats, WholeChannelByDefaultAndMask) {
  const auto x = channel({0, 1, 2, 3}, {1, 2, 3, 4});
  EXPECT_EQ(call("window_stats", {x}).values.at("count").value, 4.0);
  const auto mask = on_time_base(x, {0, 1, 1, 0});
  const auto r = call("window_stats", {x, mask});
  EXPECT_EQ(r.values.at("count").value, 2.0);
  EXPECT_EQ(r.values.at("average").value, 2.5);
}

TEST(WindowStats, EmptyWindowGivesNanAndCountZero) {
  const auto r = call("window_stats", {channel({0, 1}, {kNaN, kNaN})});
  EXPECT_EQ(r.values.at("count").value, 0.0);
  EXPECT_TRUE(std::isnan(r.values.at("average").value));
  EXPECT_TRUE(std::isnan(r.values.at("duration").value));
}

TEST(WindowStats, StartAfterEndIsRefused) {
  try {
    (void)call("window_stats", {channel({0, 1}, {1, 2})}, {{"start", 2.0}, {"end", 1.0}});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the window start (2 s) must not be after its end "
                                               "(1 s)"));
  }
}
