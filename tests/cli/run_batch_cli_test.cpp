#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/report.hpp"
#include "support/browser_check.hpp"
#include "support/run_cli.hpp"
#include "support/sim_logs.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using mathchan::test::run_cli_on_terminal;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

// The UN R79 trailer scenario with a chosen true growth R25 - R5; the script's limit is 0.7 m.
struct Trailer {
  std::string file;
  double growth = 0.0;
};

constexpr double kLimit = 0.7;

// Eight trailer logs, made with the real `mathchan simulate`, in a folder "logs": four grow less
// than the limit and pass, four grow more and fail; both turn directions.
std::vector<Trailer> make_trailer_folder(const std::string& dir) {
  std::filesystem::create_directory(dir + "/logs");
  const std::vector<double> growths{0.30, 0.95, 0.45, 0.85, 0.55, 0.90, 0.60, 1.00};
  std::vector<Trailer> logs;
  for (std::size_t i = 0; i < growths.size(); ++i) {
    const std::string file = fmt::format("{}/logs/trailer{:02d}.vbo", dir, i + 1);
    const auto r =
        run_cli({"-q", "simulate", "un_r79_trailer", "--set", fmt::format("growth={}", growths[i]),
                 "--set", fmt::format("seed={}", i + 1), "--set",
                 i % 2 == 0 ? "direction=left" : "direction=right", "-o", file});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    logs.push_back({file, growths[i]});
  }
  return logs;
}

std::string r79_script() {
  return mathchan::test::source_dir() + "/scripts/ece_r79_trailer_circle.lua";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The summary table: the lines after the "summary" line.
std::vector<std::string> summary_rows(const std::string& out) {
  const auto lines = lines_of(out);
  const auto at = std::find(lines.begin(), lines.end(), "summary");
  if (at == lines.end() || at + 1 == lines.end()) return {};
  return {at + 2, lines.end()};
}

class RunBatchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(mathchan::test::make_temp_dir());
    logs_ = new std::vector<Trailer>(make_trailer_folder(*dir_));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete logs_;
  }
  static std::string* dir_;
  static std::vector<Trailer>* logs_;
};

std::string* RunBatchCli::dir_ = nullptr;
std::vector<Trailer>* RunBatchCli::logs_ = nullptr;

}  // namespace

TEST_F(RunBatchCli, FolderGivesTheSameRunsAsOneByOneInNameOrder) {
  const auto batch = run_cli({"run", r79_script(), *dir_ + "/logs", "--json", "-", "--jobs", "2"});
  EXPECT_EQ(batch.exit_code, 1) << batch.err;  // four runs fail the limit
  const auto json = nlohmann::json::parse(batch.out);
  const auto& runs = json.at("runs");
  ASSERT_EQ(runs.size(), logs_->size());
  for (std::size_t i = 0; i < logs_->size(); ++i) {
    const Trailer& log = (*logs_)[i];
    EXPECT_EQ(runs[i].at("inputs"), nlohmann::json::array({log.file}));
    // The verdict and the growth the simulator built in (ground truth).
    EXPECT_EQ(runs[i].at("verdict"), log.growth <= kLimit ? "pass" : "fail") << log.file;
    EXPECT_NEAR(runs[i].at("values").at("delta_R").at("value").get<double>(), log.growth, 0.05)
        << log.file;
    const auto alone = run_cli({"run", r79_script(), log.file, "--json", "-"});
    EXPECT_EQ(alone.exit_code, log.growth <= kLimit ? 0 : 1) << alone.err;
    EXPECT_EQ(runs[i], nlohmann::json::parse(alone.out)) << log.file;
  }
  const auto& summary = json.at("summary");
  EXPECT_EQ(summary.at("runs"), 8);
  EXPECT_EQ(summary.at("passed"), 4);
  EXPECT_EQ(summary.at("failed"), 4);
  EXPECT_EQ(summary.at("errors"), 0);
  EXPECT_EQ(summary.at("verdict"), "fail");
}

TEST_F(RunBatchCli, OneJobAndTwoJobsPrintTheSameSummaryInInputOrder) {
  const auto one = run_cli({"run", r79_script(), *dir_ + "/logs/trailer*.vbo", "--jobs", "1"});
  const auto two = run_cli({"run", r79_script(), *dir_ + "/logs/trailer*.vbo", "--jobs", "2"});
  EXPECT_EQ(one.exit_code, 1) << one.err;
  EXPECT_EQ(two.exit_code, 1) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.err, two.err);
  const auto rows = summary_rows(two.out);
  ASSERT_EQ(rows.size(), logs_->size()) << two.out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Trailer& log = (*logs_)[i];
    EXPECT_THAT(rows[i], HasSubstr(log.file));
    EXPECT_THAT(rows[i], HasSubstr(log.growth <= kLimit ? "PASS" : "FAIL"));
    EXPECT_THAT(rows[i], HasSubstr("delta_R = "));
  }
  // Each run's own output comes before the summary, in the same order.
  std::size_t next = 0;
  for (const auto& log : *logs_) {
    const auto at = two.out.find("=== " + log.file, next);
    ASSERT_NE(at, std::string::npos) << log.file;
    next = at + 1;
  }
  EXPECT_LT(next, two.out.find("\nsummary\n"));
  // Piped: no progress bar, no colour.
  EXPECT_THAT(two.err, Not(HasSubstr("\r")));
  EXPECT_THAT(two.out, Not(HasSubstr("\x1b[")));
}

