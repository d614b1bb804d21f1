#include "mathchan/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/QR>

#include "mathchan/error.hpp"
#include "support/simulation.hpp"

using mathchan::simulate;
using mathchan::UsageError;
using mathchan::test::angle_difference;
using mathchan::test::exact;
using mathchan::test::kDeg;
using mathchan::test::SimParams;
using mathchan::test::values;
using ::testing::HasSubstr;

namespace {

double message_of(const std::function<void()>& f, std::string& message) {
  try {
    f();
  } catch (const UsageError& e) {
    message = e.what();
    return 1.0;
  }
  return 0.0;
}

/// Index of the first sample at or after `t`.
std::size_t index_at(const mathchan::Dataset& d, double t) {
  return d.channels().front()->time_base()->lower_index(t);
}

struct CircleFit {
  double east;
  double north;
  double radius;
};

/// Algebraic (Kasa) least-squares circle through the points.
CircleFit fit_circle(const std::vector<double>& x, const std::vector<double>& y) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    a(row, 0) = x[i];
    a(row, 1) = y[i];
    a(row, 2) = 1.0;
    b(row) = x[i] * x[i] + y[i] * y[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  const double cx = c(0) / 2.0;
  const double cy = c(1) / 2.0;
  return {cx, cy, std::sqrt(c(2) + cx * cx + cy * cy)};
}

}  // namespace

TEST(SimulatorScenarios, ListsEveryScenarioWithParameters) {
  const auto scenarios = mathchan::simulator_scenarios();
  std::vector<std::string> names;
  for (const auto& s : scenarios) {
    names.push_back(s.name);
    EXPECT_FALSE(s.summary.empty()) << s.name;
    EXPECT_FALSE(s.params.empty()) << s.name;
  }
  EXPECT_THAT(names, ::testing::Contains("steady_circle"));
}

TEST(Simulate, UnknownScenarioNamesTheNearest) {
  std::string message;
  ASSERT_EQ(message_of([] { (void)simulate("steady_circel"); }, message), 1.0);
  EXPECT_THAT(message, HasSubstr("unknown scenario 'steady_circel'"));
  EXPECT_THAT(message, HasSubstr("did you mean 'steady_circle'"));
}

TEST(Simulate, UnknownParameterNamesTheNearest) {
  std::string message;
  ASSERT_EQ(message_of([] { (void)simulate("steady_circle", {{"radus", 30.0}}); }, message), 1.0);
  EXPECT_THAT(message, HasSubstr("scenario 'steady_circle' has no parameter 'radus'"));
  EXPECT_THAT(message, HasSubstr("'radius'"));
}

TEST(Simulate, WrongParameterTypeOrValueIsAUsageError) {
  std::string message;
  ASSERT_EQ(message_of([] { (void)simulate("steady_circle", {{"radius", "big"}}); }, message), 1.0);
  EXPECT_THAT(message, HasSubstr("parameter 'radius' of scenario 'steady_circle' takes a number"));
  ASSERT_EQ(message_of([] { (void)simulate("steady_circle", {{"radius", -3.0}}); }, message), 1.0);
  EXPECT_THAT(message, HasSubstr("must be greater than 0"));
  ASSERT_EQ(message_of(
                [] {
                  (void)simulate("steady_circle", {{"direction", "lefft"}});
                },
                message),
            1.0);
  EXPECT_THAT(message, HasSubstr("did you mean 'left'"));
}

