#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::OperatorError;
using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::constant_channel;
using mathchan::test::kDegree;
using mathchan::test::make_channel;
using mathchan::test::SteadyCircle;
using ::testing::HasSubstr;

namespace {

Registry vehicle() {
  Registry r;
  mathchan::register_vehicle(r);
  return r;
}

class RadiusOfTurn : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(RadiusOfTurn, IsSignedCircleRadiusFromVboxChannels) {
  const SteadyCircle circle{25.0, 10.0, 3.0 * kDegree, GetParam()};
  const auto time = TimeBase::uniform(5, 100.0);
  // VBOX: velocity in km/h, YawRate in deg/s positive clockwise.
  const auto speed =
      constant_channel("velocity", "km/h", SignConvention::kNone, time, circle.speed * 3.6);
  const auto yaw = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time,
                                    -circle.yaw_rate() / kDegree);
  const auto result = vehicle().call("radius_of_turn", {speed, yaw});
  const auto& radius = *result.channels.at(0);
  EXPECT_EQ(radius.unit(), "m");
  EXPECT_TRUE(radius.aligned_with(*speed));
  for (std::size_t i = 0; i < radius.size(); ++i) {
    EXPECT_NEAR(radius[i], GetParam() * 25.0, 1e-12);
  }
}

TEST_P(RadiusOfTurn, IsoAndClockwiseInputsAgree) {
  const double r_iso = GetParam() * 0.3;
  const auto time = TimeBase::uniform(3, 10.0);
  const auto speed = constant_channel("v", "m/s", SignConvention::kNone, time, 12.0);
  const auto iso = constant_channel("r", "rad/s", SignConvention::kIso8855, time, r_iso);
  const auto aim = constant_channel("GPS Gyro", "deg/s", SignConvention::kClockwisePositive, time,
                                    -r_iso / kDegree);
  const Registry registry = vehicle();
  const double a = (*registry.call("radius_of_turn", {speed, iso}).channels[0])[1];
  const double b = (*registry.call("radius_of_turn", {speed, aim}).channels[0])[1];
  EXPECT_NEAR(a, 12.0 / r_iso, 1e-12);
  EXPECT_NEAR(a, b, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, RadiusOfTurn, ::testing::Values(1, -1),
                         [](const auto& p) { return p.param > 0 ? "Left" : "Right"; });

TEST(RadiusOfTurnStraight, IsNaNBelowTheCurvatureThreshold) {
  const auto time = TimeBase::uniform(3, 10.0);
  const auto speed = constant_channel("v", "m/s", SignConvention::kNone, time, 20.0);
  // κ = 0.0019 rad/s / 20 m/s ≈ 9.5e-5 1/m: straight by default.
  const auto yaw = constant_channel("r", "rad/s", SignConvention::kIso8855, time, 0.0019);
  const Registry registry = vehicle();
  EXPECT_TRUE(std::isnan((*registry.call("radius_of_turn", {speed, yaw}).channels[0])[0]));
  const auto loose = registry.call("radius_of_turn", {speed, yaw}, {{"straight_curvature", 1e-5}});
  EXPECT_NEAR((*loose.channels[0])[0], 20.0 / 0.0019, 1e-6);
}

TEST(RadiusOfTurnStraight, DropoutAndLowSpeedGiveNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto time = TimeBase::uniform(4, 10.0);
  const auto speed = make_channel("v", "m/s", SignConvention::kNone, time, {10.0, nan, 0.2, 10.0});
  const auto yaw = make_channel("r", "rad/s", SignConvention::kIso8855, time, {0.5, 0.5, 0.5, nan});
  const mathchan::ChannelPtr radius_channel =
      vehicle().call("radius_of_turn", {speed, yaw}).channels[0];
  const auto& radius = *radius_channel;
  EXPECT_NEAR(radius[0], 20.0, 1e-12);
  EXPECT_TRUE(std::isnan(radius[1]));
  EXPECT_TRUE(std::isnan(radius[2]));
  EXPECT_TRUE(std::isnan(radius[3]));
}

TEST(RadiusOfTurnInputs, MisalignedChannelsAreRefused) {
  const auto speed =
      constant_channel("velocity", "m/s", SignConvention::kNone, TimeBase::uniform(3, 10.0), 5.0);
  const auto yaw = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive,
                                    TimeBase::uniform(3, 10.0), 5.0);
  try {
    (void)vehicle().call("radius_of_turn", {speed, yaw});
    FAIL() << "misaligned inputs were accepted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'radius_of_turn': channels 'velocity' and "
                                    "'YawRate' are on different time bases; resample"));
  }
}
