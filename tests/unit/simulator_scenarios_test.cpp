#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/simulator.hpp"
#include "support/simulation.hpp"
#include "support/test_paths.hpp"

using mathchan::simulate;
using mathchan::test::angle_difference;
using mathchan::test::exact;
using mathchan::test::kDeg;
using mathchan::test::values;
using ::testing::HasSubstr;

namespace {

std::size_t index_at(const mathchan::Dataset& d, double t) {
  return d.channels().front()->time_base()->lower_index(t);
}

double mean(const std::vector<double>& x, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t i = from; i < to; ++i) sum += x[i];
  return sum / static_cast<double>(to - from);
}

/// Time at which `y` first crosses `level` upwards, linearly interpolated.
double first_crossing(const std::vector<double>& t, const std::vector<double>& y, double level) {
  for (std::size_t i = 1; i < y.size(); ++i) {
    if (y[i - 1] < level && y[i] >= level) {
      return t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]);
    }
  }
  return std::nan("");
}

/// Radius of a point at (dx forward, dy left) from the measurement point M, from M's signed
/// radius and sideslip (the sign-free vector form).
double translated_radius(double radius_m, double beta_m, double dx, double dy) {
  return std::hypot(radius_m * std::sin(beta_m) + dx, radius_m * std::cos(beta_m) - dy);
}

}  // namespace

TEST(SimulatorScenarios, AreListedInOrder) {
  std::vector<std::string> names;
  for (const auto& s : mathchan::simulator_scenarios()) names.push_back(s.name);
  EXPECT_THAT(names, ::testing::ElementsAre("steady_circle", "app_note", "seed_paper",
                                            "un_r79_trailer", "iso4138_constant_radius",
                                            "iso4138_constant_speed", "iso7401_step_steer"));
}

TEST(SimulatorScenarios, EveryScenarioRunsWithItsDefaults) {
  for (const auto& s : mathchan::simulator_scenarios()) {
    const auto r = simulate(s.name, {{"rate", 10.0}});
    EXPECT_GT(r.log.at("velocity")->size(), 50U) << s.name;
    EXPECT_NEAR(r.log.at("velocity")->time_base()->median_rate_hz(), 10.0, 1e-9) << s.name;
    EXPECT_TRUE(r.truth.contains("radius_antenna")) << s.name;
    EXPECT_FALSE(r.summary.empty()) << s.name;
  }
}

TEST(AppNote, RearAntennaRunsOnTheSetCircleAtTheSetSpeed) {
  const auto r = simulate("app_note", exact());
  const std::size_t i = index_at(r.truth, 30.0);
  EXPECT_NEAR(r.truth.at("radius_antenna")->values()[i], -10.764, 1e-9);
  EXPECT_NEAR(r.truth.at("speed_antenna")->values()[i] * 3.6, 18.7, 1e-9);
  EXPECT_NEAR(r.log.at("velocity")->values()[i], 18.7, 1e-9);
  EXPECT_NEAR(r.summary.at("poi_distance").value, 3.99, 0.001);
}

TEST(AppNote, RadiusTranslatedFromTheAntennaMatchesTheSecondAntenna) {
  const auto r = simulate("app_note", exact());
  const auto speed = values(r.log, "velocity");
  const auto yaw_rate = values(r.log, "YawRate");
  const auto slip = values(r.log, "Slip_Angle");
  const auto poi_speed = values(r.log, "Velocity_POI");
  const auto truth_poi = values(r.truth, "icr_distance_poi");
  for (std::size_t i = index_at(r.log, 8.0); i < speed.size(); i += 50) {
    const double r_iso = -yaw_rate[i] / kDeg;
    const double radius_m = speed[i] / 3.6 / r_iso;
    const double translated = translated_radius(radius_m, slip[i] / kDeg, 3.79, 1.25);
    EXPECT_NEAR(translated, truth_poi[i], 1e-9) << i;
    EXPECT_NEAR(poi_speed[i] / 3.6 / std::abs(r_iso), truth_poi[i], 1e-9) << i;
  }
  EXPECT_GT(truth_poi[speed.size() - 1], 10.764);
}

