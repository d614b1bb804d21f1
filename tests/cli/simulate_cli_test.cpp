#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"
#include "support/run_cli.hpp"
#include "support/simulation.hpp"
#include "support/test_paths.hpp"

using mathchan::test::make_temp_dir;
using mathchan::test::run_cli;
using mathchan::test::values;
using ::testing::HasSubstr;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

TEST(CliSimulate, ListShowsEveryScenarioAndItsParameters) {
  const auto r = run_cli({"simulate", "--list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& s : mathchan::simulator_scenarios()) {
    EXPECT_THAT(r.out, HasSubstr(s.name + "  " + s.summary));
  }
  EXPECT_THAT(r.out, HasSubstr("growth"));
  EXPECT_THAT(r.out, HasSubstr("0.55 m"));
  EXPECT_THAT(r.out, HasSubstr("gps_velocity_noise"));
}

TEST(CliSimulate, ListOfOneScenarioAsJson) {
  const auto r = run_cli({"simulate", "--list", "un_r79_trailer", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto list = nlohmann::json::parse(r.out);
  ASSERT_EQ(list.size(), 1U);
  EXPECT_EQ(list[0].at("name"), "un_r79_trailer");
  bool found = false;
  for (const auto& p : list[0].at("parameters")) {
    if (p.at("name") == "growth") {
      found = true;
      EXPECT_EQ(p.at("default").get<double>(), 0.55);
      EXPECT_EQ(p.at("unit"), "m");
    }
  }
  EXPECT_TRUE(found);
}

TEST(CliSimulate, WritesALogTheReaderLoadsAndTheTruth) {
  const std::string dir = make_temp_dir();
  const std::string log = dir + "/run.vbo";
  const std::string truth = dir + "/truth.csv";
  const auto r =
      run_cli({"simulate", "steady_circle", "--set", "radius=30", "--set", "direction=right",
               "--set", "rate=20", "-o", log, "--truth", truth, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(r.out);
  EXPECT_EQ(result.at("samples").get<std::size_t>(), 601U);
  EXPECT_NEAR(result.at("rate_hz").get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(result.at("summary").at("radius_cog").at("value").get<double>(), -30.0, 1e-9);

  const auto read = mathchan::read_log(log);
  EXPECT_EQ(read.metadata().producer, "vbox");
  EXPECT_EQ(read.at("velocity")->size(), 601U);
  EXPECT_NEAR(read.at("velocity")->time_base()->median_rate_hz(), 20.0, 1e-6);
  EXPECT_EQ(read.at("YawRate")->convention(), mathchan::SignConvention::kClockwisePositive);
  EXPECT_EQ(read.at("heading")->convention(), mathchan::SignConvention::kCompass);
  EXPECT_EQ(read.at("lat")->unit(), "arcmin");
  // Right turn: the VBOX yaw rate is positive once on the circle.
  EXPECT_GT(read.at("YawRate")->values()[500], 0.0);

  const auto sim = mathchan::simulate("steady_circle",
                                      {{"radius", 30.0}, {"direction", "right"}, {"rate", 20.0}});
  EXPECT_EQ(values(read, "velocity"), values(sim.log, "velocity"));
  const auto truth_read = mathchan::read_log(truth);
  EXPECT_EQ(truth_read.at("radius_cog")->size(), 601U);
  EXPECT_NEAR(truth_read.at("radius_cog")->values()[500], -30.0, 1e-9);
  EXPECT_TRUE(std::isnan(truth_read.at("radius_cog")->values()[0]));
}

TEST(CliSimulate, PrintsTheSummary) {
  const std::string dir = make_temp_dir();
  const auto r = run_cli({"simulate", "un_r79_trailer", "--set", "growth=0.85", "--set", "rate=10",
                          "-o", dir + "/trailer.vbo"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("R25_minus_R5"));
  EXPECT_THAT(r.out, HasSubstr("0.85 m"));
  EXPECT_THAT(r.err, HasSubstr("trailer.vbo"));
}

TEST(CliSimulate, UnknownScenarioOrParameterNamesTheNearest) {
  const std::string dir = make_temp_dir();
  auto r = run_cli({"simulate", "iso7401", "-o", dir + "/a.vbo"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown scenario 'iso7401'"));
  r = run_cli({"simulate", "steady_circle", "--set", "sped=30", "-o", dir + "/a.vbo"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("has no parameter 'sped'"));
  EXPECT_THAT(r.err, HasSubstr("'speed'"));
  r = run_cli({"simulate", "steady_circle", "--set", "speed", "-o", dir + "/a.vbo"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--set 'speed' is not of the form name=value"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.vbo"));
}

TEST(CliSimulate, NeedsAnOutput) {
  const auto r = run_cli({"simulate", "steady_circle"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("add -o LOG.vbo"));
}

TEST(CliSimulate, SameSeedGivesTheSameFile) {
  const std::string dir = make_temp_dir();
  for (const char* name : {"/a.vbo", "/b.vbo"}) {
    const auto r = run_cli(
        {"simulate", "seed_paper", "--set", "seed=42", "--set", "rate=10", "-o", dir + name});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // The first line carries the creation time; the rest must be identical.
  auto body = [](const std::string& text) { return text.substr(text.find('\n')); };
  EXPECT_EQ(body(slurp(dir + "/a.vbo")), body(slurp(dir + "/b.vbo")));
}
