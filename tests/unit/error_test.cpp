#include "mathchan/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using mathchan::ExitCode;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

TEST(Error, EveryKindCarriesItsExitCode) {
  EXPECT_EQ(mathchan::UsageError("x").exit_code(), ExitCode::kUsage);
  EXPECT_EQ(mathchan::FileError("x").exit_code(), ExitCode::kInput);
  EXPECT_EQ(mathchan::OutputError("x").exit_code(), ExitCode::kOutput);
  EXPECT_EQ(mathchan::ExpressionError("x").exit_code(), ExitCode::kExpression);
  EXPECT_EQ(mathchan::GraphError("x").exit_code(), ExitCode::kGraph);
  EXPECT_EQ(mathchan::OperatorError("x").exit_code(), ExitCode::kOperator);
  EXPECT_EQ(mathchan::PluginError("x").exit_code(), ExitCode::kPlugin);
  EXPECT_EQ(mathchan::ScriptError("x").exit_code(), ExitCode::kScript);
}

TEST(Error, MalformedPointsAtFileLineColumn) {
  const auto e = mathchan::FileError::Malformed({"run.vbo", 12, 7}, "'abc' is not a number",
                                                "a decimal number");
  EXPECT_STREQ(e.what(), "run.vbo:12:7: 'abc' is not a number; expected a decimal number");
}

TEST(Error, LocationDropsUnknownParts) {
  EXPECT_EQ((mathchan::SourceLocation{"a.ch", 3, 0}.str()), "a.ch:3");
  EXPECT_EQ((mathchan::SourceLocation{"a.ch", 0, 0}.str()), "a.ch");
}

TEST(Error, CycleIsNamedInFull) {
  EXPECT_STREQ(mathchan::GraphError::Cycle({"a", "b", "c"}).what(),
               "channel definitions form a cycle: a -> b -> c -> a; break it by renaming or "
               "removing one definition");
}

TEST(NearestNames, OrdersByDistanceAndIgnoresCase) {
  EXPECT_THAT(mathchan::nearest_names("Velocity", {"heading", "velocity", "velocty", "x"}),
              ElementsAre("velocity", "velocty"));
}

TEST(NearestNames, LeavesOutFarNames) {
  EXPECT_THAT(mathchan::nearest_names("yaw", {"longitude", "satellites"}), IsEmpty());
}

TEST(DidYouMean, EmptyWhenNothingNear) {
  EXPECT_EQ(mathchan::did_you_mean({}), "");
  EXPECT_EQ(mathchan::did_you_mean({"a", "b"}), " (did you mean 'a', 'b'?)");
}