TEST(SeedPaper, OpticalSensorGivesTheCogSideslip) {
  const auto r = simulate("seed_paper", exact());
  EXPECT_FALSE(r.log.contains("True_Head"));
  const auto v_l = values(r.log, "V_L");
  const auto v_q = values(r.log, "V_Q");
  const auto yaw_rate = values(r.log, "YawRate");
  const auto beta = values(r.truth, "sideslip_cog");
  // CoG as seen from the sensor at (1.6, -0.85).
  const double x_c = -1.6;
  const double y_c = 0.85;
  for (std::size_t i = 0; i < v_l.size(); i += 25) {
    const double r_iso = -yaw_rate[i] / kDeg;
    const double vx = v_l[i] / 3.6 - y_c * r_iso;
    const double vy = v_q[i] / 3.6 + x_c * r_iso;
    EXPECT_NEAR(std::atan2(vy, vx) * kDeg, beta[i], 1e-9) << i;
  }
  const std::size_t end = v_l.size() - 1;
  // Steady state of the single-track model: kappa (lr - m lf V^2 / (Cr L)).
  const double v = 50.0 / 3.6;
  EXPECT_NEAR(beta[end], (1.360 - 1340.0 * 1.102 * v * v / (120000.0 * 2.462)) / 60.0 * kDeg, 1e-9);
  EXPECT_NEAR(r.summary.at("sideslip_cog").value, beta[end], 1e-9);
}

TEST(SeedPaper, HeadingPlusIntegratedYawRateGivesTheAntennaSideslip) {
  const auto r = simulate("seed_paper", exact());
  const auto heading = values(r.log, "heading");
  const auto yaw_rate = values(r.log, "YawRate");
  const auto truth = values(r.truth, "sideslip_antenna");
  const std::size_t t0 = index_at(r.log, 5.0);
  double unwrapped = 0.0;
  double yaw = 0.0;
  for (std::size_t i = t0 + 1; i < heading.size(); ++i) {
    unwrapped += angle_difference(heading[i], heading[i - 1]);
    yaw += 0.01 * -(yaw_rate[i] + yaw_rate[i - 1]) / 2.0;
    // The compass heading is minus the ISO course: beta = beta0 - d(heading) - d(yaw).
    ASSERT_NEAR(truth[t0] - unwrapped - yaw, truth[i], 2e-4) << i;
  }
}

TEST(UnR79Trailer, CornerRadiusGrowsByTheChosenAmountInBothDirections) {
  for (const char* direction : {"left", "right"}) {
    for (const double growth : {0.55, 0.85}) {
      const auto r =
          simulate("un_r79_trailer", exact({{"growth", growth}, {"direction", direction}}));
      const auto corner = values(r.truth, "icr_distance_rear_outer_corner");
      const double r5 = mean(corner, index_at(r.truth, 5.0), index_at(r.truth, 29.0));
      const double r25 = mean(corner, index_at(r.truth, 45.0), corner.size());
      EXPECT_NEAR(r25 - r5, growth, 1e-9) << direction;
      EXPECT_NEAR(r.summary.at("R25_minus_R5").value, growth, 1e-9) << direction;
      EXPECT_NEAR(r.summary.at("R5").value, r5, 1e-9) << direction;
      const double sign = std::string(direction) == "left" ? 1.0 : -1.0;
      EXPECT_NEAR(r.truth.at("radius_coupling")->values()[corner.size() - 1], sign * 25.0, 1e-9);
      EXPECT_NEAR(r.log.at("velocity")->values()[index_at(r.log, 10.0)],
                  r.truth.at("speed_antenna")->values()[index_at(r.log, 10.0)] * 3.6, 1e-9);
    }
  }
}

