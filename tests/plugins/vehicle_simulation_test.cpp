// The vehicle operators on simulated VBOX logs, checked against the simulator's ground truth
// (issue acceptance numbers): 100 Hz, realistic sensor noise, both turn directions, a dropout.
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "mathchan/registry.hpp"
#include "mathchan/simulator.hpp"
#include "support/simulation.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::ChannelPtr;
using mathchan::Dataset;
using mathchan::OperatorResult;
using mathchan::ParamValue;
using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::SimulationResult;
using mathchan::test::SimParams;

namespace {

using Params = std::map<std::string, ParamValue, std::less<>>;

// Front-left corner and antenna of the default car, from the CoG (docs/simulator.md).
constexpr double kAntennaX = -0.5;
constexpr double kCornerX = 2.0;
constexpr double kCornerY = 0.9;

// Straight for 5 s, a 3 s turn-in, then a steady 40 m circle of the CoG at 40 km/h until 30 s,
// with the simulator's default noise (GPS velocity 0.03 m/s, gyro 0.05 °/s per sample, ...) and a
// 0.03 °/s gyro bias; the yaw-rate scale error is 0 (a scale error is a calibration, not noise:
// it would bias every yaw-rate radius by the same ratio).
SimulationResult run(const std::string& direction, SimParams extra = {}) {
  SimParams p{{"direction", direction},     {"straight_time", 5.0}, {"ramp_time", 3.0},
              {"duration", 30.0},           {"rate", 100.0},        {"imu_yaw_bias", 0.03},
              {"imu_yaw_scale_error", 0.0}, {"optical", 1.0},       {"seed", 3.0}};
  for (auto& [k, v] : extra) p[k] = v;
  return mathchan::simulate("steady_circle", p);
}

Registry vehicle() {
  Registry r;
  mathchan::register_vehicle(r);
  return r;
}

// Mean and largest |a − b| over steady-turn samples (t ≥ 10 s) where both are finite and the
// GPS has a fix; `count` samples compared.
struct Comparison {
  double mean_error = 0.0;
  double max_error = 0.0;
  double rms_error = 0.0;
  double mean_truth = 0.0;
  std::size_t count = 0;
};

Comparison compare_steady(const mathchan::Channel& estimate, const Dataset& truth,
                          const std::string& name) {
  const auto& t = *truth.at(name);
  const auto& valid = *truth.at("gps_valid");
  const auto& time = *t.time_base();
  Comparison c;
  double sum = 0.0, sum_sq = 0.0, sum_truth = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (time[i] < 10.0 || valid[i] == 0.0 || !std::isfinite(estimate[i])) continue;
    const double e = estimate[i] - t[i];
    sum += e;
    sum_sq += e * e;
    sum_truth += t[i];
    c.max_error = std::max(c.max_error, std::abs(e));
    ++c.count;
  }
  if (c.count == 0) return c;
  const auto n = static_cast<double>(c.count);
  c.mean_error = sum / n;
  c.rms_error = std::sqrt(sum_sq / n);
  c.mean_truth = sum_truth / n;
  return c;
}

class VehicleSimulation : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(VehicleSimulation, OneAntennaSideslipWithin015Degrees) {
  const auto sim = run(GetParam());
  const Dataset& log = sim.log;
  for (const char* method : {"angle", "rate"}) {
    const auto out =
        vehicle().call("sideslip_gps", {log.at("heading"), log.at("YawRate"), log.at("velocity")},
                       Params{{"method", std::string(method)}});
    const auto raw = compare_steady(*out.channels[0], sim.truth, "sideslip_antenna");
    EXPECT_GT(raw.count, 1900u);
    EXPECT_LT(std::abs(raw.mean_error), 0.15) << method;
    const auto smoothed =
        vehicle().call("sideslip_gps", {log.at("heading"), log.at("YawRate"), log.at("velocity")},
                       Params{{"method", std::string(method)}, {"smooth", 0.5}});
    const auto s = compare_steady(*smoothed.channels[0], sim.truth, "sideslip_antenna");
    EXPECT_LT(s.max_error, 0.15) << method;
    std::cout << fmt::format(
        "[ measured ] sideslip_gps {} {}: mean error {:.4f}°, RMS {:.4f}°, max {:.4f}° raw; max "
        "{:.4f}° with smooth=0.5 s; bias estimate {:.4f} °/s\n",
        GetParam(), method, raw.mean_error, raw.rms_error, raw.max_error, s.max_error,
        out.values.at("gyro_bias").value);
  }
}