TEST_F(RunBatchCli, QuietPrintsOnlyTheSummaryAndJsonFileHoldsRunsAndSummary) {
  const std::string out = mathchan::test::make_temp_dir() + "/batch.json";
  const auto r = run_cli({"-q", "run", r79_script(), *dir_ + "/logs", "--json", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), logs_->size() + 1) << r.out;
  EXPECT_THAT(lines[0], HasSubstr("verdict"));
  std::ifstream in(out);
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json.at("runs").size(), logs_->size());
  EXPECT_EQ(json.at("summary").at("verdict"), "fail");
}

TEST_F(RunBatchCli, LogsNamedOneByOneAreOneRunUnlessEach) {
  const std::string a = (*logs_)[0].file;
  const std::string b = (*logs_)[2].file;
  const auto together = run_cli({"run", r79_script(), a, b, "--json", "-"});
  ASSERT_EQ(together.exit_code, 0) << together.err;
  const auto one = nlohmann::json::parse(together.out);
  EXPECT_FALSE(one.contains("runs"));
  EXPECT_EQ(one.at("inputs"), nlohmann::json::array({a, b}));
  // A shell-expanded pattern arrives the same way, so the rule is said on stderr.
  EXPECT_THAT(together.err, HasSubstr("mathchan: note: the 2 logs are the inputs of one run; add "
                                      "--each to run the script once per log"));

  const auto each = run_cli({"run", r79_script(), a, b, "--each", "--json", "-"});
  ASSERT_EQ(each.exit_code, 0) << each.err;
  EXPECT_THAT(each.err, Not(HasSubstr("note")));
  const auto runs = nlohmann::json::parse(each.out).at("runs");
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0].at("inputs"), nlohmann::json::array({a}));
  EXPECT_EQ(runs[1].at("inputs"), nlohmann::json::array({b}));
}

TEST_F(RunBatchCli, AnErrorNamesItsFileAndTheOtherRunsGoOn) {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::create_directory(dir + "/logs");
  std::filesystem::copy_file((*logs_)[0].file, dir + "/logs/a.vbo");
  std::ofstream(dir + "/logs/b.vbo") << "this is not a log\n";
  std::filesystem::copy_file((*logs_)[1].file, dir + "/logs/c.vbo");
  const auto r = run_cli({"run", r79_script(), dir + "/logs", "--json", "-"});
  EXPECT_EQ(r.exit_code, 3) << r.err;  // an input error (docs/cli.md)
  // One line naming the file and what is wrong, then the context (the script's traceback),
  // indented.
  const auto lines = lines_of(r.err);
  ASSERT_GE(lines.size(), 1U) << r.err;
  EXPECT_THAT(lines[0], HasSubstr("mathchan: error: "));
  EXPECT_THAT(lines[0], HasSubstr(dir + "/logs/b.vbo"));
  EXPECT_THAT(lines[0], HasSubstr("no [data] section"));
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(lines[i].substr(0, 2), "  ") << r.err;
  const auto json = nlohmann::json::parse(r.out);
  const auto& runs = json.at("runs");
  ASSERT_EQ(runs.size(), 3U);
  EXPECT_EQ(runs[0].at("verdict"), "pass");
  EXPECT_EQ(runs[1].at("verdict"), "error");
  EXPECT_EQ(runs[1].at("error").at("exit_code"), 3);
  EXPECT_EQ(runs[2].at("verdict"), "fail");
  EXPECT_EQ(json.at("summary").at("errors"), 1);

  const auto human = run_cli({"run", r79_script(), dir + "/logs"});
  EXPECT_EQ(human.exit_code, 3);
  const auto rows = summary_rows(human.out);
  ASSERT_EQ(rows.size(), 3U) << human.out;
  EXPECT_THAT(rows[1], HasSubstr("b.vbo"));
  EXPECT_THAT(rows[1], HasSubstr(" -  ERROR"));  // no samples, no duration: nothing was read
}

TEST_F(RunBatchCli, ProgressBarOnlyWhenStderrIsATerminal) {
  const auto r = run_cli_on_terminal({"run", r79_script(), *dir_ + "/logs", "--jobs", "2"}, false);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("8/8"));
  EXPECT_THAT(r.err, HasSubstr("[###"));
  EXPECT_THAT(r.out, Not(HasSubstr("8/8")));  // stdout (a file here) gets no bar
  EXPECT_EQ(summary_rows(r.out).size(), logs_->size());
  const auto quiet =
      run_cli_on_terminal({"-q", "run", r79_script(), *dir_ + "/logs", "--jobs", "2"}, false);
  EXPECT_THAT(quiet.err, Not(HasSubstr("8/8")));
}

