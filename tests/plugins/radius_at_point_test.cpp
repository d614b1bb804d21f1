#include <cmath>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::ChannelPtr;
using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::constant_channel;
using mathchan::test::kDegree;
using mathchan::test::make_channel;
using mathchan::test::point_on;
using mathchan::test::SteadyCircle;

namespace {

struct Case {
  int direction;
  double sideslip_deg;
  double dx;
  double dy;
};

class RadiusAtPoint : public ::testing::TestWithParam<Case> {
 protected:
  // VBOX channels of the body on the circle: km/h, clockwise deg/s, Slip_Angle (ISO) in deg.
  void SetUp() override {
    const Case c = GetParam();
    circle_ = {12.0, 6.0, c.sideslip_deg * kDegree, c.direction};
    time_ = TimeBase::uniform(4, 100.0);
    speed_ =
        constant_channel("velocity", "km/h", SignConvention::kNone, time_, circle_.speed * 3.6);
    yaw_ = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time_,
                            -circle_.yaw_rate() / kDegree);
    slip_ = constant_channel("Slip_Angle", "deg", SignConvention::kIso8855, time_,
                             circle_.sideslip / kDegree);
    mathchan::register_vehicle(registry_);
  }
  double call(const char* op, std::map<std::string, mathchan::ParamValue, std::less<>> extra = {},
              std::size_t channel = 0) {
    extra["dx"] = GetParam().dx;
    extra["dy"] = GetParam().dy;
    return (*registry_.call(op, {speed_, yaw_, slip_}, extra).channels.at(channel))[2];
  }
  SteadyCircle circle_;
  mathchan::TimeBasePtr time_;
  ChannelPtr speed_, yaw_, slip_;
  Registry registry_;
};

}  // namespace

TEST_P(RadiusAtPoint, MatchesTheBodyGeometry) {
  const auto truth = point_on(circle_, GetParam().dx, GetParam().dy);
  EXPECT_NEAR(call("radius_at_point"), truth.radius, 1e-12);
  EXPECT_NEAR(call("radius_at_point", {{"absolute", 1.0}}), std::abs(truth.radius), 1e-12);
}

TEST_P(RadiusAtPoint, SpeedAtPointMatchesTheBodyGeometry) {
  const auto truth = point_on(circle_, GetParam().dx, GetParam().dy);
  EXPECT_NEAR(call("speed_at_point"), truth.speed, 1e-12);
  // |v_P| = |r|·R_P at every point.
  EXPECT_NEAR(call("speed_at_point"), std::abs(circle_.yaw_rate() * truth.radius), 1e-12);
  EXPECT_NEAR(std::hypot(call("speed_at_point", {}, 1), call("speed_at_point", {}, 2)), truth.speed,
              1e-12);
}

TEST_P(RadiusAtPoint, SideslipAtPointMatchesTheBodyGeometry) {
  const auto truth = point_on(circle_, GetParam().dx, GetParam().dy);
  EXPECT_NEAR(call("sideslip_at_point"), truth.sideslip / kDegree, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(PointsAndDirections, RadiusAtPoint,
                         ::testing::Values(Case{1, 0.0, 0.0, 0.0}, Case{-1, 0.0, 0.0, 0.0},
                                           Case{1, 4.0, 3.99, 0.8}, Case{-1, 4.0, 3.99, 0.8},
                                           Case{1, -3.0, 3.99, -0.8}, Case{-1, -3.0, 3.99, -0.8},
                                           Case{1, 2.0, -4.5, 1.1}, Case{-1, 2.0, -4.5, -1.1},
                                           Case{1, 1.0, 0.0, -6.0}, Case{-1, 1.0, 1.0, 6.0}),
                         [](const auto& p) {
                           return std::string(p.param.direction > 0 ? "Left" : "Right") +
                                  std::to_string(p.index);
                         });

TEST(RadiusAtPointInputs, WithoutSideslipTheAntennaHasNone) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const SteadyCircle circle{15.0, 5.0, 0.0, -1};
  const auto time = TimeBase::uniform(2, 10.0);
  const auto v = constant_channel("v", "m/s", SignConvention::kNone, time, circle.speed);
  const auto r = constant_channel("r", "rad/s", SignConvention::kIso8855, time, circle.yaw_rate());
  const auto out = registry.call("radius_at_point", {v, r}, {{"dx", 2.5}, {"dy", -0.9}});
  EXPECT_NEAR((*out.channels[0])[0], point_on(circle, 2.5, -0.9).radius, 1e-12);
}

TEST(RadiusAtPointInputs, StraightAndDropoutGiveNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(3, 10.0);
  const auto v = make_channel("v", "m/s", SignConvention::kNone, time, {10.0, nan, 10.0});
  const auto r = make_channel("r", "rad/s", SignConvention::kIso8855, time, {0.0, 0.5, 0.5});
  const auto beta = make_channel("b", "deg", SignConvention::kIso8855, time, {0.0, 0.0, nan});
  const mathchan::ChannelPtr out_channel =
      registry.call("radius_at_point", {v, r, beta}, {{"dx", 1.0}}).channels[0];
  const auto& out = *out_channel;
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(std::isnan(out[i])) << i;
}
