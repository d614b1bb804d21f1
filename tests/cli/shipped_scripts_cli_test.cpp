// Every shipped script (scripts/*.lua) through the real CLI on simulated VBOX logs written to a
// temporary folder, against the simulator's ground truth and the reference numbers.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"
#include "support/run_cli.hpp"
#include "support/simulation.hpp"
#include "support/test_paths.hpp"

using mathchan::SimulationResult;
using mathchan::test::run_cli;
using mathchan::test::SimParams;
using ::testing::HasSubstr;

namespace {

std::string script_path(const std::string& name) {
  return mathchan::test::source_dir() + "/scripts/" + name + ".lua";
}

struct ScriptRun {
  int exit_code = -1;
  nlohmann::json json;
  std::string err;
  [[nodiscard]] double value(const std::string& name) const {
    return json.at("values").at(name).at("value").get<double>();
  }
};

// The `--json` document of `mathchan run` (docs/lua-api.md): every key, their types, and a
// verdict that agrees with the checks and the exit code (0 pass, 1 a failed check).
void expect_report_shape(const ScriptRun& run, const std::string& script,
                         const std::vector<std::string>& logs) {
  const auto& j = run.json;
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("script"), script);
  EXPECT_EQ(j.at("inputs"), nlohmann::json(logs));
  EXPECT_TRUE(j.at("parameters").is_object());
  ASSERT_TRUE(j.at("values").is_object());
  for (const auto& [name, v] : j.at("values").items()) {
    EXPECT_TRUE(v.at("value").is_number() || v.at("value").is_null()) << name;
    EXPECT_TRUE(v.at("unit").is_string()) << name;
  }
  ASSERT_TRUE(j.at("checks").is_array());
  bool all_pass = true;
  for (const auto& c : j.at("checks")) {
    for (const char* key : {"name", "clause", "unit"}) EXPECT_TRUE(c.at(key).is_string()) << key;
    EXPECT_TRUE(c.at("value").is_number());
    EXPECT_TRUE(c.at("limit").is_number());
    all_pass = all_pass && c.at("pass").get<bool>();
  }
  EXPECT_EQ(j.at("verdict"), all_pass ? "pass" : "fail");
  EXPECT_EQ(run.exit_code, all_pass ? 0 : 1) << run.err;
}

class ShippedScript : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes the simulated log as a .vbo, runs the script on it with `--json -` and checks the
  // document's shape.
  ScriptRun run(const std::string& script, const SimulationResult& sim,
                const std::vector<std::string>& set = {}) {
    const std::string log = dir_ + "/" + script + ".vbo";
    mathchan::write_log(sim.log, log);
    return run_logs(script, {log}, set);
  }

  // Runs the script on `logs` with `--json -` and checks the document's shape.
  ScriptRun run_logs(const std::string& script, const std::vector<std::string>& logs,
                     const std::vector<std::string>& set) {
    std::vector<std::string> args{"run", script_path(script)};
    args.insert(args.end(), logs.begin(), logs.end());
    for (const auto& s : set) {
      args.push_back("--set");
      args.push_back(s);
    }
    args.push_back("--json");
    args.push_back("-");
    const auto r = run_cli(args);
    ScriptRun out;
    out.exit_code = r.exit_code;
    out.err = r.err;
    if (r.exit_code != 0 && r.exit_code != 1) {
      ADD_FAILURE() << script << " failed with exit code " << r.exit_code << ": " << r.err;
      return out;
    }
    out.json = nlohmann::json::parse(r.out);
    expect_report_shape(out, script_path(script), logs);
    return out;
  }

  std::string dir_;
};

// Mean of a truth channel over [from, to] (the script's window).
double truth_mean(const SimulationResult& sim, const std::string& name, double from, double to) {
  const auto& c = *sim.truth.at(name);
  const auto& time = *c.time_base();
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (time[i] >= from && time[i] <= to && std::isfinite(c[i])) {
      sum += c[i];
      ++n;
    }
  }
  EXPECT_GT(n, 100u) << name;
  return sum / static_cast<double>(n);
}