TEST(UnR79Trailer, AxleDoesNotSlipAtLowSpeedAndTheCornerIsOutside) {
  const auto r = simulate("un_r79_trailer", exact({{"direction", "right"}}));
  const std::size_t i = index_at(r.truth, 15.0);
  EXPECT_NEAR(r.truth.at("sideslip_axle")->values()[i], 0.0, 1e-9);
  EXPECT_GT(r.truth.at("icr_distance_rear_outer_corner")->values()[i],
            r.truth.at("icr_distance_rear_inner_corner")->values()[i] + 2.0);
  EXPECT_GT(r.log.at("YawRate")->values()[i], 0.0);  // clockwise
  const auto late = r.truth.at("sideslip_axle")->values()[r.truth.at("yaw")->size() - 1];
  EXPECT_GT(late, 0.1);  // right turn at 25 km/h: the axle velocity points left, outwards
}

TEST(UnR79Trailer, CornerRadiusFollowsFromTheTrailerAntennaAndImu) {
  const auto r = simulate("un_r79_trailer", exact({{"growth", 0.85}}));
  const auto speed = values(r.log, "velocity");
  const auto yaw_rate = values(r.log, "YawRate");
  const auto slip = values(r.log, "Slip_Angle");
  const auto corner = values(r.truth, "icr_distance_rear_outer_corner");
  // Corner at (-2.5, -1.25) from the CoG, antenna at (-1.0, 0).
  for (std::size_t i = 0; i < speed.size(); i += 100) {
    const double r_iso = -yaw_rate[i] / kDeg;
    const double radius_m = speed[i] / 3.6 / r_iso;
    EXPECT_NEAR(translated_radius(radius_m, slip[i] / kDeg, -1.5, -1.25), corner[i], 1e-9) << i;
  }
}

TEST(SteadyCircle, AStepIntoTheCircleIsAUsageError) {
  for (const char* scenario : {"steady_circle", "app_note", "seed_paper", "iso4138_constant_radius",
                               "iso4138_constant_speed"}) {
    try {
      (void)simulate(scenario, {{"ramp_time", 0.0}});
      ADD_FAILURE() << scenario << ": no error";
    } catch (const mathchan::UsageError& e) {
      EXPECT_THAT(e.what(), HasSubstr("parameter 'ramp_time' of scenario '" +
                                      std::string(scenario) + "' must be at least 0.2 s, got 0"));
    }
  }
}

TEST(SteadyCircle, TheShortestRampGivesAPlausibleYawRate) {
  const auto r = simulate("steady_circle", exact({{"ramp_time", 0.2}}));
  const auto yaw = values(r.log, "YawRate");
  double largest = 0.0;
  for (double v : yaw) largest = std::max(largest, std::abs(v));
  // 40 km/h on 40 m: 15.9 deg/s steady; the sideslip settling in 0.2 s adds a few deg/s.
  const double steady = 40.0 / 3.6 / 40.0 * kDeg;
  EXPECT_GT(largest, steady * 0.99);
  EXPECT_LT(largest, steady * 1.5);
}

TEST(UnR79Trailer, ImpossibleGrowthIsAUsageError) {
  try {
    (void)simulate("un_r79_trailer", {{"growth", 40.0}});
    FAIL() << "no error";
  } catch (const mathchan::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("growth of 40 m cannot be reached"));
  }
}

