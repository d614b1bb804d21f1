#include <cmath>

#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::make_channel;

namespace {

std::vector<double> slip(std::vector<double> true_head, std::vector<double> heading,
                         std::vector<double> speed = {}) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(true_head.size(), 10.0);
  std::vector<mathchan::ChannelPtr> inputs{
      make_channel("True_Head", "deg", SignConvention::kCompass, time, std::move(true_head)),
      make_channel("heading", "deg", SignConvention::kCompass, time, std::move(heading))};
  if (!speed.empty()) {
    inputs.push_back(make_channel("velocity", "km/h", SignConvention::kNone, time, speed));
  }
  const mathchan::ChannelPtr out_channel =
      registry.call("sideslip_dual_antenna", inputs).channels[0];
  const auto& out = *out_channel;
  return {out.values().begin(), out.values().end()};
}

}  // namespace

TEST(SideslipDualAntenna, IsTrueHeadMinusHeading) {
  // Body axis at 100° compass, velocity at 97°: the velocity points 3° left of the body axis,
  // so the ISO sideslip is +3° (= True_Head − heading).
  const auto b = slip({100.0, 40.0}, {97.0, 43.5});
  EXPECT_NEAR(b[0], 3.0, 1e-12);
  EXPECT_NEAR(b[1], -3.5, 1e-12);
}

TEST(SideslipDualAntenna, WrapsWhenTheHeadingsStraddleNorth) {
  const auto b = slip({1.0, 358.5, 180.0}, {359.0, 2.0, 180.0});
  EXPECT_NEAR(b[0], 2.0, 1e-12);
  EXPECT_NEAR(b[1], -3.5, 1e-12);
  EXPECT_NEAR(b[2], 0.0, 1e-12);
}

TEST(SideslipDualAntenna, IsNaNWhenNearlyStationary) {
  const auto b = slip({10.0, 10.0}, {5.0, 5.0}, {1.0, 20.0});
  EXPECT_TRUE(std::isnan(b[0]));
  EXPECT_NEAR(b[1], 5.0, 1e-12);
}