TEST_F(ShippedScript, EveryScriptPrintsItsHeaderAndParameters) {
  std::size_t scripts = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(mathchan::test::source_dir() + "/scripts")) {
    if (entry.path().extension() != ".lua") continue;
    ++scripts;
    const auto r = run_cli({"run", entry.path().string(), "--help"});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << r.err;
    EXPECT_THAT(r.out, HasSubstr("Inputs:")) << entry.path();
    EXPECT_THAT(r.out, HasSubstr("Parameters (--set key=value):")) << entry.path();
  }
  EXPECT_EQ(scripts, 5u);
  const auto r = run_cli({"run", script_path("sideslip_one_antenna"), "--help"});
  EXPECT_THAT(r.out, HasSubstr("one-antenna GPS with a gyro"));
  EXPECT_THAT(r.out, HasSubstr("  max_error           largest allowed |beta_ref_mean - "
                               "beta_gps_mean| (number, deg; default 0.15)"));
  EXPECT_THAT(r.out, HasSubstr("  cog_dx              CoG forward of the antenna"));
}

struct R79Case {
  std::string method;
  std::string direction;
  double growth;
};

void PrintTo(const R79Case& c, std::ostream* os) {
  *os << c.method << ' ' << c.direction << " growth " << c.growth;
}

std::string r79_name(const ::testing::TestParamInfo<R79Case>& info) {
  return (info.param.method == "edge_antenna" ? "EdgeAntenna" : "TrailerImu") +
         std::string(info.param.direction == "left" ? "Left" : "Right") +
         (info.param.growth < 0.7 ? "Pass" : "Fail");
}

class EceR79 : public ShippedScript, public ::testing::WithParamInterface<R79Case> {};

// UN R79 6.3.2 on the simulated trailer (default sensor noise: gyro bias 0.1 deg/s, 0.5 % scale
// error, GPS noise): route (a) with the antenna at the rear outer corner (one antenna, circle
// fit), route (b) with a dual-antenna GPS/IMU 1.5 m ahead of the trailer's rear on its centreline.
TEST_P(EceR79, VerdictAndRadiiMatchTheSimulatorTruth) {
  const R79Case c = GetParam();
  SimParams params{{"direction", c.direction}, {"growth", c.growth}, {"seed", 11.0}};
  std::vector<std::string> set;
  if (c.method == "edge_antenna") {
    // The rear outer corner from the trailer CoG: 0.5 m + 2 m behind, half_width to the outside.
    params["antenna_x"] = -2.5;
    params["antenna_y"] = c.direction == "left" ? -1.25 : 1.25;
    params["dual_antenna"] = 0.0;
    set.push_back("method=edge_antenna");
  }
  const auto sim = mathchan::simulate("un_r79_trailer", params);
  const auto r = run("ece_r79_trailer_circle", sim, set);
  const bool passes = c.growth < 0.7;
  EXPECT_EQ(r.exit_code, passes ? 0 : 1) << r.err;
  EXPECT_EQ(r.json.at("verdict"), passes ? "pass" : "fail");
  const double r5 = sim.summary.at("R5").value;
  const double r25 = sim.summary.at("R25").value;
  EXPECT_NEAR(r.value("R5"), r5, 0.05);
  EXPECT_NEAR(r.value("R25"), r25, 0.05);
  EXPECT_NEAR(r.value("delta_R"), sim.summary.at("R25_minus_R5").value, 0.05);
  const auto& checks = r.json.at("checks");
  ASSERT_EQ(checks.size(), c.method == "edge_antenna" ? 3u : 1u);
  EXPECT_EQ(checks[0].at("name"), "delta_R");
  EXPECT_EQ(checks[0].at("clause"), "UN R79 6.3.2");
  EXPECT_EQ(checks[0].at("limit"), 0.7);
  EXPECT_EQ(checks[0].at("pass"), passes);
  std::string cross;
  if (c.method == "edge_antenna") {
    EXPECT_NEAR(r.value("R5_speed_yaw"), r5, 0.05);
    EXPECT_NEAR(r.value("R25_speed_yaw"), r25, 0.05);
    EXPECT_TRUE(checks[1].at("pass").get<bool>());
    EXPECT_TRUE(checks[2].at("pass").get<bool>());
    cross = fmt::format(", V/r {:+.4f} / {:+.4f} m", r.value("R5_speed_yaw") - r5,
                        r.value("R25_speed_yaw") - r25);
  }
  std::cout << fmt::format(
      "[ measured ] R79 {} {} growth {}: R5 {:+.4f} m, R25 {:+.4f} m, delta_R {:+.4f} m{}\n",
      c.method, c.direction, c.growth, r.value("R5") - r5, r.value("R25") - r25,
      r.value("delta_R") - sim.summary.at("R25_minus_R5").value, cross);
}

