#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/measure.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::ChannelPtr;
using mathchan::TimeBase;
using ::testing::DoubleNear;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ChannelPtr make(std::vector<double> t, std::vector<double> x) {
  ChannelInfo info;
  info.name = "v";
  info.unit = "km/h";
  return Channel::create(info, TimeBase::create(std::move(t)), std::move(x));
}

TEST(MeasureChannel, GivesTheVboxRowOverTheWindow) {
  // Window [1, 4] holds 2, 4, 6, 8: mean 5, sample sigma sqrt(20/3).
  const auto row = mathchan::measure_channel(*make({0, 1, 2, 3, 4, 5}, {0, 2, 4, 6, 8, 10}), 1, 4);
  EXPECT_EQ(row.channel, "v");
  EXPECT_EQ(row.unit, "km/h");
  EXPECT_EQ(row.start, 2.0);
  EXPECT_EQ(row.end, 8.0);
  EXPECT_EQ(row.difference, 6.0);
  EXPECT_EQ(row.maximum, 8.0);
  EXPECT_EQ(row.minimum, 2.0);
  EXPECT_EQ(row.average, 5.0);
  EXPECT_THAT(row.sigma, DoubleNear(std::sqrt(20.0 / 3.0), 1e-12));
  EXPECT_EQ(row.count, 4u);
  EXPECT_EQ(row.duration, 3.0);
}

TEST(MeasureChannel, SkipsNaNSamples) {
  const auto row = mathchan::measure_channel(*make({0, 1, 2, 3}, {kNaN, 1, kNaN, 3}), 0, 3);
  EXPECT_EQ(row.start, 1.0);
  EXPECT_EQ(row.end, 3.0);
  EXPECT_EQ(row.count, 2u);
  EXPECT_EQ(row.duration, 2.0);
  EXPECT_EQ(row.average, 2.0);
}

TEST(MeasureChannel, OneSampleHasZeroSigma) {
  const auto row = mathchan::measure_channel(*make({0, 1}, {4, 5}), 0.5, 1);
  EXPECT_EQ(row.count, 1u);
  EXPECT_EQ(row.sigma, 0.0);
  EXPECT_EQ(row.duration, 0.0);
}

TEST(MeasureChannel, EmptyWindowGivesNaNAndZeroCount) {
  const auto row = mathchan::measure_channel(*make({0, 1}, {4, 5}), 2, 3);
  EXPECT_EQ(row.count, 0u);
  EXPECT_TRUE(std::isnan(row.average));
  EXPECT_TRUE(std::isnan(row.start));
}

}  // namespace
