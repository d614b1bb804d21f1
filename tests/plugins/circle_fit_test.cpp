#include <cmath>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::OperatorError;
using mathchan::OperatorResult;
using mathchan::ParamValue;
using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::test::kDegree;
using mathchan::test::make_channel;
using ::testing::HasSubstr;

namespace {

// Points on a circle about (cx, cy) from angle a0 over `arc` degrees, radially perturbed by
// normal noise of `sigma` m.
struct Track {
  std::vector<double> x, y;
};

Track arc_track(double cx, double cy, double radius, double a0, double arc, std::size_t n,
                double sigma = 0.0) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  Track t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = (a0 + arc * static_cast<double>(i) / static_cast<double>(n - 1)) * kDegree;
    const double r = radius + (sigma > 0.0 ? noise(rng) : 0.0);
    t.x.push_back(cx + r * std::cos(a));
    t.y.push_back(cy + r * std::sin(a));
  }
  return t;
}

OperatorResult fit(Track track, const std::map<std::string, ParamValue, std::less<>>& p = {}) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(track.x.size(), 10.0);
  return registry.call(
      "circle_fit",
      {make_channel("local_east", "m", SignConvention::kNone, time, std::move(track.x)),
       make_channel("local_north", "m", SignConvention::kNone, time, std::move(track.y))},
      p);
}

}  // namespace

TEST(CircleFit, RecoversAnExactArc) {
  const auto out = fit(arc_track(120.0, -45.0, 25.0, 30.0, 90.0, 200));
  EXPECT_NEAR(out.values.at("centre_x").value, 120.0, 1e-9);
  EXPECT_NEAR(out.values.at("centre_y").value, -45.0, 1e-9);
  EXPECT_NEAR(out.values.at("radius").value, 25.0, 1e-9);
  EXPECT_NEAR(out.values.at("rms_residual").value, 0.0, 1e-9);
  EXPECT_NEAR(out.values.at("arc_deg").value, 90.0, 1e-7);
  EXPECT_EQ(out.values.at("points").value, 200.0);
  EXPECT_EQ(out.values.at("radius").unit, "m");
}

TEST(CircleFit, IsWithinItsStandardErrorOnANoisyArc) {
  // 120° of a 25 m circle, 2000 points with 5 cm of radial noise: the Fisher information of
  // the geometric fit gives a standard error of 6.2 mm for the radius; allow 4 of them.
  const auto out = fit(arc_track(0.0, 0.0, 25.0, -100.0, 120.0, 2000, 0.05));
  EXPECT_NEAR(out.values.at("radius").value, 25.0, 0.025);
  EXPECT_NEAR(out.values.at("rms_residual").value, 0.05, 0.003);
}

TEST(CircleFit, CountsMoreThanOneLapClockwiseToo) {
  const auto out = fit(arc_track(5.0, 5.0, 12.0, 90.0, -720.0, 1441));
  EXPECT_NEAR(out.values.at("arc_deg").value, 720.0, 1e-6);
  EXPECT_NEAR(out.values.at("radius").value, 12.0, 1e-9);
}

TEST(CircleFit, UsesOnlyTheWindowAndSkipsNaN) {
  Track track = arc_track(0.0, 0.0, 30.0, 0.0, 180.0, 181);
  for (std::size_t i = 100; i < 181; ++i) track.x[i] += 5.0;  // a different curve after 10 s
  track.y[3] = std::numeric_limits<double>::quiet_NaN();
  const auto out = fit(track, {{"t_start", 0.0}, {"t_end", 9.9}});
  EXPECT_NEAR(out.values.at("radius").value, 30.0, 1e-9);
  EXPECT_EQ(out.values.at("points").value, 99.0);
  EXPECT_TRUE(std::isnan((*out.channels[0])[150]));
}

TEST(CircleFit, RefusesTooFewOrCollinearPoints) {
  try {
    (void)fit({{0.0, 1.0}, {0.0, 1.0}});
    FAIL() << "two points were fitted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs at least 3 points"));
  }
  try {
    (void)fit({{0.0, 1.0, 2.0, 3.0}, {0.0, 2.0, 4.0, 6.0}});
    FAIL() << "a straight line was fitted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the points lie on a straight line"));
  }
}