INSTANTIATE_TEST_SUITE_P(
    BothRoutesBothDirections, EceR79,
    ::testing::Values(R79Case{"trailer_imu", "left", 0.55}, R79Case{"trailer_imu", "left", 0.85},
                      R79Case{"trailer_imu", "right", 0.55}, R79Case{"trailer_imu", "right", 0.85},
                      R79Case{"edge_antenna", "left", 0.55}, R79Case{"edge_antenna", "left", 0.85},
                      R79Case{"edge_antenna", "right", 0.55},
                      R79Case{"edge_antenna", "right", 0.85}),
    r79_name);

// Splits a written .vbo into two files at data row `split`: everything before the data, then the
// rows before (first file) or from (second file) the split.
std::pair<std::string, std::string> split_vbo(const std::string& path, std::size_t split) {
  std::ifstream in(path);
  std::string line, head;
  while (std::getline(in, line)) {
    head += line + "\n";
    if (line == "[data]") break;
  }
  std::string first = head, second = head;
  for (std::size_t row = 0; std::getline(in, line); ++row)
    (row < split ? first : second) += line + "\n";
  const std::string a = path + ".low.vbo", b = path + ".high.vbo";
  std::ofstream(a) << first;
  std::ofstream(b) << second;
  return {a, b};
}

// One log per speed phase (the run cut in two at 35 s, in the middle of the speed change), given
// high speed first: the script takes each phase from the log that has it.
TEST_F(ShippedScript, EceR79TakesEachPhaseFromTheLogThatHasIt) {
  const auto sim = mathchan::simulate("un_r79_trailer", SimParams{{"direction", "right"}});
  const std::string log = dir_ + "/both.vbo";
  mathchan::write_log(sim.log, log);
  const auto [low, high] = split_vbo(log, 3500);
  const auto r = run_logs("ece_r79_trailer_circle", {high, low}, {});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.value("R5"), sim.summary.at("R5").value, 0.05);
  EXPECT_NEAR(r.value("R25"), sim.summary.at("R25").value, 0.05);
  EXPECT_NEAR(r.value("delta_R"), sim.summary.at("R25_minus_R5").value, 0.05);
}

TEST_F(ShippedScript, EceR79RefusesMoreThanTwoLogsInOneRun) {
  const std::string log = dir_ + "/trailer.vbo";
  mathchan::write_log(mathchan::simulate("un_r79_trailer", SimParams{{"rate", 10.0}}).log, log);
  const auto r = run_cli({"run", script_path("ece_r79_trailer_circle"), log, log, log});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("3 logs are one test here, which takes one log with both speed "
                               "phases or two logs (one per phase); to check each log on its "
                               "own add --each"));
}

// A log that lacks what the chosen method needs is a script error (exit code 8) that names the
// missing channel and what to give instead.
TEST_F(ShippedScript, MissingChannelsAreNamed) {
  const std::string log = dir_ + "/one_antenna.vbo";
  mathchan::write_log(
      mathchan::simulate("seed_paper", SimParams{{"optical", 0.0}, {"dual_antenna", 0.0}}).log,
      log);
  auto r = run_cli({"run", script_path("sideslip_one_antenna"), log});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("scripts/sideslip_one_antenna.lua:"));
  EXPECT_THAT(r.err, HasSubstr("has neither 'Slip_Angle' nor 'V_L' and 'V_Q' to compare with; "
                               "name the reference channels with --set slip_channel= or "
                               "v_long_channel=, v_lat_channel="));
  r = run_cli({"run", script_path("ece_r79_trailer_circle"), log});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("has no channel 'True_Head'; method trailer_imu needs a trailer "
                               "GPS/IMU with dual antenna (velocity, heading, YawRate, True_Head, "
                               "Slip_Angle)"));
  r = run_cli({"run", script_path("ece_r79_trailer_circle"), log, "--set", "method=circle"});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("method must be edge_antenna or trailer_imu, got 'circle'"));
}

class RadiusFrontCorner : public ShippedScript,
                          public ::testing::WithParamInterface<std::string> {};