TEST(Iso4138, CogStaysOnTheCircleWhileTheSpeedRises) {
  const auto r = simulate("iso4138_constant_radius", exact({{"rate", 10.0}}));
  const auto east = values(r.truth, "east_cog");
  const auto north = values(r.truth, "north_cog");
  const auto speed = values(r.truth, "speed_cog");
  const std::size_t from = index_at(r.truth, 6.0);
  // The circle's centre: 100 m to the left of the heading-North start of the turn.
  const std::size_t last = east.size() - 1;
  double centre_e = 0.0;
  double centre_n = 0.0;
  {
    // Centre from three far-apart samples on the circle.
    const std::size_t a = from;
    const std::size_t b = (from + last) / 2;
    const std::size_t c = last;
    const double ax = east[a], ay = north[a], bx = east[b], by = north[b], cx = east[c],
                 cy = north[c];
    const double d = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
    centre_e = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) +
                (cx * cx + cy * cy) * (ay - by)) /
               d;
    centre_n = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) +
                (cx * cx + cy * cy) * (bx - ax)) /
               d;
  }
  for (std::size_t i = from; i <= last; i += 7) {
    EXPECT_NEAR(std::hypot(east[i] - centre_e, north[i] - centre_n), 100.0, 1e-6) << i;
  }
  EXPECT_NEAR(speed[from] * 3.6, 20.0, 1e-9);
  EXPECT_NEAR(speed[last] * 3.6, 85.0, 1e-9);
  EXPECT_TRUE(std::is_sorted(speed.begin() + static_cast<std::ptrdiff_t>(from), speed.end()));
}

TEST(Iso4138, SideslipGradientIsTheSingleTrackOne) {
  const auto r = simulate("iso4138_constant_radius", exact({{"rate", 10.0}}));
  const auto beta = values(r.truth, "sideslip_cog");
  const auto ay = values(r.truth, "ay_cog");
  const std::size_t a = index_at(r.truth, 20.0);
  const std::size_t b = index_at(r.truth, 120.0);
  const double gradient = (beta[b] - beta[a]) / (ay[b] - ay[a]);
  // -m lf / (Cr L) of Abe's car, in deg per m/s^2.
  EXPECT_NEAR(gradient, -1500.0 * 1.1 / (120000.0 * 2.7) * kDeg, 2e-3 * std::abs(gradient));
  EXPECT_NEAR(r.summary.at("sideslip_gradient").value, -1500.0 * 1.1 / (120000.0 * 2.7) * kDeg,
              1e-12);
  const double wheel_gradient = (r.truth.at("steering_wheel_angle")->values()[b] -
                                 r.truth.at("steering_wheel_angle")->values()[a]) /
                                (ay[b] - ay[a]);
  const double k = 1500.0 / 2.7 * (1.6 / 110000.0 - 1.1 / 120000.0);
  EXPECT_NEAR(wheel_gradient, 16.0 * k * kDeg, 2e-3 * wheel_gradient);
}

TEST(Iso4138ConstantSpeed, SpeedStaysAndTheRadiusDecreasesInBothDirections) {
  for (const char* direction : {"left", "right"}) {
    const double sign = std::string(direction) == "left" ? 1.0 : -1.0;
    const auto r =
        simulate("iso4138_constant_speed", exact({{"rate", 10.0}, {"direction", direction}}));
    const auto speed = values(r.truth, "speed_cog");
    const auto radius = values(r.truth, "radius_cog");
    for (double v : speed) ASSERT_NEAR(v * 3.6, 100.0, 1e-9) << direction;
    // 100 km/h: R = V^2 / a_y from 0.3 to 5.5 m/s^2, after the 2 s straight and 4 s turn-in.
    const double v2 = std::pow(100.0 / 3.6, 2);
    const std::size_t hold = index_at(r.truth, 10.0);
    const std::size_t last = radius.size() - 1;
    EXPECT_NEAR(radius[hold], sign * v2 / 0.3, 1e-6) << direction;
    EXPECT_NEAR(radius[last], sign * v2 / 5.5, 1e-9) << direction;
    EXPECT_NEAR(r.summary.at("radius_start").value, sign * v2 / 0.3, 1e-9) << direction;
    EXPECT_NEAR(r.summary.at("radius_end").value, sign * v2 / 5.5, 1e-9) << direction;
    // The path's curvature (course turned per sample) never falls: the radius decreases.
    const auto course = values(r.truth, "course_cog");
    for (std::size_t i = hold; i + 2 <= last; ++i) {
      ASSERT_GE(sign * (course[i + 2] - course[i + 1]), sign * (course[i + 1] - course[i]) - 1e-9)
          << direction << " " << i;
    }
    const double ay_end = values(r.truth, "ay_cog")[last];
    EXPECT_NEAR(ay_end, sign * 5.5 * std::cos(values(r.truth, "sideslip_cog")[last] / kDeg), 1e-9);
  }
}

