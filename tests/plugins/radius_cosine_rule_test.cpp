#include <cmath>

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
using mathchan::test::point_on;
using mathchan::test::SteadyCircle;
using ::testing::HasSubstr;

namespace {

double cosine_rule(const SteadyCircle& circle, double dx, double dy, double app_note = 0.0) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(2, 100.0);
  const auto v =
      constant_channel("velocity", "km/h", SignConvention::kNone, time, circle.speed * 3.6);
  const auto r = constant_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, time,
                                  -circle.yaw_rate() / kDegree);
  const auto slip = constant_channel("Slip_Angle", "deg", SignConvention::kIso8855, time,
                                     circle.sideslip / kDegree);
  return (*registry
               .call("radius_cosine_rule", {v, r, slip},
                     {{"dx", dx}, {"dy", dy}, {"app_note_constants", app_note}})
               .channels[0])[0];
}

}  // namespace

TEST(RadiusCosineRule, IsExactForRightTurnsAheadOfTheAntenna) {
  const SteadyCircle circle{10.764, 18.7 / 3.6, 3.0 * kDegree, -1};
  for (double dy : {0.8, -0.8, 0.0}) {
    EXPECT_NEAR(cosine_rule(circle, 3.9, dy), std::abs(point_on(circle, 3.9, dy).radius), 1e-10)
        << "dy " << dy;
  }
}

// Computed literally (b = V/YawRate keeps its sign, negative in a left turn) the cosine rule
// also holds anticlockwise: −2·c·b·cos A changes sign together with b.
TEST(RadiusCosineRule, HoldsForLeftTurnsWhileBKeepsItsSign) {
  const SteadyCircle circle{10.764, 18.7 / 3.6, 3.0 * kDegree, 1};
  EXPECT_NEAR(cosine_rule(circle, 3.9, 0.8), std::abs(point_on(circle, 3.9, 0.8).radius), 1e-10);
}

TEST(RadiusCosineRule, AppNoteConstantsMakeTheRadiusLarger) {
  // The app note's 0.2777 and 0.0174 make b = V/r 0.28 % too large.
  const SteadyCircle circle{10.764, 18.7 / 3.6, 0.0, -1};
  const double b_ratio = 3.6 * 0.2777 / (0.0174 * 180.0 / std::numbers::pi);
  EXPECT_NEAR(b_ratio, 1.0028, 1e-4);
  EXPECT_NEAR(cosine_rule(circle, 1e-9, 0.0, 1.0), 10.764 * b_ratio, 1e-6);
}

TEST(RadiusCosineRule, RefusesPointsBehindTheAntenna) {
  try {
    (void)cosine_rule({10.0, 5.0, 0.0, -1}, -1.0, 0.5);
    FAIL() << "dx < 0 was accepted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter 'dx' must be > 0"));
    EXPECT_THAT(e.what(), HasSubstr("use 'radius_at_point'"));
  }
}