// The app note's run (default sensor noise, 0.1 deg/s gyro bias, 0.5 % gyro scale error) with a
// dual-antenna logger and a second antenna at the front corner, and with a one-antenna logger
// (sideslip from the GPS): R_ref and R_poi within 0.5 % of the simulator's exact radii.
TEST_P(RadiusFrontCorner, RadiiMatchTheSimulatorTruth) {
  for (const double dual : {1.0, 0.0}) {
    const auto sim = mathchan::simulate(
        "app_note", SimParams{{"direction", GetParam()}, {"dual_antenna", dual}, {"seed", 5.0}});
    // A one-antenna logger integrates the gyro: it is given the gyro's calibrated scale error.
    std::vector<std::string> set{"validation=Velocity_POI"};
    if (dual == 0.0) set.push_back("gyro_scale_error=0.005");
    const auto r = run("radius_front_corner", sim, set);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const double r_ref = std::abs(sim.summary.at("radius_antenna").value);
    const double r_poi = std::abs(sim.summary.at("radius_poi").value);
    EXPECT_NEAR(r.value("R_ref"), r_ref, 0.005 * r_ref) << "dual_antenna " << dual;
    EXPECT_NEAR(r.value("R_poi"), r_poi, 0.005 * r_poi) << "dual_antenna " << dual;
    EXPECT_LT(std::abs(r.value("error_percent")), 0.5);
    std::cout << fmt::format(
        "[ measured ] front corner {} dual_antenna {}: R_ref {:+.3f} %, R_poi {:+.3f} %, vs "
        "Velocity_POI {:+.3f} %\n",
        GetParam(), dual, 100.0 * (r.value("R_ref") - r_ref) / r_ref,
        100.0 * (r.value("R_poi") - r_poi) / r_poi, r.value("error_percent"));
  }
}

INSTANTIATE_TEST_SUITE_P(BothDirections, RadiusFrontCorner, ::testing::Values("right", "left"));

class SideslipOneAntenna : public ShippedScript,
                           public ::testing::WithParamInterface<std::string> {};

// The seed paper's run (10 s straight, 50 km/h on a 60 m circle; default GPS and gyro noise,
// 0.1 deg/s gyro bias, 0.5 % gyro scale error given to the script as its calibration): beta_GPS and
// the reference (optical sensor via eq. 4-5, or the dual-antenna Slip_Angle), averaged over the
// steady window, within 0.15 deg of the true sideslip at the antenna and at the CoG.
TEST_P(SideslipOneAntenna, AveragesMatchTheSimulatorTruth) {
  struct Variant {
    double dual_antenna;
    std::vector<std::string> set;
    std::string truth;
  };
  // Antenna 0.3 m behind the CoG, the optical sensor at (1.6, -0.85) m from the CoG.
  const std::vector<Variant> variants{
      {0.0, {"reference=optical", "optical_dx=1.9", "optical_dy=-0.85"}, "sideslip_antenna"},
      {0.0,
       {"reference=optical", "optical_dx=1.9", "optical_dy=-0.85", "cog_dx=0.3"},
       "sideslip_cog"},
      {1.0, {}, "sideslip_antenna"},
      {1.0, {"cog_dx=0.3", "cog_dy=0"}, "sideslip_cog"},
  };
  for (auto v : variants) {
    const auto sim = mathchan::simulate(
        "seed_paper",
        SimParams{{"direction", GetParam()}, {"dual_antenna", v.dual_antenna}, {"seed", 4.0}});
    v.set.push_back("gyro_scale_error=0.005");
    const auto r = run("sideslip_one_antenna", sim, v.set);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const double from = r.value("window_from");
    const double to = r.value("window_to");
    EXPECT_GE(from, sim.summary.at("circle_start").value - 1.0);
    EXPECT_GT(to - from, 10.0);
    const double truth = truth_mean(sim, v.truth, from, to);
    const std::string label = fmt::format("{} {} {}", GetParam(), v.truth,
                                          v.dual_antenna == 1.0 ? "slip_angle" : "optical");
    EXPECT_NEAR(r.value("beta_gps_mean"), truth, 0.15) << label;
    EXPECT_NEAR(r.value("beta_ref_mean"), truth, 0.15) << label;
    EXPECT_NEAR(r.value("gyro_bias"), -0.1, 0.01) << label;  // ISO sign of the 0.1 deg/s bias
    EXPECT_LT(r.value("beta_gps_band"), 6.0) << label;
    std::cout << fmt::format(
        "[ measured ] sideslip {}: truth {:+.4f} deg, beta_gps {:+.4f} (sigma {:.4f}), beta_ref "
        "{:+.4f} (sigma {:.4f}) deg over {:.1f}-{:.1f} s\n",
        label, truth, r.value("beta_gps_mean") - truth, r.value("beta_gps_std"),
        r.value("beta_ref_mean") - truth, r.value("beta_ref_std"), from, to);
  }
}