// Between the steady holds before and after the rise (the steady state of the single-track
// model, a_y = V r): delta_H = i_s (L/V^2 + K) a_y, beta = (l_r/V^2 - m l_f/(C_r L)) a_y,
// with Abe's car, in deg per m/s^2.
TEST(Iso4138ConstantSpeed, GradientsAreTheSingleTrackOnesInBothDirections) {
  const double v2 = std::pow(100.0 / 3.6, 2);
  const double k = 1500.0 / 2.7 * (1.6 / 110000.0 - 1.1 / 120000.0);
  const double wheel_gradient = 16.0 * (2.7 / v2 + k) * kDeg;
  const double sideslip_gradient = (1.6 / v2 - 1500.0 * 1.1 / (120000.0 * 2.7)) * kDeg;
  for (const char* direction : {"left", "right"}) {
    const auto r =
        simulate("iso4138_constant_speed", exact({{"rate", 10.0}, {"direction", direction}}));
    const auto speed = values(r.truth, "speed_cog");
    const auto yaw_rate = values(r.truth, "yaw_rate");
    const auto wheel = values(r.truth, "steering_wheel_angle");
    const auto beta = values(r.truth, "sideslip_cog");
    const auto radius = values(r.truth, "radius_cog");
    const std::size_t a = index_at(r.truth, r.summary.at("rise_start").value - 1.0);
    const std::size_t b = speed.size() - 1;
    const double ay_a = speed[a] * yaw_rate[a] / kDeg;
    const double ay_b = speed[b] * yaw_rate[b] / kDeg;
    const double day = ay_b - ay_a;
    EXPECT_NEAR(std::abs(day), 5.2, 1e-9) << direction;
    EXPECT_NEAR((wheel[b] - wheel[a]) / day, wheel_gradient, 1e-9 * wheel_gradient) << direction;
    EXPECT_NEAR((beta[b] - beta[a]) / day, sideslip_gradient, 1e-9 * std::abs(sideslip_gradient))
        << direction;
    const double understeer =
        ((wheel[b] - wheel[a]) / 16.0 - 2.7 * (1.0 / radius[b] - 1.0 / radius[a]) * kDeg) / day;
    EXPECT_NEAR(understeer, k * kDeg, 1e-9 * k * kDeg) << direction;
    EXPECT_NEAR(r.summary.at("steering_wheel_angle_gradient").value, wheel_gradient, 1e-12);
    EXPECT_NEAR(r.summary.at("understeer_gradient").value, k * kDeg, 1e-12);
    EXPECT_NEAR(r.summary.at("ackermann_gradient").value, 2.7 / v2 * kDeg, 1e-12);
    EXPECT_NEAR(r.summary.at("sideslip_gradient").value, sideslip_gradient, 1e-12);
  }
}

TEST(Iso4138ConstantSpeed, FallingLateralAccelerationIsAUsageError) {
  try {
    (void)simulate("iso4138_constant_speed",
                   {{"start_lateral_acceleration", 4.0}, {"end_lateral_acceleration", 2.0}});
    FAIL() << "no error";
  } catch (const mathchan::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario 'iso4138_constant_speed': "
                                    "'start_lateral_acceleration' must be lower than "
                                    "'end_lateral_acceleration'"));
  }
}