TEST(SteadyCircle, LogHasTheVboxChannelsAtTheRate) {
  const auto r = simulate("steady_circle", {{"rate", 20.0}, {"duration", 10.0}});
  for (const char* name : {"sats", "lat", "long", "velocity", "heading", "height", "YawRate",
                           "Y_Accel", "True_Head", "Slip_Angle", "Steering_Angle"}) {
    EXPECT_TRUE(r.log.contains(name)) << name;
  }
  EXPECT_EQ(r.log.at("velocity")->unit(), "km/h");
  EXPECT_EQ(r.log.at("YawRate")->unit(), "deg/s");
  EXPECT_EQ(r.log.at("Y_Accel")->unit(), "g");
  EXPECT_EQ(r.log.at("heading")->convention(), mathchan::SignConvention::kCompass);
  EXPECT_EQ(r.log.at("YawRate")->convention(), mathchan::SignConvention::kClockwisePositive);
  EXPECT_EQ(r.log.at("Y_Accel")->convention(), mathchan::SignConvention::kIso8855);
  EXPECT_EQ(r.log.at("Slip_Angle")->convention(), mathchan::SignConvention::kIso8855);
  const auto& time = *r.log.at("velocity")->time_base();
  EXPECT_EQ(time.size(), 201U);
  EXPECT_NEAR(time.median_rate_hz(), 20.0, 1e-9);
  EXPECT_TRUE(r.truth.at("yaw")->aligned_with(*r.log.at("velocity")));
}

TEST(SteadyCircle, RadiusOfEveryPointMatchesTheClosedForm) {
  const double radius = 30.0;
  const auto r = simulate("steady_circle", exact({{"radius", radius}, {"speed", 36.0}}));
  const std::size_t i = index_at(r.truth, 20.0);
  const double beta = r.truth.at("sideslip_cog")->values()[i] / kDeg;
  const std::map<std::string, std::pair<double, double>> points{
      {"cog", {0.0, 0.0}},
      {"antenna", {-0.5, 0.0}},
      {"imu", {-0.2, 0.1}},
      {"front_left_corner", {2.0, 0.9}},
      {"front_right_corner", {2.0, -0.9}},
      {"rear_left_corner", {-2.5, 0.9}},
      {"rear_right_corner", {-2.5, -0.9}}};
  const double yaw_rate = r.truth.at("yaw_rate")->values()[i] / kDeg;
  for (const auto& [name, p] : points) {
    const double expected =
        std::hypot(radius * std::sin(beta) + p.first, radius * std::cos(beta) - p.second);
    EXPECT_NEAR(r.truth.at("icr_distance_" + name)->values()[i], expected, 1e-9) << name;
    EXPECT_NEAR(r.truth.at("radius_" + name)->values()[i], expected, 1e-9) << name;
    EXPECT_NEAR(r.truth.at("speed_" + name)->values()[i], std::abs(yaw_rate) * expected, 1e-9)
        << name;
  }
  EXPECT_NEAR(yaw_rate, 10.0 / radius, 1e-12);
}

TEST(SteadyCircle, SpeedOfEveryPointIsYawRateTimesIcrDistanceThroughTheTurnIn) {
  const auto r = simulate("steady_circle", exact({{"direction", "right"}}));
  const auto yaw_rate = values(r.truth, "yaw_rate");
  for (const char* point : {"antenna", "front_left_corner", "rear_right_corner"}) {
    const auto speed = values(r.truth, std::string("speed_") + point);
    const auto d = values(r.truth, std::string("icr_distance_") + point);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < speed.size(); ++i) {
      if (std::isnan(d[i])) continue;
      EXPECT_NEAR(speed[i], std::abs(yaw_rate[i]) / kDeg * d[i], 1e-9 * std::max(1.0, speed[i]));
      ++checked;
    }
    EXPECT_GT(checked, speed.size() / 2);
  }
}

TEST(SteadyCircle, YawIsTheIntegralOfTheYawRate) {
  const auto r = simulate("steady_circle", exact({{"rate", 100.0}}));
  const auto yaw = values(r.truth, "yaw");
  const auto rate = values(r.truth, "yaw_rate");
  double integral = yaw.front();
  for (std::size_t i = 1; i < yaw.size(); ++i) {
    integral += 0.01 * (rate[i] + rate[i - 1]) / 2.0;
    ASSERT_NEAR(integral, yaw[i], 1e-4) << i;
  }
}

TEST(SteadyCircle, HeadingIsTheAntennaCourseAndWrapsThrough360) {
  const auto r = simulate("steady_circle", exact({{"direction", "right"}, {"duration", 40.0}}));
  const auto heading = values(r.log, "heading");
  const auto course = values(r.truth, "course_antenna");
  bool wrapped = false;
  for (std::size_t i = 0; i < heading.size(); ++i) {
    EXPECT_GE(heading[i], 0.0);
    EXPECT_LT(heading[i], 360.0);
    EXPECT_NEAR(angle_difference(heading[i], 90.0 - course[i]), 0.0, 1e-9) << i;
    if (i > 0 && heading[i] < heading[i - 1] - 180.0) wrapped = true;
  }
  EXPECT_TRUE(wrapped);
}

