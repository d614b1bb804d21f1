#include <cmath>

#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::constant_channel;
using mathchan::test::kDegree;
using mathchan::test::point_on;
using mathchan::test::SteadyCircle;

namespace {

class SideslipOptical : public ::testing::TestWithParam<int> {};

}  // namespace

// The paper's car: sensor at (1.03, 1.0) from the CoG, so the CoG is at (−1.03, −1.0) from the
// sensor. The sensor reads its own velocity in body axes; β at the CoG is the truth.
TEST_P(SideslipOptical, GivesTheCogSideslipFromTheSensorVelocity) {
  const SteadyCircle cog{40.0, 50.0 / 3.6, 0.65 * kDegree, GetParam()};
  const double sx = 1.03, sy = 1.0;
  const auto sensor = point_on(cog, sx, sy);
  const auto time = TimeBase::uniform(3, 100.0);
  const auto v_l = constant_channel("V_L", "km/h", SignConvention::kNone, time,
                                    3.6 * sensor.speed * std::cos(sensor.sideslip));
  // The lateral component as a right-positive channel: the operator must flip it.
  const auto v_q = constant_channel("V_Q", "m/s", SignConvention::kRightPositive, time,
                                    -sensor.speed * std::sin(sensor.sideslip));
  const auto yaw = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time,
                                    -cog.yaw_rate() / kDegree);
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto out = registry.call("sideslip_optical", {v_l, v_q, yaw},
                                 {{"sensor_to_point_x", -sx}, {"sensor_to_point_y", -sy}});
  EXPECT_NEAR((*out.channels[0])[1], cog.sideslip / kDegree, 1e-10);
  EXPECT_NEAR(std::hypot((*out.channels[1])[1], (*out.channels[2])[1]), cog.speed, 1e-10);
  // The paper's table gives the sensor seen from the CoG: used as is, the sign is wrong.
  const auto wrong = registry.call("sideslip_optical", {v_l, v_q, yaw},
                                   {{"sensor_to_point_x", sx}, {"sensor_to_point_y", sy}});
  EXPECT_GT(std::abs((*wrong.channels[0])[1] - cog.sideslip / kDegree), 1.0);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, SideslipOptical, ::testing::Values(1, -1),
                         [](const auto& p) { return p.param > 0 ? "Left" : "Right"; });

TEST(SideslipOpticalLimits, IsNaNBelowTheForwardSpeedLimit) {
  const auto time = TimeBase::uniform(2, 100.0);
  const auto v_l = constant_channel("V_L", "m/s", SignConvention::kNone, time, 0.5);
  const auto v_q = constant_channel("V_Q", "m/s", SignConvention::kIso8855, time, 0.1);
  const auto yaw = constant_channel("r", "deg/s", SignConvention::kIso8855, time, 0.0);
  Registry registry;
  mathchan::register_vehicle(registry);
  EXPECT_TRUE(std::isnan((*registry.call("sideslip_optical", {v_l, v_q, yaw}).channels[0])[0]));
}