TEST(Iso7401, StepSteerReproducesTheReferenceResponse) {
  const auto reference = mathchan::test::numerics_case("iso7401_step_abe_80kmh");
  MATHCHAN_REQUIRE_SHARED(reference);
  const auto& expected = reference->at("result");
  const auto& vehicle = reference->at("vehicle");
  const auto r = simulate("iso7401_step_steer",
                          exact({{"rate", 1000.0},
                                 {"speed", 80.0},
                                 {"steer_ramp_time", 0.15},
                                 {"duration", 6.0},
                                 {"mass", vehicle.at("m").get<double>()},
                                 {"yaw_inertia", vehicle.at("Iz").get<double>()},
                                 {"lf", vehicle.at("lf").get<double>()},
                                 {"lr", vehicle.at("lr").get<double>()},
                                 {"cf", vehicle.at("Cf").get<double>()},
                                 {"cr", vehicle.at("Cr").get<double>()},
                                 {"steering_ratio", vehicle.at("steering_ratio").get<double>()}}));
  const auto seconds = r.truth.at("yaw_rate")->time_base()->seconds();
  const std::vector<double> t(seconds.begin(), seconds.end());
  const auto wheel = values(r.truth, "steering_wheel_angle");
  const auto yaw_rate = values(r.truth, "yaw_rate");
  const auto beta = values(r.truth, "sideslip_cog");
  const double wheel_ss = wheel.back();
  const double r_ss = yaw_rate.back();
  const double t0 = first_crossing(t, wheel, 0.5 * wheel_ss);
  const double response = first_crossing(t, yaw_rate, 0.9 * r_ss) - t0;
  const auto peak = static_cast<std::size_t>(std::max_element(yaw_rate.begin(), yaw_rate.end()) -
                                             yaw_rate.begin());
  const double y0 = yaw_rate[peak - 1];
  const double y1 = yaw_rate[peak];
  const double y2 = yaw_rate[peak + 1];
  const double shift = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
  const double peak_time = t[peak] + shift * (t[peak + 1] - t[peak]) - t0;
  const double peak_value = y1 - 0.25 * (y0 - y2) * shift;
  const double overshoot = (peak_value - r_ss) / r_ss;
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-3 * std::abs(want)); };
  near(response, expected.at("yaw_rate_response_time_s").get<double>());
  near(peak_time, expected.at("yaw_rate_peak_time_s").get<double>());
  near(overshoot, expected.at("yaw_rate_overshoot").get<double>());
  near(r_ss, expected.at("yaw_rate_ss_deg_s").get<double>());
  near(beta.back(), expected.at("sideslip_ss_deg").get<double>());
  near(peak_time * beta.back(), expected.at("TB_s_deg").get<double>());
  EXPECT_NEAR(r.summary.at("lateral_acceleration_ss").value, 4.0, 1e-9);
}

TEST(Iso7401, RightStepMirrorsTheLeftOneInTheVboxChannels) {
  const auto left = simulate("iso7401_step_steer", exact({{"direction", "left"}, {"imu_y", 0.0}}));
  const auto right =
      simulate("iso7401_step_steer", exact({{"direction", "right"}, {"imu_y", 0.0}}));
  const auto yl = values(left.log, "YawRate");
  const auto yr = values(right.log, "YawRate");
  const auto al = values(left.log, "Y_Accel");
  const auto ar = values(right.log, "Y_Accel");
  const auto hl = values(left.log, "heading");
  const auto hr = values(right.log, "heading");
  for (std::size_t i = 0; i < yl.size(); i += 10) {
    EXPECT_NEAR(yl[i], -yr[i], 1e-12);
    EXPECT_NEAR(al[i], -ar[i], 1e-12);
    EXPECT_NEAR(angle_difference(hl[i], 0.0), -angle_difference(hr[i], 0.0), 1e-9);
  }
  EXPECT_LT(yl.back(), -10.0);  // left turn: VBOX yaw rate negative
  EXPECT_GT(al.back(), 0.35);   // about 4 m/s^2 to the left
}
