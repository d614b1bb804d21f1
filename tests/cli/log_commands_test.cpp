#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/log_io.hpp"
#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;

namespace {

std::string fixture(const std::string& name) {
  return mathchan::test::source_dir() + "/tests/fixtures/logs/" + name;
}

}  // namespace

TEST(CliInfo, DescribesEveryRealLogAsJson) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const std::string data = *shared + "/data/";
  const auto r = run_cli(
      {"info", "--json", data + "vbo/tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo",
       data + "vbo/doves_racebox-lignano.vbo", data + "csv/doves_aim_racestudio3_kart.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto all = nlohmann::json::parse(r.out);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].at("producer"), "vbox");
  EXPECT_EQ(all[0].at("samples"), 5674);
  EXPECT_EQ(all[0].at("time_defects").at("duplicate_rows"), 1);
  EXPECT_EQ(all[0].at("time_defects").at("events").at(0).at("line"), 90);
  EXPECT_NEAR(all[0].at("rate_hz").get<double>(), 25.0, 1e-6);
  EXPECT_NEAR(all[0].at("utc_start_s").get<double>(), 19 * 3600 + 13.04, 1e-6);
  EXPECT_EQ(all[0].at("gps").at("sats_min"), 9);
  EXPECT_EQ(all[0].at("gps").at("sats_max"), 13);
  EXPECT_EQ(all[1].at("producer"), "racebox");
  bool found = false;
  for (const auto& c : all[1].at("channels")) {
    if (c.at("name") == "LatAcc") {
      found = true;
      EXPECT_EQ(c.at("convention"), "right-positive");
      EXPECT_EQ(c.at("unit"), "g");
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(all[2].at("producer"), "aim");
  EXPECT_EQ(all[2].at("samples"), 503);
}

TEST(CliInfo, TextReportShowsDefectsAndWarnings) {
  const auto r = run_cli({"info", fixture("time_defects.vbo"), fixture("units_mismatch.vbo")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("7 samples at 10 Hz, 2.100 s, UTC start 10:00:00.000"));
  EXPECT_THAT(r.out, HasSubstr("time: 1 duplicate rows, 1 repeated times, 1 backward jumps, 1 "
                               "gaps (> 0.25 s), 4 rows dropped"));
  EXPECT_THAT(r.out, HasSubstr("line 20: backward jump from 0.300 s to 0.150 s (2 rows), dropped"));
  EXPECT_THAT(r.out, HasSubstr("warning: " + fixture("units_mismatch.vbo") +
                               ":11: [channel units] has 3 lines for 2 non-standard channels"));
}

TEST(CliInfo, BadFileIsAnInputErrorWithItsPlace) {
  const auto r = run_cli({"info", fixture("ragged.vbo")});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "mathchan: error: " + fixture("ragged.vbo") +
                       ":15:47: row has more than 5 fields; expected 5 fields per row as in the "
                       "column names\n");
}

TEST(CliConvert, VboToCsvAndBack) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const std::string input = *shared + "/data/vbo/lumbrer_VB3i_IMU_CAN_Example_File.VBO";
  const std::string dir = mathchan::test::make_temp_dir();
  auto r = run_cli({"convert", input, dir + "/out.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err,
              HasSubstr("mathchan: wrote '" + dir + "/out.csv' (log, 55 channels, 1833 samples)"));
  r = run_cli({"convert", input, dir + "/out.vbo"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto original = mathchan::read_log(input);
  const auto csv = mathchan::read_log(dir + "/out.csv");
  const auto vbo = mathchan::read_log(dir + "/out.vbo");
  EXPECT_EQ(vbo.names(), original.names());
  for (const char* name : {"YawRate", "lat", "SteeringWh_2"}) {
    const auto a = original.at(name)->values();
    const auto b = csv.at(name)->values();
    const auto c = vbo.at(name)->values();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i], b[i]) << name << " row " << i;
      ASSERT_EQ(a[i], c[i]) << name << " row " << i;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(CliConvert, RefusesToOverwriteItsInputAndUnknownFormats) {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::copy_file(fixture("midnight.vbo"), dir + "/in.vbo");
  auto r = run_cli({"convert", dir + "/in.vbo", dir + "/in.vbo"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_THAT(r.err, HasSubstr("refusing to write '" + dir + "/in.vbo': it is one of the inputs"));
  r = run_cli({"convert", dir + "/in.vbo", dir + "/out.xlsx"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_THAT(r.err, HasSubstr("unknown format '.xlsx'; name the output .vbo or .csv"));
  std::filesystem::remove_all(dir);
}

namespace {

nlohmann::json channel_json(const nlohmann::json& log, const std::string& name) {
  for (const auto& c : log.at("channels")) {
    if (c.at("name") == name) return c;
  }
  ADD_FAILURE() << "no channel " << name;
  return {};
}

}  // namespace

TEST(CliReadOptions, ConventionAndUnitOverridesReachTheReader) {
  const auto r = run_cli({"info", "--json", fixture("vbox_quirks.vbo"), "--convention",
                          "Temp=iso8855", "--unit", "Temp=K", "--convention", "YawRate=none"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = nlohmann::json::parse(r.out).at(0);
  EXPECT_EQ(channel_json(log, "Temp").at("convention"), "iso8855");
  EXPECT_EQ(channel_json(log, "Temp").at("unit"), "K");
  EXPECT_EQ(channel_json(log, "YawRate").at("convention"), "none");
  const auto plain = run_cli({"info", "--json", fixture("vbox_quirks.vbo")});
  EXPECT_EQ(channel_json(nlohmann::json::parse(plain.out).at(0), "YawRate").at("convention"),
            "clockwise");
}

TEST(CliReadOptions, ProducerBeforeTheCommandAndInAScriptBatch) {
  const auto r = run_cli({"--producer", "racebox", "info", "--json", fixture("vbox_quirks.vbo")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = nlohmann::json::parse(r.out).at(0);
  EXPECT_EQ(log.at("producer"), "racebox");
  EXPECT_EQ(channel_json(log, "YawRate").at("convention"), "none");  // no RaceBox rule for it
  // The logs a script opens are read the same way.
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string script = dir + "/convention.lua";
  {
    std::ofstream out(script);
    out << "local log = mathchan.open(1)\n"
           "mathchan.value('clockwise', log:channel('YawRate').convention == 'clockwise' and 1 "
           "or 0)\n";
  }
  const auto run = run_cli(
      {"run", script, fixture("vbox_quirks.vbo"), "--json", "-", "--convention", "YawRate=none"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out).at("values").at("clockwise").at("value"), 0.0);
  const auto plain = run_cli({"run", script, fixture("vbox_quirks.vbo"), "--json", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out).at("values").at("clockwise").at("value"), 1.0);
  std::filesystem::remove_all(dir);
}

TEST(CliReadOptions, MalformedOrUnknownOverridesAreUsageErrors) {
  auto r = run_cli({"info", fixture("vbox_quirks.vbo"), "--convention", "Temp"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("mathchan: error: --convention 'Temp' is not CHANNEL=VALUE; write "
                               "e.g. --convention Steering_Angle=iso8855"));
  r = run_cli({"info", fixture("vbox_quirks.vbo"), "--convention", "Temp=left"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--convention 'Temp=left': unknown sign convention 'left'; use "
                               "one of: none, iso8855, compass, clockwise, right-positive"));
  r = run_cli({"info", fixture("vbox_quirks.vbo"), "--producer", "garmin"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown producer 'garmin'; use one of: vbox, racebox"));
}

TEST(CliReadOptions, AnOverrideMatchingNoColumnIsAWarningWithTheNearestNames) {
  const auto r = run_cli({"measure", fixture("vbox_quirks.vbo"), "--channels", "velocity",
                          "--convention", "YawRat=clockwise"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("vbox_quirks.vbo: the sign convention given for channel 'YawRat' "
                               "matches no column (did you mean 'YawRate'?)"));
}
