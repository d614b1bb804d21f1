#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using mathchan::test::run_cli_on_terminal;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

// Eight simulated logs, speeds 26..47 km/h: the speed script (limit 40 km/h) passes the first
// five and fails the last three.
std::string make_folder(std::vector<std::string>& logs) {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::create_directory(dir + "/logs");
  for (int i = 0; i < 8; ++i) {
    logs.push_back(mathchan::test::write_steady_circle_log(
        fmt::format("{}/logs/run{:02d}.vbo", dir, i + 1), 26.0 + 3.0 * i, 10.0 + i, 12.0));
  }
  return dir;
}

}  // namespace

TEST(BatchCli, ReportOverAFolderMatchesRunningEachLogAlone) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const auto script = mathchan::test::write_speed_script(dir + "/speed.lua");
  const auto r = run_cli(
      {"report", dir + "/logs", "--script", script, "--jobs", "2", "-o", dir + "/all.html"});
  EXPECT_EQ(r.exit_code, 1) << r.err;  // some logs fail
  // The summary lists every log once, in name order, as a report of that log alone does.
  std::istringstream summary(r.out);
  std::string line;
  std::getline(summary, line);
  EXPECT_THAT(line, HasSubstr("verdict"));
  for (const auto& log : logs) {
    ASSERT_TRUE(std::getline(summary, line));
    EXPECT_THAT(line, HasSubstr(log));
    const auto alone = run_cli({"report", log, "--script", script, "-o", dir + "/alone.html"});
    ASSERT_TRUE(alone.exit_code == 0 || alone.exit_code == 1) << alone.err;
    EXPECT_THAT(line, HasSubstr(alone.exit_code == 0 ? "PASS" : "FAIL")) << line;
    // The same row (verdict and key values) as the log's own summary.
    std::istringstream own(alone.out);
    std::string header;
    std::string row;
    std::getline(own, header);
    std::getline(own, row);
    auto tail = [](const std::string& text, const std::string& file) {
      return text.substr(text.find(file) + file.size());
    };
    EXPECT_EQ(tail(line, log).substr(tail(line, log).find_first_not_of(' ')),
              tail(row, log).substr(tail(row, log).find_first_not_of(' ')));
  }
  EXPECT_FALSE(std::getline(summary, line));
  // No progress bar when stderr is not a terminal.
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("[#")));
}

TEST(BatchCli, MeasureOverAPatternGivesTheSameRowsAsOneByOne) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const auto all = run_cli({"measure", dir + "/logs/run*.vbo", "--channels", "velocity,YawRate",
                            "--from", "3", "--json", "--jobs", "2"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto batch = nlohmann::json::parse(all.out).at("logs");
  ASSERT_EQ(batch.size(), logs.size());
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const auto one = run_cli({"measure", logs[i], "--channels", "velocity,YawRate", "--from", "3",
                              "--json", "--jobs", "1"});
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_EQ(batch[i], nlohmann::json::parse(one.out).at("logs").at(0)) << logs[i];
  }
}

TEST(BatchCli, AFolderWithoutLogsIsAUsageError) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto r = run_cli({"measure", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("holds no log"));
}

TEST(BatchCli, APatternMatchingNothingIsAUsageError) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto r = run_cli({"report", dir + "/*.vbo", "-o", dir + "/r.html"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("matches no file"));
}

TEST(BatchCli, ReportDrawsAProgressBarOnlyOnATerminal) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const auto terminal =
      run_cli_on_terminal({"report", dir + "/logs", "--jobs", "2", "-o", dir + "/r.html"}, false);
  ASSERT_EQ(terminal.exit_code, 0) << terminal.err;
  EXPECT_THAT(terminal.err, HasSubstr("8/8"));
  EXPECT_THAT(terminal.err, HasSubstr("[###"));
  EXPECT_THAT(terminal.out, HasSubstr(logs.back()));  // the summary still goes to stdout
  const auto piped = run_cli({"report", dir + "/logs", "--jobs", "2", "-o", dir + "/r.html"});
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_THAT(piped.err, Not(HasSubstr("8/8")));
  EXPECT_THAT(piped.err, Not(HasSubstr("\r")));
}

