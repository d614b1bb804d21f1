#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "mathchan/simulator.hpp"
#include "signal/register_signal.hpp"
#include "support/test_paths.hpp"

using mathchan::ParamValue;
using mathchan::ScriptReport;

namespace {

struct R79Case {
  std::string direction;
  double growth;
  bool passes;
};

std::string case_name(const ::testing::TestParamInfo<R79Case>& info) {
  return info.param.direction + (info.param.growth < 0.7 ? "Pass" : "Fail");
}

class EceR79Script : public ::testing::TestWithParam<R79Case> {};

double value_of(const ScriptReport& report, const std::string& name) {
  for (const auto& v : report.values) {
    if (v.name == name) return v.value;
  }
  ADD_FAILURE() << "no value '" << name << "'";
  return std::nan("");
}

// The shipped script on a simulated UN R79 run (a trailer GPS/IMU with dual antenna, default
// sensor noise) against the simulator's exact corner radii.
TEST_P(EceR79Script, VerdictAndGrowthMatchTheSimulatorTruth) {
  const R79Case c = GetParam();
  const std::map<std::string, ParamValue, std::less<>> params{
      {"direction", c.direction}, {"growth", c.growth}, {"seed", 7.0}};
  const mathchan::SimulationResult sim = mathchan::simulate("un_r79_trailer", params);
  mathchan::Registry registry;
  mathchan::register_signal(registry);
  mathchan::ScriptOptions options;
  options.logs = {"simulated.vbo"};
  options.open_log = [&](const std::string&) { return sim.log; };
  const ScriptReport report = mathchan::run_script(
      mathchan::test::source_dir() + "/scripts/ece_r79_trailer_circle.lua", registry, options);
  EXPECT_NEAR(value_of(report, "R5"), sim.summary.at("R5").value, 0.05);
  EXPECT_NEAR(value_of(report, "R25"), sim.summary.at("R25").value, 0.05);
  EXPECT_NEAR(value_of(report, "delta_R"), sim.summary.at("R25_minus_R5").value, 0.05);
  ASSERT_EQ(report.checks.size(), 1u);
  EXPECT_EQ(report.checks[0].clause, "UN R79 6.3.2");
  EXPECT_EQ(report.checks[0].limit, 0.7);
  EXPECT_EQ(report.passed(), c.passes);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, EceR79Script,
                         ::testing::Values(R79Case{"left", 0.55, true},
                                           R79Case{"left", 0.85, false},
                                           R79Case{"right", 0.55, true},
                                           R79Case{"right", 0.85, false}),
                         case_name);

}  // namespace

namespace {

// ISO 7401 on an exact simulated step steer at 1 kHz (Abe's car, 80 km/h, 4 m/s^2) against the
// reference case computed independently in numerics.json: every value within 1 %.
TEST(Iso7401Script, MatchesTheReferenceStepSteer) {
  const auto reference = mathchan::test::numerics_case("iso7401_step_abe_80kmh");
  MATHCHAN_REQUIRE_SHARED(reference);
  // The antenna 0.5 m behind the CoG: the script moves the sideslip forward with cog_dx.
  std::map<std::string, ParamValue, std::less<>> params{
      {"rate", 1000.0}, {"dual_antenna", 1.0}, {"antenna_x", -0.5}, {"antenna_y", 0.0}};
  for (const char* noise :
       {"gps_latency", "gps_velocity_noise", "gps_position_noise", "gps_height_noise",
        "gps_dropouts", "dual_heading_noise", "imu_yaw_bias", "imu_yaw_scale_error",
        "imu_yaw_noise", "imu_accel_bias", "imu_accel_noise", "steering_noise"}) {
    params[noise] = 0.0;
  }
  const mathchan::SimulationResult sim = mathchan::simulate("iso7401_step_steer", params);
  mathchan::Registry registry;
  mathchan::register_signal(registry);
  mathchan::ScriptOptions options;
  options.logs = {"step.vbo"};
  options.set = {{"cog_dx", "0.5"}};
  options.open_log = [&](const std::string&) { return sim.log; };
  const ScriptReport report = mathchan::run_script(
      mathchan::test::source_dir() + "/scripts/iso7401_step_steer.lua", registry, options);
  const auto& r = reference->at("result");
  const auto near = [&](const char* name, double expected) {
    EXPECT_NEAR(value_of(report, name), expected, 0.01 * std::abs(expected)) << name;
  };
  near("yaw_rate_response_time", r.at("yaw_rate_response_time_s").get<double>());
  near("yaw_rate_peak_time", r.at("yaw_rate_peak_time_s").get<double>());
  near("yaw_rate_overshoot", r.at("yaw_rate_overshoot").get<double>());
  near("yaw_rate_ss", r.at("yaw_rate_ss_deg_s").get<double>());
  near("sideslip_ss", r.at("sideslip_ss_deg").get<double>());
  near("TB", r.at("TB_s_deg").get<double>());
  EXPECT_TRUE(report.passed());
}

}  // namespace

