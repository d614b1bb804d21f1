#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using namespace mathchan::test;

TEST(MovingAverage, CentredMeanShrinksAtTheEnds) {
  const auto x = channel({0, 1, 2, 3, 4, 5}, {1, 2, 3, 4, 5, 12}, "km/h");
  const auto y = call_channel("moving_average", {x}, {{"window", 3.0}});
  expect_near_all(y->values(), {1.5, 2.0, 3.0, 4.0, 7.0, 8.5}, 1e-12);
  EXPECT_EQ(y->unit(), "km/h");
  EXPECT_TRUE(y->aligned_with(*x));
}

TEST(MovingAverage, KeepsAStraightLineInside) {
  std::vector<double> x;
  const auto t = uniform_times(40, 20.0);
  for (double ti : t) x.push_back(1e6 + 3.0 * ti);
  const auto y = call_channel("moving_average", {channel(t, x)}, {{"window", 9.0}});
  for (std::size_t i = 4; i + 4 < x.size(); ++i) EXPECT_NEAR((*y)[i], x[i], 1e-9) << i;
}

TEST(MovingAverage, NeverAveragesAcrossNanOrGap) {
  const auto x = channel({0, 1, 2, 3, 4, 5, 100, 101}, {1, 1, kNaN, 5, 5, 5, 9, 9});
  const auto y = call_channel("moving_average", {x}, {{"window", 5.0}});
  expect_near_all(y->values(), {1, 1, kNaN, 5, 5, 5, 9, 9}, 1e-12);
}

TEST(MovingAverage, ZeroOneSamplesAndAllNan) {
  EXPECT_EQ(call_channel("moving_average", {channel({}, {})})->size(), 0u);
  expect_near_all(call_channel("moving_average", {channel({0}, {3})})->values(), {3}, 0);
  expect_near_all(call_channel("moving_average", {channel({0, 1}, {3, 5})})->values(), {4, 4}, 0);
  expect_near_all(call_channel("moving_average", {channel({0, 1}, {kNaN, kNaN})})->values(),
                  {kNaN, kNaN}, 0);
}

TEST(MovingAverage, EvenWindowIsRefused) {
  try {
    (void)call_channel("moving_average", {channel({0, 1}, {1, 2})}, {{"window", 4.0}});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("parameter 'window' must be odd"));
  }
}
