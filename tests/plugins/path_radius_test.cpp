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

namespace {

class PathRadius : public ::testing::TestWithParam<int> {};

// An antenna on a circle of 30 m at 36 km/h, compass heading from 300° through North, with a
// dropout (speed 0, heading held, as a VBOX writes it) from 3.0 to 3.5 s.
mathchan::OperatorResult circle_run(int direction, double window) {
  const double omega = direction * 10.0 / 30.0;  // rad/s, ISO
  const auto time = TimeBase::uniform(801, 100.0);
  std::vector<double> heading, speed;
  for (std::size_t i = 0; i < time->size(); ++i) {
    const double t = (*time)[i];
    const bool dropout = t >= 3.0 && t < 3.5;
    heading.push_back(dropout ? heading.back()
                              : std::fmod(300.0 - omega * t / kDegree + 720.0, 360.0));
    speed.push_back(dropout ? 0.0 : 36.0);
  }
  Registry registry;
  mathchan::register_vehicle(registry);
  return registry.call("path_radius",
                       {make_channel("velocity", "km/h", SignConvention::kNone, time, speed),
                        make_channel("heading", "deg", SignConvention::kCompass, time, heading)},
                       {{"window", window}});
}

}  // namespace

TEST_P(PathRadius, IsTheCircleRadiusThroughNorthAndAroundADropout) {
  for (double window : {0.0, 0.25}) {
    const auto out = circle_run(GetParam(), window);
    const auto& radius = *out.channels[0];
    for (std::size_t i = 0; i < radius.size(); ++i) {
      if (i >= 300 && i < 350) {
        EXPECT_TRUE(std::isnan(radius[i])) << i;
      } else {
        EXPECT_NEAR(radius[i], GetParam() * 30.0, 1e-7) << i << " window " << window;
      }
    }
    EXPECT_NEAR((*out.channels[1])[10], GetParam() / 30.0, 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(BothDirections, PathRadius, ::testing::Values(1, -1),
                         [](const auto& p) { return p.param > 0 ? "Left" : "Right"; });
