#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/image_check.hpp"
#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::inspect_png;
using mathchan::test::inspect_svg;
using mathchan::test::run_cli;
using mathchan::test::svg_texts;
using ::testing::Contains;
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

namespace {

// Two simulated circles, opposite directions (opposite signs of yaw rate and lateral
// acceleration), in a folder "logs".
std::string two_logs() {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::create_directory(dir + "/logs");
  for (const auto& [name, direction] : {std::pair{"left", "left"}, std::pair{"right", "right"}}) {
    const auto r =
        run_cli({"-q", "simulate", "steady_circle", "--set", std::string("direction=") + direction,
                 "--set", "duration=15", "-o", dir + "/logs/" + name + ".vbo"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return dir;
}

}  // namespace

TEST(PlotCli, SeveralLogsOverlayTheSameChannelsWithTheFileInTheLegend) {
  const std::string dir = two_logs();
  const std::string out = dir + "/overlay.svg";
  const auto r = run_cli(
      {"plot", dir + "/logs/left.vbo", dir + "/logs/right.vbo", "velocity", "YawRate", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto facts = inspect_svg(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(facts.ink, 20.0);
  // One panel per channel here, its axis naming the channel; the legend names the files.
  const auto texts = svg_texts(out);
  EXPECT_EQ(std::count(texts.begin(), texts.end(), "velocity [km/h]"), 1);
  EXPECT_EQ(std::count(texts.begin(), texts.end(), "YawRate [deg/s]"), 1);
  EXPECT_EQ(std::count(texts.begin(), texts.end(), "left.vbo"), 2);
  EXPECT_EQ(std::count(texts.begin(), texts.end(), "right.vbo"), 2);
  // Each log keeps its colour in both panels, and the two logs differ.
  std::map<std::string, std::set<std::string>> fills;
  for (const auto& element : mathchan::test::svg_text_elements(out)) {
    fills[element.text].insert(element.fill);
  }
  EXPECT_EQ(fills["left.vbo"].size(), 1U);
  EXPECT_EQ(fills["right.vbo"].size(), 1U);
  EXPECT_NE(fills["left.vbo"], fills["right.vbo"]);
}

TEST(PlotCli, ChannelsSharingAUnitAreNamedWithTheFileInTheLegend) {
  const std::string dir = two_logs();
  const std::string out = dir + "/accel.svg";
  const auto r = run_cli({"plot", dir + "/logs", "X_Accel", "Y_Accel", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto texts = svg_texts(out);
  for (const char* entry : {"left.vbo: X_Accel [g]", "left.vbo: Y_Accel [g]",
                            "right.vbo: X_Accel [g]", "right.vbo: Y_Accel [g]"}) {
    EXPECT_THAT(texts, Contains(entry));
  }
  EXPECT_EQ(std::count(texts.begin(), texts.end(), "g"), 1);  // one panel, its axis the unit
}

TEST(PlotCli, SeveralLogsFromAFolderAsXyPlotAndTrackMap) {
  const std::string dir = two_logs();
  const auto xy =
      run_cli({"plot", dir + "/logs", "YawRate", "--x", "Y_Accel", "-o", dir + "/xy.svg"});
  ASSERT_EQ(xy.exit_code, 0) << xy.err;
  EXPECT_TRUE(inspect_svg(dir + "/xy.svg").valid);
  const auto xy_texts = svg_texts(dir + "/xy.svg");
  EXPECT_THAT(xy_texts, Contains("left.vbo"));
  EXPECT_THAT(xy_texts, Contains("right.vbo"));
  EXPECT_THAT(xy_texts, Contains("YawRate [deg/s]"));
  EXPECT_THAT(xy_texts, Contains("Y_Accel [g]"));

  const auto track = run_cli({"plot", dir + "/logs/*.vbo", "--track", "-o", dir + "/track.png"});
  ASSERT_EQ(track.exit_code, 0) << track.err;
  const auto facts = inspect_png(dir + "/track.png");
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(facts.ink, 0.01);
  const auto svg = run_cli({"plot", dir + "/logs", "--track", "-o", dir + "/track.svg"});
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_THAT(svg_texts(dir + "/track.svg"), Contains("left.vbo"));
  EXPECT_THAT(svg_texts(dir + "/track.svg"), Contains("right.vbo"));
}

TEST(PlotCli, AMissingLogAmongTheArgumentsIsNamed) {
  const std::string dir = two_logs();
  const auto r = run_cli(
      {"plot", dir + "/logs/left.vbo", dir + "/logs/gone.vbo", "velocity", "-o", dir + "/p.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("log '" + dir + "/logs/gone.vbo' does not exist"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/p.png"));
}
