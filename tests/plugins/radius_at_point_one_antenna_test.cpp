#include <cmath>

#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::kDegree;
using mathchan::test::make_channel;
using mathchan::test::point_on;
using mathchan::test::SteadyCircle;
using mathchan::test::TurnManoeuvre;

namespace {

class RadiusAtPointOneAntenna : public ::testing::TestWithParam<int> {};

}  // namespace

// One-antenna logger (compass heading, clockwise YawRate with a 0.1 °/s bias, speed) on a
// straight-then-steady turn; the front-left corner is 3.2 m ahead and 0.9 m left of the antenna.
TEST_P(RadiusAtPointOneAntenna, GivesTheCornerRadiusOfTheSteadyTurn) {
  const int direction = GetParam();
  TurnManoeuvre m;
  m.yaw_rate = direction * 25.0 * kDegree;
  m.sideslip = -direction * 2.0 * kDegree;
  const double v = 12.0;
  const auto time = TimeBase::uniform(1501, 100.0);
  std::vector<double> heading, yaw, speed;
  for (std::size_t i = 0; i < time->size(); ++i) {
    const double t = (*time)[i];
    heading.push_back(m.compass_heading(t));
    yaw.push_back(-m.r(t) / kDegree + 0.1);
    speed.push_back(v * 3.6);
  }
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto out = registry.call(
      "radius_at_point_one_antenna",
      {make_channel("velocity", "km/h", SignConvention::kNone, time, speed),
       make_channel("heading", "deg", SignConvention::kCompass, time, heading),
       make_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time, yaw)},
      {{"dx", 3.2}, {"dy", 0.9}, {"t_start", 0.5}, {"t_end", 4.5}});
  const SteadyCircle antenna{v / std::abs(m.yaw_rate), v, m.sideslip, direction};
  const auto corner = point_on(antenna, 3.2, 0.9);
  for (std::size_t i = 800; i < time->size(); i += 50) {
    EXPECT_NEAR((*out.channels[0])[i], corner.radius, 1e-6) << i;
    EXPECT_NEAR((*out.channels[1])[i], m.sideslip / kDegree, 1e-6) << i;
    EXPECT_NEAR((*out.channels[2])[i], corner.sideslip / kDegree, 1e-6) << i;
  }
  EXPECT_NEAR(out.values.at("gyro_bias").value, -0.1, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, RadiusAtPointOneAntenna, ::testing::Values(1, -1),
                         [](const auto& p) { return p.param > 0 ? "Left" : "Right"; });
