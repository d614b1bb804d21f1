#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::constant_channel;
using mathchan::test::kDegree;

TEST(LateralAcceleration, IsSpeedTimesYawRateLeftPositive) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(2, 10.0);
  const auto v = constant_channel("velocity", "km/h", SignConvention::kNone, time, 72.0);
  for (double clockwise : {10.0, -10.0}) {
    const auto r =
        constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time, clockwise);
    const mathchan::ChannelPtr a_channel =
        registry.call("lateral_acceleration", {v, r}).channels[0];
    const auto& a = *a_channel;
    EXPECT_NEAR(a[0], -20.0 * clockwise * kDegree, 1e-12);
    EXPECT_EQ(a.unit(), "m/s^2");
  }
}
