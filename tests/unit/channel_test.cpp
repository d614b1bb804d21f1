#include "mathchan/channel.hpp"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::OperatorError;
using mathchan::SignConvention;
using mathchan::TimeBase;
using ::testing::HasSubstr;

namespace {
ChannelInfo info(std::string name, std::string unit = "") {
  ChannelInfo i;
  i.name = std::move(name);
  i.unit = std::move(unit);
  return i;
}
}  // namespace

TEST(Channel, KeepsValuesUnitAndTimeBase) {
  const auto time = TimeBase::uniform(3, 10.0);
  const auto speed = Channel::create(info("velocity", "km/h"), time, {1.0, 2.0, 3.0});
  EXPECT_EQ(speed->name(), "velocity");
  EXPECT_EQ(speed->unit(), "km/h");
  EXPECT_EQ(speed->time_base(), time);
  EXPECT_EQ(speed->size(), 3u);
  EXPECT_DOUBLE_EQ(speed->array().sum(), 6.0);
}

TEST(Channel, KeepsNanSamples) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto c = Channel::create(info("x"), TimeBase::uniform(3, 1.0), {1.0, nan, 3.0});
  ASSERT_EQ(c->size(), 3u);
  EXPECT_TRUE(std::isnan((*c)[1]));
}

TEST(Channel, RejectsSizeMismatchWithCounts) {
  try {
    (void)Channel::create(info("yaw"), TimeBase::uniform(3, 10.0), {1.0, 2.0});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'yaw' has 2 values but its time base has 3 samples"));
  }
}

TEST(Channel, RejectsEmptyName) {
  EXPECT_THROW((void)Channel::create(info(""), TimeBase::uniform(1, 1.0), {1.0}), OperatorError);
}

TEST(Channel, RejectsMissingTimeBase) {
  try {
    (void)Channel::create(info("x"), nullptr, {});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'x' has no time base"));
  }
}

TEST(Channel, AlignedOnlyWhenSharingTheTimeBaseObject) {
  const auto time = TimeBase::uniform(2, 1.0);
  const auto same_times = TimeBase::uniform(2, 1.0);
  const auto a = Channel::create(info("a"), time, {1.0, 2.0});
  const auto b = Channel::create(info("b"), time, {3.0, 4.0});
  const auto c = Channel::create(info("c"), same_times, {5.0, 6.0});
  EXPECT_TRUE(a->aligned_with(*b));
  EXPECT_FALSE(a->aligned_with(*c));
}

TEST(Channel, WithInfoSharesTimeBase) {
  const auto a = Channel::create(info("a", "m"), TimeBase::uniform(2, 1.0), {1.0, 2.0});
  const auto b = a->with_info(info("b", "m"));
  EXPECT_EQ(b->name(), "b");
  EXPECT_TRUE(a->aligned_with(*b));
}

TEST(SignConvention, RoundTripsThroughText) {
  for (auto c : {SignConvention::kNone, SignConvention::kIso8855, SignConvention::kCompass,
                 SignConvention::kClockwisePositive, SignConvention::kRightPositive}) {
    EXPECT_EQ(mathchan::sign_convention_from_string(mathchan::to_string(c)), c);
  }
}

TEST(SignConvention, UnknownNameListsValidOnes) {
  try {
    (void)mathchan::sign_convention_from_string("ccw");
    FAIL() << "expected an error";
  } catch (const mathchan::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown sign convention 'ccw'; use one of: none, iso8855"));
  }
}
