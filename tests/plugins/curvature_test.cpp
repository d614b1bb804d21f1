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

namespace {

double curvature(double speed_kmh, double yaw_rate_clockwise_deg_s, double straight_speed = 0.5) {
  Registry r;
  mathchan::register_vehicle(r);
  const auto time = TimeBase::uniform(2, 10.0);
  const auto v = constant_channel("velocity", "km/h", SignConvention::kNone, time, speed_kmh);
  const auto yaw = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time,
                                    yaw_rate_clockwise_deg_s);
  return (*r.call("curvature", {v, yaw}, {{"min_speed", straight_speed}}).channels[0])[0];
}

}  // namespace

TEST(Curvature, IsYawRateOverSpeedWithIsoSign) {
  // 36 km/h = 10 m/s; 10 deg/s clockwise = right turn: κ = −(10°/s in rad/s) / 10 m/s.
  EXPECT_NEAR(curvature(36.0, 10.0), -10.0 * kDegree / 10.0, 1e-15);
  EXPECT_NEAR(curvature(36.0, -10.0), 10.0 * kDegree / 10.0, 1e-15);
}

TEST(Curvature, StaysFiniteWhenStraight) { EXPECT_EQ(curvature(36.0, 0.0), 0.0); }

TEST(Curvature, IsNaNBelowMinSpeed) {
  EXPECT_TRUE(std::isnan(curvature(1.0, 10.0)));
  EXPECT_FALSE(std::isnan(curvature(1.0, 10.0, 0.0)));
}