// A 2 % gyro scale error the script is not told about makes beta_GPS drift away from the
// optical reference: the check fails and the exit code is 1.
TEST_P(SideslipOneAntenna, UncalibratedGyroFailsTheCheck) {
  const auto sim = mathchan::simulate(
      "seed_paper", SimParams{{"direction", GetParam()}, {"imu_yaw_scale_error", 0.02}});
  const auto r =
      run("sideslip_one_antenna", sim, {"optical_dx=1.9", "optical_dy=-0.85", "cog_dx=0.3"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.json.at("verdict"), "fail");
  const auto& check = r.json.at("checks").at(0);
  EXPECT_EQ(check.at("name"), "|beta_ref - beta_GPS|");
  EXPECT_EQ(check.at("limit"), 0.15);
  EXPECT_EQ(check.at("unit"), "deg");
  EXPECT_FALSE(check.at("pass").get<bool>());
  EXPECT_GT(std::abs(r.value("difference")), 0.5);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, SideslipOneAntenna, ::testing::Values("left", "right"));

// ISO 7401 on an exact simulated step steer at 1 kHz (Abe's car, 80 km/h, 4 m/s^2) against the
// reference case computed independently in numerics.json: every value within 1 %.
TEST_F(ShippedScript, Iso7401MatchesTheReferenceStepSteer) {
  const auto reference = mathchan::test::numerics_case("iso7401_step_abe_80kmh");
  MATHCHAN_REQUIRE_SHARED(reference);
  // The antenna 0.5 m behind the CoG: the script moves the sideslip forward with cog_dx.
  const auto sim =
      mathchan::simulate("iso7401_step_steer", mathchan::test::exact({{"rate", 1000.0},
                                                                      {"dual_antenna", 1.0},
                                                                      {"antenna_x", -0.5},
                                                                      {"antenna_y", 0.0},
                                                                      {"gps_dropouts", 0.0}}));
  const auto r = run("iso7401_step_steer", sim, {"cog_dx=0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto& expected = reference->at("result");
  const auto near = [&](const char* name, const char* key) {
    const double e = expected.at(key).get<double>();
    EXPECT_NEAR(r.value(name), e, 0.01 * std::abs(e)) << name;
    std::cout << fmt::format("[ measured ] ISO 7401 {}: {:.6g} vs {:.6g} ({:+.3f} %)\n", name,
                             r.value(name), e, 100.0 * (r.value(name) - e) / std::abs(e));
  };
  near("yaw_rate_response_time", "yaw_rate_response_time_s");
  near("yaw_rate_peak_time", "yaw_rate_peak_time_s");
  near("yaw_rate_overshoot", "yaw_rate_overshoot");
  near("yaw_rate_ss", "yaw_rate_ss_deg_s");
  near("sideslip_ss", "sideslip_ss_deg");
  near("TB", "TB_s_deg");
}

// On a right step with the default sensor noise (0.1 deg/s gyro bias, 0.5 % scale error: both
// make a clockwise rate larger) the steady yaw rate is 1.5 % too large; with the gyro's
// calibration it is within 0.3 % of the simulator's truth.
TEST_F(ShippedScript, Iso7401RemovesTheGyroCalibration) {
  const auto sim =
      mathchan::simulate("iso7401_step_steer", SimParams{{"direction", "right"}, {"seed", 2.0}});
  const double truth = sim.summary.at("yaw_rate_ss").value;
  ASSERT_LT(truth, 0.0);
  const auto raw = run("iso7401_step_steer", sim);
  EXPECT_LT(raw.value("yaw_rate_ss"), 1.01 * truth);
  const auto r = run("iso7401_step_steer", sim, {"gyro_bias=0.1", "gyro_scale_error=0.005"});
  EXPECT_NEAR(r.value("yaw_rate_ss"), truth, 0.003 * std::abs(truth));
  std::cout << fmt::format(
      "[ measured ] ISO 7401 noisy log: yaw_rate_ss {:+.3f} % raw, {:+.3f} % calibrated\n",
      100.0 * (raw.value("yaw_rate_ss") - truth) / truth,
      100.0 * (r.value("yaw_rate_ss") - truth) / truth);
}

// With limits set, a response slower than the limit fails the check (exit code 1).
TEST_F(ShippedScript, Iso7401LimitFailsTheCheck) {
  const auto sim = mathchan::simulate("iso7401_step_steer", SimParams{});
  const auto r = run("iso7401_step_steer", sim, {"max_response_time=0.1", "max_overshoot=0.2"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto& checks = r.json.at("checks");
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].at("name"), "yaw_rate_response_time");
  EXPECT_FALSE(checks[0].at("pass").get<bool>());
  EXPECT_EQ(checks[1].at("name"), "yaw_rate_overshoot");
  EXPECT_TRUE(checks[1].at("pass").get<bool>());
}

// An ISO 4138 run in direction GetParam() (default sensor noise: 0.1 deg/s gyro bias, 0.5 %
// scale error; antenna 0.5 m behind the CoG) and the script's gradients against the
// single-track model's closed forms in the simulator's summary: within 2 %, the steering
// gradients within 0.5 % when the script is given the gyro's calibration. The sideslip gradient
// is limited by the GPS heading noise, about 1 % (one sigma) over the run's points.
class Iso4138Run : public ShippedScript, public ::testing::WithParamInterface<std::string> {
 protected:
  SimulationResult simulate_run(const std::string& scenario) {
    return mathchan::simulate(scenario, SimParams{{"direction", GetParam()},
                                                  {"dual_antenna", 1.0},
                                                  {"antenna_x", -0.5},
                                                  {"antenna_y", 0.0}});
  }

  void expect_gradients(const SimulationResult& sim, const std::vector<std::string>& settings,
                        const std::string& label) {
    for (const bool calibrated : {false, true}) {
      std::vector<std::string> set = settings;
      set.push_back("cog_dx=0.5");
      if (calibrated) {
        set.push_back("gyro_bias=0.1");
        set.push_back("gyro_scale_error=0.005");
      }
      const auto r = run("iso4138_steady_state", sim, set);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      for (const char* name :
           {"steering_wheel_angle_gradient", "understeer_gradient", "sideslip_gradient"}) {
        const double truth = sim.summary.at(name).value;
        const bool steering = std::string(name) != "sideslip_gradient";
        const double tolerance = calibrated && steering ? 0.005 : 0.02;
        EXPECT_NEAR(r.value(name), truth, tolerance * std::abs(truth))
            << name << " [" << sim.summary.at(name).unit << "] calibrated " << calibrated;
        std::cout << fmt::format("[ measured ] ISO 4138 {}{} {}{}: {:.5g} vs {:.5g} ({:+.2f} %)\n",
                                 label, GetParam(), name, calibrated ? " (calibrated gyro)" : "",
                                 r.value(name), truth,
                                 100.0 * (r.value(name) - truth) / std::abs(truth));
      }
    }
  }
};

class Iso4138 : public Iso4138Run {};

// A constant-radius run (speed raised slowly).
TEST_P(Iso4138, GradientsMatchTheSimulatorTruth) {
  expect_gradients(simulate_run("iso4138_constant_radius"), {}, "");
}

INSTANTIATE_TEST_SUITE_P(BothDirections, Iso4138, ::testing::Values("left", "right"));

class Iso4138ConstantSpeed : public Iso4138Run {};

// method=constant_speed on a constant-speed run at 100 km/h (curvature raised slowly). The
// uncalibrated gyro's 0.5 % scale error moves the understeer gradient by 0.5 % of (L/V^2 + K),
// 1.1 % of K: within 2 %. With the calibration the yaw rate still leads V kappa by the sideslip
// rate of the rise, about 0.1 %. The constant-radius evaluation of the same run misses the
// Ackermann term L/V^2 of the understeer gradient.
TEST_P(Iso4138ConstantSpeed, GradientsMatchTheSimulatorTruth) {
  const auto sim = simulate_run("iso4138_constant_speed");
  expect_gradients(sim, {"method=constant_speed"}, "constant speed ");
  const auto radius =
      run("iso4138_steady_state", sim, {"cog_dx=0.5", "gyro_bias=0.1", "gyro_scale_error=0.005"});
  const double with_ackermann =
      sim.summary.at("understeer_gradient").value + sim.summary.at("ackermann_gradient").value;
  EXPECT_NEAR(radius.value("understeer_gradient"), with_ackermann, 0.005 * with_ackermann);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, Iso4138ConstantSpeed, ::testing::Values("left", "right"));

}  // namespace
