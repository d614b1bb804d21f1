#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/report.hpp"
#include "support/browser_check.hpp"
#include "support/image_check.hpp"
#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;

TEST(ReportCli, SimulatedLogWithAScriptPassesTheBrowserTest) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 3.0);
  const auto script = mathchan::test::write_speed_script(dir + "/speed.lua");
  const std::string out = dir + "/report.html";
  const auto r = run_cli({"report", log, "--script", script, "--from", "5", "--to", "15",
                          "--channels", "velocity,YawRate,Y_Accel", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("PASS"));

  const auto seen = mathchan::test::check_report_in_browser(out, dir + "/shot.png", 6.0, 8.0);
  EXPECT_EQ(seen.at("consoleErrors").size(), 0u) << seen.at("consoleErrors").dump();
  EXPECT_EQ(seen.at("pageErrors").size(), 0u) << seen.at("pageErrors").dump();
  EXPECT_EQ(seen.at("requests").size(), 0u);
  EXPECT_EQ(seen.at("logs").at(0).at("plots"), 3);  // km/h, deg/s, g
  for (const auto& inked : seen.at("inkedPixels")) EXPECT_GT(inked.get<int>(), 500);
  EXPECT_EQ(seen.at("verdicts"), nlohmann::json::array({"PASS"}));
  EXPECT_EQ(seen.at("checkResults"), nlohmann::json::array({"PASS"}));
  // Provenance: the log's and the script's SHA-256.
  EXPECT_THAT(seen.at("hashes"), ::testing::Contains(mathchan::sha256_of_file(log)));
  EXPECT_THAT(seen.at("hashes"), ::testing::Contains(mathchan::sha256_of_file(script)));
  const auto window = seen.at("logs").at(0).at("window");
  EXPECT_DOUBLE_EQ(window.at(0).get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(window.at(1).get<double>(), 15.0);
  EXPECT_EQ(seen.at("selected").at("source"), "this page");
  const auto shot = mathchan::test::inspect_png(dir + "/shot.png");
  ASSERT_TRUE(shot.valid);
  EXPECT_GT(shot.ink, 0.02);
}

TEST(ReportCli, FailingCheckGivesExitCodeOneAndAFailVerdict) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/fast.vbo", 50.0, 4.0);
  const auto script = mathchan::test::write_speed_script(dir + "/speed.lua");
  const auto r = run_cli({"report", log, "--script", script, "-o", dir + "/report.html"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("FAIL"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.html"));
}

TEST(ReportCli, RealLogReportLoadsInTheBrowser) {
  MATHCHAN_REQUIRE_SHARED(mathchan::test::shared_dir());
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string log = *mathchan::test::shared_dir() + "/data/vbo/doves_racebox-lignano.vbo";
  const auto r = run_cli({"report", log, "-o", dir + "/report.html"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto seen = mathchan::test::check_report_in_browser(dir + "/report.html", dir + "/s.png");
  EXPECT_EQ(seen.at("consoleErrors").size(), 0u) << seen.at("consoleErrors").dump();
  EXPECT_EQ(seen.at("pageErrors").size(), 0u) << seen.at("pageErrors").dump();
  EXPECT_GE(seen.at("canvases").get<int>(), 2);
  EXPECT_THAT(seen.at("text").get<std::string>(), HasSubstr("racebox"));
  EXPECT_EQ(seen.at("hashes").at(0), mathchan::sha256_of_file(log));
}

TEST(ReportCli, RefusesToOverwriteTheLog) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto log = mathchan::test::write_steady_circle_log(dir + "/circle.vbo", 30.0, 1.0);
  const auto r = run_cli({"report", log, "-o", log});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_THAT(r.err, HasSubstr("it is one of the inputs"));
}