TEST(SteadyCircle, SlipAngleIsTrueHeadMinusHeadingAndTheAntennaSideslip) {
  const auto r = simulate("steady_circle", exact({{"direction", "left"}}));
  const auto slip = values(r.log, "Slip_Angle");
  const auto true_head = values(r.log, "True_Head");
  const auto heading = values(r.log, "heading");
  const auto sideslip = values(r.truth, "sideslip_antenna");
  const auto yaw = values(r.truth, "yaw");
  for (std::size_t i = 0; i < slip.size(); ++i) {
    EXPECT_NEAR(slip[i], angle_difference(true_head[i], heading[i]), 1e-9);
    EXPECT_NEAR(slip[i], sideslip[i], 1e-9);
    EXPECT_NEAR(angle_difference(true_head[i], 90.0 - yaw[i]), 0.0, 1e-9);
  }
}

TEST(SteadyCircle, RightTurnHasPositiveYawRateAndRisingHeading) {
  const auto r = simulate("steady_circle", exact({{"direction", "right"}}));
  const std::size_t i = index_at(r.log, 10.0);
  EXPECT_GT(r.log.at("YawRate")->values()[i], 0.0);
  EXPECT_LT(r.truth.at("yaw_rate")->values()[i], 0.0);
  EXPECT_GT(
      angle_difference(r.log.at("heading")->values()[i + 1], r.log.at("heading")->values()[i]),
      0.0);
  EXPECT_LT(r.log.at("Y_Accel")->values()[i], 0.0);
  EXPECT_LT(r.log.at("Steering_Angle")->values()[i], 0.0);
}

TEST(SteadyCircle, LeftTurnHasNegativeYawRateAndLeftwardAcceleration) {
  const auto r = simulate("steady_circle", exact({{"direction", "left"}, {"speed", 50.0}}));
  const std::size_t i = index_at(r.log, 10.0);
  const double v = 50.0 / 3.6;
  EXPECT_NEAR(r.log.at("YawRate")->values()[i], -v / 40.0 * kDeg, 1e-9);
  EXPECT_GT(r.log.at("Y_Accel")->values()[i], 0.0);
  const double ay = r.log.at("Y_Accel")->values()[i] * 9.80665;
  const double ax = r.log.at("X_Accel")->values()[i] * 9.80665;
  const double r_rad = v / 40.0;
  EXPECT_NEAR(std::hypot(ax, ay), r_rad * r_rad * r.truth.at("icr_distance_imu")->values()[i],
              1e-9);
}

TEST(SteadyCircle, CircleFitOfTheAntennaTrackReturnsItsRadius) {
  const auto r = simulate("steady_circle", exact({{"radius", 25.0}, {"speed", 30.0}}));
  const std::size_t from = index_at(r.log, 6.0);
  const auto lat = values(r.log, "lat");
  const auto lon = values(r.log, "long");
  // Local tangent plane of the default origin (52 N, 1 W), WGS84.
  const double e2 = (2.0 - 1.0 / 298.257223563) / 298.257223563;
  const double s = std::sin(52.0 / kDeg);
  const double w = 1.0 - e2 * s * s;
  const double per_deg_lat = 6378137.0 * (1.0 - e2) / (w * std::sqrt(w)) / kDeg;
  const double per_deg_lon = 6378137.0 / std::sqrt(w) * std::cos(52.0 / kDeg) / kDeg;
  std::vector<double> x;
  std::vector<double> y;
  for (std::size_t i = from; i < lat.size(); ++i) {
    x.push_back((-lon[i] / 60.0 + 1.0) * per_deg_lon);
    y.push_back((lat[i] / 60.0 - 52.0) * per_deg_lat);
  }
  const CircleFit fit = fit_circle(x, y);
  const std::size_t i = index_at(r.truth, 10.0);
  const double beta = r.truth.at("sideslip_cog")->values()[i] / kDeg;
  const double expected = std::hypot(25.0 * std::sin(beta) - 0.5, 25.0 * std::cos(beta));
  EXPECT_NEAR(fit.radius, expected, 1e-6);
}