TEST_P(VehicleSimulation, CornerRadiusFromOneAntennaWithin02Percent) {
  const auto sim = run(GetParam());
  const Dataset& log = sim.log;
  const auto out = vehicle().call("radius_at_point_one_antenna",
                                  {log.at("velocity"), log.at("heading"), log.at("YawRate")},
                                  Params{{"dx", kCornerX - kAntennaX}, {"dy", kCornerY}});
  const auto c = compare_steady(*out.channels[0], sim.truth, "radius_front_left_corner");
  EXPECT_GT(c.count, 1900u);
  EXPECT_LT(std::abs(c.mean_error / c.mean_truth), 0.002);
  std::cout << fmt::format(
      "[ measured ] one-antenna front-left radius {}: truth {:.3f} m, mean error {:.4f} % , "
      "RMS per sample {:.3f} %\n",
      GetParam(), c.mean_truth, 100.0 * c.mean_error / c.mean_truth,
      100.0 * c.rms_error / std::abs(c.mean_truth));
}

TEST_P(VehicleSimulation, CornerRadiusFromDualAntennaWithin02Percent) {
  const auto sim = run(GetParam());
  const Dataset& log = sim.log;
  // Bias-corrected yaw rate from the straight, then the vector form with the VBOX Slip_Angle.
  const auto slip =
      vehicle().call("sideslip_gps", {log.at("heading"), log.at("YawRate"), log.at("velocity")});
  const auto out = vehicle().call("radius_at_point",
                                  {log.at("velocity"), slip.channels[1], log.at("Slip_Angle")},
                                  Params{{"dx", kCornerX - kAntennaX}, {"dy", -kCornerY}});
  const auto c = compare_steady(*out.channels[0], sim.truth, "radius_front_right_corner");
  EXPECT_GT(c.count, 1900u);
  EXPECT_LT(std::abs(c.mean_error / c.mean_truth), 0.002);
  std::cout << fmt::format("[ measured ] dual-antenna front-right radius {}: mean error {:.4f} %\n",
                           GetParam(), 100.0 * c.mean_error / c.mean_truth);
}

TEST_P(VehicleSimulation, OpticalSideslipWithin005Degrees) {
  const auto sim = run(GetParam());
  const Dataset& log = sim.log;
  // Optical sensor at (1.5, −0.9) from the CoG: the CoG is at (−1.5, 0.9) from the sensor.
  const auto out =
      vehicle().call("sideslip_optical", {log.at("V_L"), log.at("V_Q"), log.at("YawRate")},
                     Params{{"sensor_to_point_x", -1.5}, {"sensor_to_point_y", 0.9}});
  const auto c = compare_steady(*out.channels[0], sim.truth, "sideslip_cog");
  EXPECT_GT(c.count, 1900u);
  EXPECT_LT(std::abs(c.mean_error), 0.05);
  std::cout << fmt::format(
      "[ measured ] optical sideslip {}: mean error {:.4f}°, RMS per sample {:.4f}°\n", GetParam(),
      c.mean_error, c.rms_error);
}

TEST_P(VehicleSimulation, SurvivesADropoutInTheTurn) {
  // One 0.5 s dropout (sats 0, speed 0, heading held) at a seeded time in the turn.
  const auto sim = run(GetParam(), {{"gps_dropouts", 1.0}, {"seed", 5.0}});
  const Dataset& log = sim.log;
  const auto& valid = *sim.truth.at("gps_valid");
  const auto& time = *valid.time_base();
  double lost_at = -1.0;
  for (std::size_t i = 0; i < valid.size() && lost_at < 0.0; ++i) {
    if (valid[i] == 0.0) lost_at = time[i];
  }
  ASSERT_GT(lost_at, 10.0) << "the seeded dropout should fall in the steady turn";
  for (double bridge : {0.0, 1.0}) {
    const auto out = vehicle().call(
        "radius_at_point_one_antenna", {log.at("velocity"), log.at("heading"), log.at("YawRate")},
        Params{{"dx", kCornerX - kAntennaX}, {"dy", kCornerY}, {"bridge_gaps", bridge}});
    const auto& radius = *out.channels[0];
    for (std::size_t i = 0; i < valid.size(); ++i) {
      if (valid[i] == 0.0) {
        EXPECT_TRUE(std::isnan(radius[i])) << "t " << time[i];
      }
    }
    const auto c = compare_steady(radius, sim.truth, "radius_front_left_corner");
    EXPECT_LT(std::abs(c.mean_error / c.mean_truth), 0.002) << "bridge " << bridge;
    // Without bridging nothing after the dropout is anchored; with it, all of it is.
    const std::size_t after = static_cast<std::size_t>((30.0 - lost_at - 0.5) * 100.0);
    if (bridge == 0.0) {
      EXPECT_EQ(out.values.at("unanchored_segments").value, 1.0);
    } else {
      EXPECT_GT(c.count, 1900u - 50u);
      EXPECT_GT(c.count, after);
    }
    const auto slip =
        vehicle().call("sideslip_gps", {log.at("heading"), log.at("YawRate"), log.at("velocity")},
                       Params{{"bridge_gaps", bridge}, {"smooth", 0.5}});
    EXPECT_LT(compare_steady(*slip.channels[0], sim.truth, "sideslip_antenna").max_error, 0.15);
  }
}