TEST(BatchCli, ABrokenLogIsNamedAndTheOtherLogsAreStillReportedAndMeasured) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const std::string broken = dir + "/logs/run04.vbo";
  std::ofstream(broken, std::ios::trunc) << "not a log\n";
  const auto script = mathchan::test::write_speed_script(dir + "/speed.lua");
  const auto r = run_cli({"report", dir + "/logs", "--script", script, "-o", dir + "/all.html"});
  EXPECT_EQ(r.exit_code, 3) << r.err;  // an input error wins over failed checks
  EXPECT_THAT(r.err, HasSubstr("mathchan: error: " + broken));
  EXPECT_THAT(r.err, HasSubstr(fmt::format("mathchan: wrote '{}/all.html' (HTML report of {} logs)",
                                           dir, logs.size() - 1)));
  std::istringstream summary(r.out);
  std::string line;
  std::getline(summary, line);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    ASSERT_TRUE(std::getline(summary, line));
    EXPECT_THAT(line, HasSubstr(logs[i]));
    // 26 + 3 i km/h against the 40 km/h limit.
    EXPECT_THAT(line, HasSubstr(logs[i] == broken ? "ERROR" : i < 5 ? "PASS" : "FAIL")) << line;
  }
  std::ifstream html(dir + "/all.html");
  std::stringstream bytes;
  bytes << html.rdbuf();
  const std::string page = bytes.str();
  EXPECT_THAT(page, HasSubstr(logs.front()));
  EXPECT_THAT(page, Not(HasSubstr(broken)));

  const auto measure = run_cli({"measure", dir + "/logs", "--channels", "velocity", "--json"});
  EXPECT_EQ(measure.exit_code, 3);
  EXPECT_THAT(measure.err, HasSubstr("mathchan: error: " + broken));
  const auto measured = nlohmann::json::parse(measure.out);
  EXPECT_EQ(measured.at("logs").size(), logs.size() - 1);
  ASSERT_EQ(measured.at("errors").size(), 1U);
  EXPECT_EQ(measured.at("errors").at(0).at("file"), broken);
  EXPECT_EQ(measured.at("errors").at(0).at("exit_code"), 3);
}

TEST(BatchCli, ReportJsonHoldsTheSameRunsAsRunAndASummary) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const auto script = mathchan::test::write_speed_script(dir + "/speed.lua");
  const auto r = run_cli({"report", dir + "/logs", "--script", script, "--json", "--jobs", "2",
                          "-o", dir + "/all.html"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json.at("report"), dir + "/all.html");
  const auto& runs = json.at("runs");
  ASSERT_EQ(runs.size(), logs.size());
  for (std::size_t i = 0; i < logs.size(); ++i) {
    EXPECT_EQ(runs[i].at("file"), logs[i]);
    EXPECT_EQ(runs[i].at("samples"), 1201);                     // 12 s at 100 Hz
    EXPECT_EQ(runs[i].at("verdict"), i < 5 ? "pass" : "fail");  // 26 + 3 i km/h, limit 40
    const auto alone = run_cli({"run", script, logs[i], "--json", "-"});
    EXPECT_EQ(runs[i].at("script"), nlohmann::json::parse(alone.out)) << logs[i];
  }
  EXPECT_EQ(json.at("summary"),
            (nlohmann::json{
                {"runs", 8}, {"passed", 5}, {"failed", 3}, {"errors", 0}, {"verdict", "fail"}}));
}

TEST(BatchCli, InfoDescribesAFolderInOrderAndNamesTheLogItCannotRead) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const std::string broken = dir + "/logs/run02.vbo";
  std::ofstream(broken, std::ios::trunc) << "not a log\n";
  const auto r = run_cli({"info", dir + "/logs", "--json", "--jobs", "2"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("mathchan: error: " + broken));
  const auto described = nlohmann::json::parse(r.out);
  ASSERT_EQ(described.size(), logs.size() - 1);
  std::size_t next = 0;
  for (const auto& log : logs) {
    if (log == broken) continue;
    EXPECT_EQ(described[next].at("file"), log);
    EXPECT_EQ(described[next].at("samples"), 1201);  // 12 s at 100 Hz
    ++next;
  }
}

TEST(BatchCli, TheProgressBarStaysOnOneLineOfANarrowTerminal) {
  std::vector<std::string> logs;
  const std::string dir = make_folder(logs);
  const auto r =
      run_cli_on_terminal({"measure", dir + "/logs", "--channels", "velocity"}, false, {}, 50);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Every redraw starts with "\r\x1b[K"; what follows must fit in 49 columns.
  const std::string redraw = "\r\x1b[K";
  std::size_t at = r.err.find(redraw);
  ASSERT_NE(at, std::string::npos) << r.err;
  std::size_t draws = 0;
  while (at != std::string::npos) {
    const std::size_t next = r.err.find(redraw, at + redraw.size());
    const std::string line = r.err.substr(at + redraw.size(), next - at - redraw.size());
    EXPECT_LE(line.size(), 49U) << line;
    if (!line.empty()) ++draws;
    at = next;
  }
  EXPECT_EQ(draws, logs.size() + 1);  // 0/8, then once per log
  EXPECT_THAT(r.err, HasSubstr("] 8/8 "));
}

TEST(BatchCli, AReportOfNoReadableLogIsNotWritten) {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::create_directory(dir + "/logs");
  std::ofstream(dir + "/logs/only.vbo") << "not a log\n";
  const auto r = run_cli({"report", dir + "/logs", "-o", dir + "/r.html"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("mathchan: error: " + dir + "/logs/only.vbo"));
  EXPECT_THAT(r.err, HasSubstr("no log could be read; " + dir + "/r.html was not written"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.html"));
}