TEST(Simulate, SameSeedGivesTheSameLogAndAnotherSeedAnother) {
  const auto a = simulate("steady_circle", {{"seed", 7.0}, {"duration", 8.0}});
  const auto b = simulate("steady_circle", {{"seed", 7.0}, {"duration", 8.0}});
  const auto c = simulate("steady_circle", {{"seed", 8.0}, {"duration", 8.0}});
  for (const auto& channel : a.log.channels()) {
    EXPECT_EQ(values(a.log, channel->name()), values(b.log, channel->name())) << channel->name();
  }
  EXPECT_NE(values(a.log, "YawRate"), values(c.log, "YawRate"));
  EXPECT_NE(values(a.log, "velocity"), values(c.log, "velocity"));
}

TEST(Simulate, NoiseAndBiasHaveTheStatisticsThatWereSet) {
  const auto r = simulate("steady_circle", {{"straight_time", 60.0},
                                            {"ramp_time", 0.5},
                                            {"duration", 61.0},
                                            {"imu_yaw_bias", 0.3},
                                            {"imu_yaw_noise", 0.2},
                                            {"gps_velocity_noise", 0.05}});
  const std::size_t n = index_at(r.log, 59.0);
  const auto yaw_rate = values(r.log, "YawRate");
  const auto speed = values(r.log, "velocity");
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += yaw_rate[i];
  mean /= static_cast<double>(n);
  double var = 0.0;
  double speed_var = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    var += (yaw_rate[i] - mean) * (yaw_rate[i] - mean);
    speed_var += (speed[i] / 3.6 - 40.0 / 3.6) * (speed[i] / 3.6 - 40.0 / 3.6);
  }
  const double sigma = std::sqrt(var / static_cast<double>(n - 1));
  EXPECT_NEAR(mean, 0.3, 0.02);
  EXPECT_NEAR(sigma, 0.2, 0.02);
  EXPECT_NEAR(std::sqrt(speed_var / static_cast<double>(n)), 0.05, 0.005);
  // Heading noise on the straight is about velocity noise / speed.
  const auto heading = values(r.log, "heading");
  double heading_var = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = angle_difference(heading[i], 0.0);
    heading_var += d * d;
  }
  EXPECT_NEAR(std::sqrt(heading_var / static_cast<double>(n)), 0.05 / (40.0 / 3.6) * kDeg, 0.03);
}

TEST(Simulate, DropoutsLogZeroSatellitesWhereTheTruthSaysSo) {
  const auto r = simulate("steady_circle", {{"gps_dropouts", 3.0}, {"gps_dropout_duration", 0.5}});
  const auto sats = values(r.log, "sats");
  const auto valid = values(r.truth, "gps_valid");
  const auto speed = values(r.log, "velocity");
  std::size_t lost = 0;
  for (std::size_t i = 0; i < sats.size(); ++i) {
    EXPECT_EQ(sats[i] == 0.0, valid[i] == 0.0) << i;
    if (sats[i] == 0.0) {
      ++lost;
      EXPECT_EQ(speed[i], 0.0);
    } else {
      EXPECT_EQ(sats[i], 12.0);
    }
  }
  EXPECT_GE(lost, 50U);
  EXPECT_LE(lost, 150U);
}

TEST(Simulate, LatencyDelaysTheGpsOutputs) {
  const auto r = simulate("steady_circle", exact({{"gps_latency", 0.05}, {"rate", 100.0}}));
  const auto heading = values(r.log, "heading");
  const auto course = values(r.truth, "course_antenna");
  const std::size_t i = index_at(r.log, 20.0);
  EXPECT_NEAR(angle_difference(heading[i], 90.0 - course[i - 5]), 0.0, 1e-9);
  EXPECT_GT(std::abs(angle_difference(heading[i], 90.0 - course[i])), 0.1);
}