TEST_P(VehicleSimulation, VboxAndRaceboxConventionsGiveTheSameAnswer) {
  const auto sim = run(GetParam());
  const Dataset& log = sim.log;
  // The same run as a RaceBox/AiM-style logger writes it: heading −180…+180, lateral velocity
  // positive to the right, yaw rate positive anticlockwise (labelled so).
  auto relabel = [](const ChannelPtr& c, double sign, SignConvention convention, bool fold) {
    std::vector<double> v(c->values().begin(), c->values().end());
    for (double& x : v) {
      x *= sign;
      if (fold) x = std::remainder(x, 360.0);
    }
    mathchan::ChannelInfo info = c->info();
    info.convention = convention;
    return mathchan::Channel::create(info, c->time_base(), std::move(v));
  };
  const auto heading = relabel(log.at("heading"), 1.0, SignConvention::kCompass, true);
  const auto yaw = relabel(log.at("YawRate"), -1.0, SignConvention::kIso8855, false);
  const auto v_q = relabel(log.at("V_Q"), -1.0, SignConvention::kRightPositive, false);
  const Registry r = vehicle();
  auto same = [](const OperatorResult& a, const OperatorResult& b) {
    const auto& x = *a.channels[0];
    const auto& y = *b.channels[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::isnan(x[i])) {
        EXPECT_TRUE(std::isnan(y[i])) << i;
      } else {
        // Folding the heading into ±180° changes its last bits: agree to 1e-9 relative.
        EXPECT_NEAR(x[i], y[i], 1e-9 * std::max(1.0, std::abs(x[i]))) << i;
      }
    }
  };
  same(r.call("sideslip_gps", {log.at("heading"), log.at("YawRate"), log.at("velocity")}),
       r.call("sideslip_gps", {heading, yaw, log.at("velocity")}));
  const Params corner{{"dx", 2.5}, {"dy", 0.9}};
  same(r.call("radius_at_point_one_antenna",
              {log.at("velocity"), log.at("heading"), log.at("YawRate")}, corner),
       r.call("radius_at_point_one_antenna", {log.at("velocity"), heading, yaw}, corner));
  same(r.call("sideslip_optical", {log.at("V_L"), log.at("V_Q"), log.at("YawRate")}),
       r.call("sideslip_optical", {log.at("V_L"), v_q, yaw}));
  same(r.call("radius_of_turn", {log.at("velocity"), log.at("YawRate")}),
       r.call("radius_of_turn", {log.at("velocity"), yaw}));
  same(r.call("path_radius", {log.at("velocity"), log.at("heading")}),
       r.call("path_radius", {log.at("velocity"), heading}));
}

TEST_P(VehicleSimulation, LocalPositionFollowsTheTrueTrack) {
  const auto sim = run(GetParam(), {{"gps_position_noise", 0.0}});
  const auto out =
      vehicle().call("local_position", {sim.log.at("latitude_deg"), sim.log.at("longitude_deg")});
  const auto& east = *out.channels[0];
  const auto& north = *out.channels[1];
  const auto& true_east = *sim.truth.at("east_antenna");
  const auto& true_north = *sim.truth.at("north_antenna");
  // The simulator maps metres to degrees linearly with the origin's radii; over this 100 m track
  // that differs from the exact tangent plane by under a millimetre.
  double worst = 0.0;
  for (std::size_t i = 0; i < east.size(); ++i) {
    worst = std::max(worst, std::hypot(east[i] - (true_east[i] - true_east[0]),
                                       north[i] - (true_north[i] - true_north[0])));
  }
  EXPECT_LT(worst, 0.005);
  std::cout << fmt::format("[ measured ] local_position {}: largest distance to truth {:.2e} m\n",
                           GetParam(), worst);
}

TEST_P(VehicleSimulation, CircleFitOfTheAntennaTrackGivesItsRadius) {
  // Default GPS position noise (2 cm per component); the steady circle from 10 s on.
  const auto sim = run(GetParam());
  const auto track =
      vehicle().call("local_position", {sim.log.at("latitude_deg"), sim.log.at("longitude_deg")});
  const auto fit = vehicle().call("circle_fit", {track.channels[0], track.channels[1]},
                                  Params{{"t_start", 10.0}});
  const double truth = std::abs(sim.summary.at("radius_antenna").value);
  EXPECT_NEAR(fit.values.at("radius").value, truth, 0.01);
  EXPECT_NEAR(fit.values.at("rms_residual").value, 0.02, 0.005);
  EXPECT_GT(fit.values.at("arc_deg").value, 300.0);  // 20 s at 16 °/s
  std::cout << fmt::format(
      "[ measured ] circle_fit {}: radius {:.4f} m (truth {:.4f} m), RMS residual {:.4f} m, arc "
      "{:.0f}°\n",
      GetParam(), fit.values.at("radius").value, truth, fit.values.at("rms_residual").value,
      fit.values.at("arc_deg").value);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, VehicleSimulation, ::testing::Values("left", "right"),
                         [](const auto& p) { return p.param; });
