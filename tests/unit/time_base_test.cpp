#include "mathchan/time_base.hpp"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::OperatorError;
using mathchan::TimeBase;
using ::testing::HasSubstr;

TEST(TimeBase, KeepsTimesAndUtcStart) {
  const auto time = TimeBase::create({0.0, 0.1, 0.25}, 3600.5);
  ASSERT_EQ(time->size(), 3u);
  EXPECT_DOUBLE_EQ((*time)[2], 0.25);
  EXPECT_DOUBLE_EQ(time->duration(), 0.25);
  ASSERT_TRUE(time->utc_start().has_value());
  EXPECT_DOUBLE_EQ(*time->utc_start(), 3600.5);
}

TEST(TimeBase, AcceptsEmptyAndSingleSample) {
  EXPECT_TRUE(TimeBase::create({})->empty());
  const auto one = TimeBase::create({5.0});
  EXPECT_EQ(one->size(), 1u);
  EXPECT_DOUBLE_EQ(one->duration(), 0.0);
  EXPECT_DOUBLE_EQ(one->median_rate_hz(), 0.0);
}

TEST(TimeBase, RejectsRepeatedTimeNamingTheSample) {
  try {
    (void)TimeBase::create({0.0, 0.1, 0.1}, std::nullopt, "log 'a.vbo'");
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("log 'a.vbo': time must increase strictly"));
    EXPECT_THAT(e.what(), HasSubstr("sample 2 (0.1 s) is not after sample 1 (0.1 s)"));
  }
}

TEST(TimeBase, RejectsBackwardJump) {
  EXPECT_THROW((void)TimeBase::create({0.0, 1.0, 0.5}), OperatorError);
}

TEST(TimeBase, RejectsNonFiniteTime) {
  try {
    (void)TimeBase::create({0.0, std::numeric_limits<double>::quiet_NaN()});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("time at sample 1 is not a finite number"));
  }
}

TEST(TimeBase, UniformHasExactRate) {
  const auto time = TimeBase::uniform(101, 100.0, 2.0);
  EXPECT_DOUBLE_EQ(time->front(), 2.0);
  EXPECT_DOUBLE_EQ(time->back(), 3.0);
  EXPECT_NEAR(time->median_rate_hz(), 100.0, 1e-9);
}

TEST(TimeBase, UniformRejectsZeroRate) {
  EXPECT_THROW((void)TimeBase::uniform(3, 0.0), OperatorError);
}

TEST(TimeBase, MedianRateIgnoresOneGap) {
  const auto time = TimeBase::create({0.0, 0.1, 0.2, 5.0, 5.1, 5.2});
  EXPECT_NEAR(time->median_rate_hz(), 10.0, 1e-9);
}

TEST(TimeBase, LowerIndexFindsFirstSampleAtOrAfter) {
  const auto time = TimeBase::create({0.0, 0.1, 0.2});
  EXPECT_EQ(time->lower_index(-1.0), 0u);
  EXPECT_EQ(time->lower_index(0.1), 1u);
  EXPECT_EQ(time->lower_index(0.15), 2u);
  EXPECT_EQ(time->lower_index(9.0), 3u);
}
