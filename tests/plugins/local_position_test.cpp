#include <cmath>
#include <limits>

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

constexpr double kA = 6378137.0;
constexpr double kE2 = (1.0 / 298.257223563) * (2.0 - 1.0 / 298.257223563);

OperatorResult local(const char* op, std::vector<double> lat, std::vector<double> lon,
                     const std::map<std::string, ParamValue, std::less<>>& params = {}) {
  Registry registry;
  mathchan::register_vehicle(registry);
  const auto time = TimeBase::uniform(lat.size(), 10.0);
  return registry.call(op,
                       {make_channel("lat", "deg", SignConvention::kNone, time, std::move(lat)),
                        make_channel("long", "deg", SignConvention::kNone, time, std::move(lon))},
                       params);
}

// Meridian arc length from lat0 to lat1 (rad), Simpson's rule on M(φ).
double meridian_arc(double lat0, double lat1) {
  auto m = [](double phi) {
    const double s = std::sin(phi);
    return kA * (1.0 - kE2) / std::pow(1.0 - kE2 * s * s, 1.5);
  };
  const int n = 200;
  const double h = (lat1 - lat0) / n;
  double sum = m(lat0) + m(lat1);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * m(lat0 + i * h);
  return sum * h / 3.0;
}

}  // namespace

TEST(LocalPosition, NorthIsTheMeridianArc) {
  const double lat0 = 52.0, dlat = 0.001;
  const auto out = local("local_position", {lat0, lat0 + dlat}, {-1.0, -1.0});
  EXPECT_NEAR((*out.channels[0])[1], 0.0, 1e-9);
  EXPECT_NEAR((*out.channels[1])[1], meridian_arc(lat0 * kDegree, (lat0 + dlat) * kDegree), 1e-4);
  EXPECT_EQ(out.values.at("origin_latitude").value, lat0);
}

TEST(LocalPosition, EastIsAlongTheParallelTangent) {
  const double phi = 52.0 * kDegree, dlon = 0.002 * kDegree;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(phi) * std::sin(phi));
  const auto out = local("local_position", {52.0, 52.0}, {-1.0, -0.998});
  EXPECT_NEAR((*out.channels[0])[1], n * std::cos(phi) * std::sin(dlon), 1e-6);
  // The parallel curves away from the tangent plane, towards the pole.
  EXPECT_NEAR((*out.channels[1])[1], n * std::sin(phi) * std::cos(phi) * (1.0 - std::cos(dlon)),
              1e-6);
  EXPECT_NEAR((*local("local_east", {52.0, 52.0}, {-1.0, -0.998}).channels[0])[1],
              (*out.channels[0])[1], 1e-12);
  EXPECT_NEAR((*local("local_north", {52.0, 52.0}, {-1.0, -0.998}).channels[0])[1],
              (*out.channels[1])[1], 1e-12);
}

TEST(LocalPosition, WestPositiveLongitudeAndAGivenOrigin) {
  const auto east = local("local_east", {52.0, 52.0}, {-1.0, -0.998});
  const auto west =
      local("local_east", {52.0, 52.0}, {1.0, 0.998}, {{"longitude_positive", "west"}});
  EXPECT_NEAR((*west.channels[0])[1], (*east.channels[0])[1], 1e-9);
  const auto origin = local("local_east", {52.0, 52.0}, {-0.998, -0.998},
                            {{"origin_latitude", 52.0}, {"origin_longitude", -1.0}});
  EXPECT_NEAR((*origin.channels[0])[0], (*east.channels[0])[1], 1e-9);
}

TEST(LocalPosition, SkipsMissingFixes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto out = local("local_position", {nan, 52.0, nan}, {nan, -1.0, -1.0});
  EXPECT_TRUE(std::isnan((*out.channels[0])[0]));
  EXPECT_EQ((*out.channels[0])[1], 0.0);
  EXPECT_TRUE(std::isnan((*out.channels[1])[2]));
  EXPECT_EQ(out.values.at("origin_longitude").value, -1.0);
}

TEST(LocalPosition, SaysWhenTheLatitudeIsInMinutes) {
  try {
    (void)local("local_position", {3120.0}, {60.0});
    FAIL() << "a latitude of 3120 degrees was accepted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("origin latitude 3120° is outside ±90°"));
    EXPECT_THAT(e.what(), HasSubstr("divide by 60"));
  }
}