namespace {

class Iso4138Script : public ::testing::TestWithParam<std::string> {};

// ISO 4138 on a simulated constant-radius run (default sensor noise, antenna 0.5 m behind the
// CoG) against the single-track model's closed-form gradients in the simulator's summary.
TEST_P(Iso4138Script, GradientsMatchTheSimulatorTruth) {
  const std::map<std::string, ParamValue, std::less<>> params{
      {"direction", GetParam()}, {"dual_antenna", 1.0}, {"antenna_x", -0.5}, {"antenna_y", 0.0}};
  const mathchan::SimulationResult sim = mathchan::simulate("iso4138_constant_radius", params);
  mathchan::Registry registry;
  mathchan::register_signal(registry);
  mathchan::ScriptOptions options;
  options.logs = {"circle.vbo"};
  options.set = {{"cog_dx", "0.5"}};
  options.open_log = [&](const std::string&) { return sim.log; };
  const ScriptReport report = mathchan::run_script(
      mathchan::test::source_dir() + "/scripts/iso4138_steady_state.lua", registry, options);
  for (const char* name :
       {"steering_wheel_angle_gradient", "understeer_gradient", "sideslip_gradient"}) {
    const double truth = sim.summary.at(name).value;
    EXPECT_NEAR(value_of(report, name), truth, 0.02 * std::abs(truth))
        << name << " [" << sim.summary.at(name).unit << "]";
  }
}

INSTANTIATE_TEST_SUITE_P(BothDirections, Iso4138Script, ::testing::Values("left", "right"));

}  // namespace

namespace {

class RadiusFrontCornerScript : public ::testing::TestWithParam<std::string> {};

// The app note's run (default sensor noise, gyro bias and scale error) against the simulator's
// exact radii at the antenna and at the front corner: within 0.5 %.
TEST_P(RadiusFrontCornerScript, RadiiMatchTheSimulatorTruth) {
  const std::map<std::string, ParamValue, std::less<>> params{{"direction", GetParam()},
                                                              {"second_antenna", 1.0}};
  const mathchan::SimulationResult sim = mathchan::simulate("app_note", params);
  mathchan::Registry registry;
  mathchan::register_signal(registry);
  mathchan::ScriptOptions options;
  options.logs = {"appnote.vbo"};
  // The point is the scenario's (3.79, 1.25) m from the antenna, the script's default.
  options.set = {{"validation", "Velocity_POI"}};
  options.open_log = [&](const std::string&) { return sim.log; };
  const ScriptReport report = mathchan::run_script(
      mathchan::test::source_dir() + "/scripts/radius_front_corner.lua", registry, options);
  const double r_ref = std::abs(sim.summary.at("radius_antenna").value);
  const double r_poi = std::abs(sim.summary.at("radius_poi").value);
  EXPECT_NEAR(value_of(report, "R_ref"), r_ref, 0.005 * r_ref);
  EXPECT_NEAR(value_of(report, "R_poi"), r_poi, 0.005 * r_poi);
  EXPECT_LT(std::abs(value_of(report, "error_percent")), 0.5);
  ASSERT_FALSE(report.tables.empty());
  EXPECT_EQ(report.tables[0].rows.size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, RadiusFrontCornerScript,
                         ::testing::Values("right", "left"));

}  // namespace