TEST_F(RunBatchCli, VerdictsAreColouredOnlyOnATerminalWithoutNoColor) {
  const std::vector<std::string> args{"-q", "run", r79_script(), *dir_ + "/logs/trailer0[12].vbo"};
  const auto terminal = run_cli_on_terminal(args, true);
  EXPECT_THAT(terminal.err, HasSubstr("\x1b[32mPASS\x1b[0m"));
  EXPECT_THAT(terminal.err, HasSubstr("\x1b[31mFAIL\x1b[0m"));
  const auto no_colour = run_cli_on_terminal(args, true, {"NO_COLOR=1"});
  EXPECT_THAT(no_colour.err, HasSubstr("PASS"));
  EXPECT_THAT(no_colour.err, Not(HasSubstr("\x1b[3")));
}

TEST_F(RunBatchCli, ReportOfABatchHoldsEveryRunAndPassesTheBrowserTest) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string out = dir + "/batch.html";
  const auto r = run_cli(
      {"run", r79_script(), *dir_ + "/logs/trailer0[123].vbo", "--jobs", "2", "--report", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;  // trailer02 grows 0.95 m
  EXPECT_THAT(r.err, HasSubstr("mathchan: wrote '" + out + "' (HTML report of 3 logs)"));
  const auto seen = mathchan::test::check_report_in_browser(out, dir + "/shot.png");
  EXPECT_EQ(seen.at("consoleErrors").size(), 0U) << seen.at("consoleErrors").dump();
  EXPECT_EQ(seen.at("pageErrors").size(), 0U) << seen.at("pageErrors").dump();
  EXPECT_EQ(seen.at("requests").size(), 0U);
  // One section per run, in input order, each with its own verdict.
  EXPECT_EQ(seen.at("verdicts"), nlohmann::json::array({"PASS", "FAIL", "PASS"}));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_THAT(seen.at("hashes"), ::testing::Contains(mathchan::sha256_of_file((*logs_)[i].file)));
  }
  EXPECT_THAT(seen.at("hashes"), ::testing::Contains(mathchan::sha256_of_file(r79_script())));
  ASSERT_EQ(seen.at("logs").size(), 3U) << seen.dump();
  for (const auto& log : seen.at("logs")) EXPECT_GT(log.at("plots").get<int>(), 0) << log.dump();
  ASSERT_FALSE(seen.at("inkedPixels").empty());
  for (const auto& inked : seen.at("inkedPixels")) EXPECT_GT(inked.get<int>(), 500);
}

TEST_F(RunBatchCli, AMisspeltParameterStopsTheBatchWithOneError) {
  for (const std::string command : {"run", "report"}) {
    std::vector<std::string> args{command};
    if (command == "run") {
      args.insert(args.end(), {r79_script(), *dir_ + "/logs"});
    } else {
      args.insert(args.end(), {*dir_ + "/logs", "--script", r79_script(), "-o",
                               mathchan::test::make_temp_dir() + "/r.html"});
    }
    args.insert(args.end(), {"--set", "max_growht=0.8"});
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_EQ(r.out, "") << command;
    EXPECT_EQ(lines_of(r.err).size(), 1U) << r.err;
    EXPECT_THAT(r.err, HasSubstr("has no parameter 'max_growht' (did you mean 'max_growth'?)"));
  }
}

TEST_F(RunBatchCli, OneJobAndTwoJobsWriteTheSameReportAndJson) {
  const std::string dir = mathchan::test::make_temp_dir();
  const auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
  };
  for (const std::string jobs : {"1", "2"}) {
    const auto run =
        run_cli({"-q", "run", r79_script(), *dir_ + "/logs", "--jobs", jobs, "--report",
                 dir + "/run" + jobs + ".html", "--json", dir + "/run" + jobs + ".json"});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    const auto report = run_cli({"-q", "report", *dir_ + "/logs", "--script", r79_script(),
                                 "--jobs", jobs, "-o", dir + "/report" + jobs + ".html"});
    EXPECT_EQ(report.exit_code, 1) << report.err;
  }
  for (const auto& [stem, extension] :
       {std::pair{"run", "html"}, std::pair{"run", "json"}, std::pair{"report", "html"}}) {
    const std::string one = fmt::format("{}/{}1.{}", dir, stem, extension);
    const std::string two = fmt::format("{}/{}2.{}", dir, stem, extension);
    const std::string a = read(one);
    EXPECT_FALSE(a.empty()) << one;
    EXPECT_TRUE(a == read(two)) << one << " differs from " << two;
  }
}
