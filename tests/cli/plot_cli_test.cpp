#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/image_check.hpp"
#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::inspect_png;
using mathchan::test::inspect_svg;
using mathchan::test::run_cli;
using ::testing::HasSubstr;

namespace {

std::string real_log() {
  return *mathchan::test::shared_dir() + "/data/vbo/tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo";
}

}  // namespace

TEST(PlotCli, TimePlotOfARealLogIsANonBlankPng) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  const std::string out = mathchan::test::make_temp_dir() + "/speed.png";
  const auto r =
      run_cli({"plot", real_log(), "velocity", "heading", "--from", "20", "--to", "80", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto facts = inspect_png(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_EQ(facts.width, 1280);
  EXPECT_EQ(facts.height, 800);
  EXPECT_GT(facts.ink, 0.02);
}

TEST(PlotCli, TrackMapOfARealLogIsAnSvg) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  const std::string out = mathchan::test::make_temp_dir() + "/track.svg";
  const auto r = run_cli({"plot", real_log(), "--track", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto facts = inspect_svg(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(facts.ink, 20.0);
}

TEST(PlotCli, XyPlotOfASimulatedLog) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 1.0);
  const auto r = run_cli({"plot", log, "YawRate", "--x", "Y_Accel", "-o", dir + "/xy.png"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto facts = inspect_png(dir + "/xy.png");
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(facts.ink, 0.01);
}

TEST(PlotCli, UnknownImageFormatIsAUsageError) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 1.0);
  const auto r = run_cli({"plot", log, "velocity", "-o", dir + "/plot.jpg"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("name the output *.png or *.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/plot.jpg"));
}

TEST(PlotCli, UnknownChannelNamesTheNearest) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 1.0);
  const auto r = run_cli({"plot", log, "velocty", "-o", dir + "/plot.png"});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err, HasSubstr("velocity"));
}
