#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/log_io.hpp"
#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;

namespace {

struct Expected {
  double start = NAN, end = NAN, max = -INFINITY, min = INFINITY, average = 0.0, sigma = 0.0;
  std::size_t count = 0;
  double duration = 0.0;
};

// Statistics straight from the samples the reader returns, with an optional mask.
Expected direct(const mathchan::Channel& c, double from, double to,
                const mathchan::Channel* mask = nullptr) {
  Expected e;
  const auto& t = *c.time_base();
  std::vector<double> v;
  double t0 = 0.0;
  double t1 = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (t[i] < from || t[i] > to || !std::isfinite(c[i])) continue;
    if (mask != nullptr && !((*mask)[i] > 50.0)) continue;
    if (v.empty()) t0 = t[i];
    t1 = t[i];
    v.push_back(c[i]);
  }
  e.count = v.size();
  if (v.empty()) return e;
  e.start = v.front();
  e.end = v.back();
  for (double x : v) {
    e.max = std::max(e.max, x);
    e.min = std::min(e.min, x);
    e.average += x;
  }
  e.average /= static_cast<double>(v.size());
  for (double x : v) e.sigma += (x - e.average) * (x - e.average);
  e.sigma = std::sqrt(e.sigma / static_cast<double>(v.size()));
  e.duration = t1 - t0;
  return e;
}

void expect_row(const nlohmann::json& row, const Expected& e) {
  EXPECT_EQ(row.at("count").get<std::size_t>(), e.count) << row.dump();
  EXPECT_NEAR(row.at("start").get<double>(), e.start, 1e-9);
  EXPECT_NEAR(row.at("end").get<double>(), e.end, 1e-9);
  EXPECT_NEAR(row.at("difference").get<double>(), e.end - e.start, 1e-9);
  EXPECT_NEAR(row.at("max").get<double>(), e.max, 1e-9);
  EXPECT_NEAR(row.at("min").get<double>(), e.min, 1e-9);
  EXPECT_NEAR(row.at("average").get<double>(), e.average, 1e-9);
  EXPECT_NEAR(row.at("sigma").get<double>(), e.sigma, 1e-7);
  EXPECT_NEAR(row.at("duration").get<double>(), e.duration, 1e-9);
}

std::string real_log() {
  return *mathchan::test::shared_dir() + "/data/vbo/tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo";
}

}  // namespace

TEST(MeasureCli, RealLogWindowMatchesTheRawSamples) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  const auto r = run_cli({"measure", real_log(), "--from", "10", "--to", "40.5", "--channels",
                          "velocity,height", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto dataset = mathchan::read_log(real_log());
  const auto& rows = j.at("logs").at(0).at("channels");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("channel"), "velocity");
  EXPECT_EQ(rows[0].at("unit"), "km/h");
  expect_row(rows[0], direct(*dataset.at("velocity"), 10.0, 40.5));
  expect_row(rows[1], direct(*dataset.at("height"), 10.0, 40.5));
}

TEST(MeasureCli, WhereConditionUsesOnlyTheMatchingSamples) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  const auto r = run_cli(
      {"measure", real_log(), "--where", "velocity > 50", "--channels", "velocity", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto dataset = mathchan::read_log(real_log());
  const auto& speed = *dataset.at("velocity");
  expect_row(j.at("logs").at(0).at("channels").at(0), direct(speed, -1e9, 1e9, &speed));
  EXPECT_EQ(j.at("logs").at(0).at("window").at("kind"), "where");
}

TEST(MeasureCli, TextTableIsAlignedWithUnits) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 2.0);
  const auto r = run_cli({"measure", log, "--channels", "velocity,YawRate", "--from", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("window 5 s to"));
  EXPECT_THAT(r.out, HasSubstr("km/h"));
  EXPECT_THAT(r.out, HasSubstr("deg/s"));
  // Every table line is as long as the header (right-aligned numbers).
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(r.out);
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[2].size(), lines[1].size());
  EXPECT_EQ(lines[3].size(), lines[1].size());
}

TEST(MeasureCli, CsvHasOneHeaderAndOneRowPerChannel) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 2.0);
  const auto r = run_cli({"measure", log, "--channels", "velocity,YawRate", "--csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out,
              ::testing::StartsWith(
                  "channel,unit,start,end,difference,max,min,average,sigma,count,duration_s\n"
                  "velocity,km/h,"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
}

TEST(MeasureCli, SimulatedSteadyCircleAverageSpeedIsTheSetSpeed) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 2.0);
  const auto r = run_cli({"measure", log, "--from", "10", "--channels", "velocity", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto row = nlohmann::json::parse(r.out).at("logs").at(0).at("channels").at(0);
  // The antenna's speed noise averages out; the antenna is near the CoG.
  EXPECT_NEAR(row.at("average").get<double>(), 30.0, 0.3);
}

TEST(MeasureCli, UnknownChannelNamesTheNearest) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 2.0);
  const auto r = run_cli({"measure", log, "--channels", "velocty"});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err, HasSubstr("'velocity'"));
}

TEST(MeasureCli, EmptyWindowIsAUsageError) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 2.0);
  const auto r = run_cli({"measure", log, "--from", "9", "--to", "3"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--from 9 is not before --to 3"));
}

TEST(MeasureCli, WhatTheReaderRepairedIsAWarningOnStderrUnlessQuiet) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  // The VB3i file names 'SteeringWh' twice; the reader renames the second one.
  const std::string log =
      *mathchan::test::shared_dir() + "/data/vbo/lumbrer_VB3i_IMU_CAN_Example_File.VBO";
  const auto r = run_cli({"measure", log, "--channels", "SteeringWh_2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("mathchan: warning: " + log));
  EXPECT_THAT(r.err, HasSubstr("repeats the name of column 44; it is called 'SteeringWh_2'"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("warning")));
  const auto quiet = run_cli({"-q", "measure", log, "--channels", "SteeringWh_2"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}
