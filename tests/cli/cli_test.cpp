#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/version.hpp"
#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

TEST(Cli, HelpListsTheSubCommands) {
  const auto r = run_cli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("operators"));
  EXPECT_THAT(r.out, HasSubstr("--plugin-dir"));
}

TEST(Cli, VersionPrintsTheVersion) {
  const auto r = run_cli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr(std::string(mathchan::version())));
}

TEST(Cli, NoSubCommandIsAUsageError) {
  const auto r = run_cli({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("subcommand"));
}

TEST(Cli, UnknownSubCommandIsAUsageError) {
  const auto r = run_cli({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, IsEmpty());
}

TEST(Cli, UnknownOptionIsAUsageError) {
  const auto r = run_cli({"operators", "--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--frobnicate"));
}

TEST(Cli, EverySubCommandHasHelp) {
  for (const char* command : {"operators", "run", "info", "convert", "simulate", "measure", "plot",
                              "report", "eval", "graph"}) {
    const auto r = run_cli({command, "--help"});
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_THAT(r.out, HasSubstr("Usage")) << command;
  }
}

TEST(CliOperators, ListsBuiltInOperators) {
  const auto r = run_cli({"operators"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("derivative"));
  EXPECT_THAT(r.out, HasSubstr("Differentiate a channel over time"));
}

TEST(CliOperators, JsonDescribesParametersAndInputs) {
  const auto r = run_cli({"operators", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto list = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& op : list) {
    if (op.at("name") == "derivative") {
      found = true;
      EXPECT_EQ(op.at("group"), "signal");
      EXPECT_EQ(op.at("inputs").at(0).at("name"), "x");
    }
  }
  EXPECT_TRUE(found);
}

TEST(CliOperators, CommittedReferenceIsCurrent) {
  const auto r = run_cli({"operators", "--markdown"});
  ASSERT_EQ(r.exit_code, 0);
  std::ifstream in(mathchan::test::source_dir() + "/docs/operators.md");
  ASSERT_TRUE(in) << "docs/operators.md is missing";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), r.out)
      << "docs/operators.md is stale: run 'mathchan operators --markdown > docs/operators.md'";
}

TEST(CliPlugins, BrokenPluginFolderIsAWarningAndTheRestWorks) {
  const auto r = run_cli({"--plugin-dir", "/nonexistent-plugins", "operators"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("warning: plugin folder '/nonexistent-plugins' does not exist"));
  EXPECT_THAT(r.out, HasSubstr("derivative"));
}

TEST(CliPlugins, PluginPathFromEnvironmentIsLoaded) {
  // The built signal module duplicates the linked-in group: loading it must warn, not fail.
  const auto r =
      run_cli({"operators"}, {"MATHCHAN_PLUGIN_PATH=" + mathchan::test::plugin_build_dir()});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("which is already registered"));
}

TEST(Cli, ChannelFileIsTheSameOptionInEveryCommand) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string log = dir + "/circle.vbo";
  const std::string truth = dir + "/truth.csv";
  const auto sim = run_cli({"simulate", "steady_circle", "--set", "radius=30", "--set",
                            "duration=15", "-o", log, "--json"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const double radius =
      nlohmann::json::parse(sim.out).at("summary").at("radius_antenna").at("value").get<double>();
  const std::string file = mathchan::test::source_dir() + "/channels/radius_of_turn.ch";

  // The definition measured through --channel-file is the antenna's true radius.
  const auto measure = run_cli({"measure", log, "--channel-file", file, "--channels", "radius_ref",
                                "--from", "5", "--json"});
  ASSERT_EQ(measure.exit_code, 0) << measure.err;
  const auto row = nlohmann::json::parse(measure.out).at("logs").at(0).at("channels").at(0);
  EXPECT_NEAR(row.at("average").get<double>(), radius, 0.1);

  const std::vector<std::vector<std::string>> commands{
      {"eval", log, "--channel-file", file, "--only", "radius_ref", "--json"},
      {"graph", "--channel-file", file},
      {"plot", log, "radius_ref", "--channel-file", file, "-o", dir + "/radius.png"},
      {"report", log, "--channel-file", file, "--channels", "radius_ref", "-o", dir + "/r.html"},
  };
  for (auto args : commands) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    // The short form is the same option, and the old spellings are gone.
    for (auto& arg : args) {
      if (arg == "--channel-file") arg = "-c";
    }
    EXPECT_EQ(run_cli(args).exit_code, 0) << args[0];
    for (auto& arg : args) {
      if (arg == "-c")
        arg = args[0] == "eval" || args[0] == "graph" ? "--channels" : "--channels-file";
    }
    EXPECT_EQ(run_cli(args).exit_code, 2) << args[0];
  }
}

TEST(Cli, QuietAndVerboseWorkAfterTheCommandAndEveryHelpSaysSo) {
  for (const char* command : {"operators", "run", "info", "convert", "simulate", "measure", "plot",
                              "report", "eval", "graph"}) {
    const auto r = run_cli({command, "--help"});
    EXPECT_THAT(r.out, HasSubstr("-q, --quiet")) << command;
    EXPECT_THAT(r.out, HasSubstr("-v, --verbose")) << command;
  }
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string log = dir + "/circle.vbo";
  ASSERT_EQ(
      run_cli({"simulate", "steady_circle", "--set", "duration=8", "-o", log, "-q"}).exit_code, 0);
  const auto quiet = run_cli({"measure", log, "--channels", "velocity", "-q"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_THAT(quiet.out, Not(HasSubstr("window")));
  EXPECT_THAT(quiet.err, IsEmpty());
  const auto verbose = run_cli({"measure", log, "--channels", "velocity", "--verbose"});
  ASSERT_EQ(verbose.exit_code, 0) << verbose.err;
  EXPECT_THAT(verbose.out, HasSubstr("window"));
  EXPECT_THAT(verbose.err, HasSubstr(log + ": done in "));
}

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

bool has_line(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

// The size a note gives after `path`, e.g. "'a.vbo' (736.3 kB)" or "'a.vbo' (log, 736.3 kB)",
// in bytes; NaN when the note gives none.
double size_in_note(const std::string& note, const std::string& path) {
  const std::string quoted =
      std::regex_replace(path, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
  const std::regex size("'" + quoted + "' \\((?:[^()]*, )?([0-9.]+) (bytes|kB|MB)\\)");
  std::smatch match;
  if (!std::regex_search(note, match, size)) return std::nan("");
  const double scale = match[2] == "MB" ? 1e6 : match[2] == "kB" ? 1e3 : 1.0;
  return std::stod(match[1]) * scale;
}

// The size in a note matches the file's within the rounding of the one decimal it shows.
void expect_size_of(const std::vector<std::string>& notes, const std::string& path) {
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  bool found = false;
  for (const auto& note : notes) {
    const double shown = size_in_note(note, path);
    if (std::isnan(shown)) continue;
    found = true;
    EXPECT_NEAR(shown, bytes, bytes >= 1e3 ? 0.05 * (bytes >= 1e6 ? 1e6 : 1e3) : 0.0) << note;
  }
  EXPECT_TRUE(found) << "no note gives the size of " << path;
}

// Runs `args` without and with -v: the same exit code and byte-identical stdout (valid JSON
// when `json`); -q -v prints on stderr what -q alone prints. Returns the lines -v added to
// stderr, each a "mathchan: " line.
std::vector<std::string> verbose_notes(const std::vector<std::string>& args, bool json = false) {
  const auto plain = run_cli(args);
  std::vector<std::string> with_v{"-v"};
  with_v.insert(with_v.end(), args.begin(), args.end());
  const auto verbose = run_cli(with_v);
  EXPECT_EQ(verbose.exit_code, plain.exit_code) << args[0] << ": " << verbose.err;
  EXPECT_EQ(verbose.out, plain.out) << args[0];
  if (json) {
    EXPECT_TRUE(nlohmann::json::accept(verbose.out)) << args[0];
  }
  const auto plain_lines = lines_of(plain.err);
  std::vector<std::string> notes;
  for (const auto& line : lines_of(verbose.err)) {
    if (has_line(plain_lines, line)) continue;
    EXPECT_EQ(line.rfind("mathchan: ", 0), 0U) << args[0] << ": " << line;
    notes.push_back(line);
  }
  EXPECT_THAT(notes, Not(IsEmpty())) << args[0];
  std::vector<std::string> quiet{"-q"};
  quiet.insert(quiet.end(), args.begin(), args.end());
  const auto quiet_only = run_cli(quiet);
  quiet.insert(quiet.begin(), "-v");
  EXPECT_EQ(run_cli(quiet).err, quiet_only.err) << args[0];
  return notes;
}

constexpr int kSimulatedRate = 20;
constexpr int kSimulatedSeconds = 8;
// Samples of a log simulated for kSimulatedSeconds at kSimulatedRate: both ends included.
constexpr int kSimulatedSamples = kSimulatedRate * kSimulatedSeconds + 1;

class CliVerbose : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = mathchan::test::make_temp_dir();
    log_ = dir_ + "/circle.vbo";
    const auto sim = run_cli({"-q", "simulate", "steady_circle", "--set",
                              fmt::format("duration={}", kSimulatedSeconds), "--set",
                              fmt::format("rate={}", kSimulatedRate), "-o", log_});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    channels_ = dir_ + "/speed.ch";
    std::ofstream(channels_) << "dialect standard\n"
                                "const k = 2\n"
                                "channel speed_ms[m/s] = velocity[m/s]\n"
                                "channel double_speed[m/s] = k * speed_ms\n";
    script_ = dir_ + "/speed.lua";
    std::ofstream(script_) << "local log = mathchan.open(1)\n"
                              "local speed = log:channel('velocity')\n"
                              "mathchan.value('mean_speed', speed:mean(), 'km/h')\n"
                              "mathchan.check{name = 'slow', value = 1, limit = 2}\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // What -v says about reading the simulated log.
  [[nodiscard]] std::string read_note() const {
    return fmt::format("vbo from vbox, 20 channels, {} samples at {} Hz over {}.000 s",
                       kSimulatedSamples, kSimulatedRate, kSimulatedSeconds);
  }

  std::string dir_;
  std::string log_;
  std::string channels_;
  std::string script_;
};

TEST_F(CliVerbose, SimulateSaysTheSamplesItWasAskedForAndWhatItWrote) {
  const std::string out = dir_ + "/sim.vbo";
  const std::string truth = dir_ + "/truth.csv";
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"simulate", "steady_circle",
                                  "--set",    fmt::format("duration={}", kSimulatedSeconds),
                                  "--set",    fmt::format("rate={}", kSimulatedRate),
                                  "-o",       out,
                                  "--truth",  truth};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(
        notes,
        Contains(AllOf(HasSubstr("mathchan: simulated 'steady_circle' in "),
                       HasSubstr(fmt::format("{} samples at {} Hz over {}.000 s", kSimulatedSamples,
                                             kSimulatedRate, kSimulatedSeconds)))));
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: wrote '" + out + "' (log, ")));
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: wrote '" + truth + "' (truth, ")));
    expect_size_of(notes, out);
    expect_size_of(notes, truth);
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: simulate finished in ")));
  }
}

TEST_F(CliVerbose, InfoAndConvertSayWhatTheyReadAndWrote) {
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"info", log_};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(AllOf(HasSubstr("mathchan: read '" + log_ + "' ("),
                                      HasSubstr("/s): " + read_note()))));
    expect_size_of(notes, log_);
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: " + log_ + ": done in ")));
  }
  const std::string csv = dir_ + "/circle.csv";
  const auto notes = verbose_notes({"convert", log_, csv});
  EXPECT_THAT(notes, Contains(HasSubstr(read_note())));
  EXPECT_THAT(notes, Contains(HasSubstr("mathchan: wrote '" + csv + "' (log, ")));
  expect_size_of(notes, csv);
}

TEST_F(CliVerbose, EvalAndGraphSayWhatTheChannelFilesHoldAndWhatWasEvaluated) {
  const std::string file_note =
      "mathchan: channel file '" + channels_ + "': 2 channels, 1 constant, 0 aliases";
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"eval", log_, "-c", channels_};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(HasSubstr(read_note())));
    EXPECT_THAT(notes, Contains(file_note));
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: read 1 channel file in ")));
    EXPECT_THAT(notes,
                Contains(HasSubstr("mathchan: evaluated 2 defined channels on '" + log_ + "' (")));
  }
  const std::string out = dir_ + "/derived.vbo";
  const auto written =
      verbose_notes({"eval", log_, "-c", channels_, "--only", "speed_ms", "-o", out});
  EXPECT_THAT(written, Contains(HasSubstr("mathchan: evaluated 1 defined channel on '")));
  EXPECT_THAT(written,
              Contains(HasSubstr("mathchan: wrote '" + out + "' (log with 1 derived channel, ")));
  expect_size_of(written, out);

  const auto nodes = nlohmann::json::parse(run_cli({"graph", "-c", channels_, "--json"}).out);
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"graph", "-c", channels_};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(file_note));
    EXPECT_THAT(notes, Contains(AllOf(HasSubstr("mathchan: built the graph in "),
                                      HasSubstr(fmt::format(": {} nodes (", nodes.size())))));
  }
}

TEST_F(CliVerbose, OperatorsSaysHowManyAreRegisteredAndWhereFrom) {
  const auto list = nlohmann::json::parse(run_cli({"operators", "--json"}).out);
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"operators"};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(fmt::format("mathchan: {} operators registered ({} built-in)",
                                            list.size(), list.size())));
  }
  const std::string plugins = mathchan::test::plugin_build_dir();
  const auto notes = verbose_notes({"--plugin-dir", plugins, "operators"});
  EXPECT_THAT(notes, Contains(HasSubstr("mathchan: plugin folder '" + plugins + "': ")));
}

TEST_F(CliVerbose, MeasurePlotAndReportSayWhatTheyReadEvaluatedAndWrote) {
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"measure", log_, "-c", channels_, "--channels", "double_speed"};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(HasSubstr(read_note())));
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: evaluated 1 defined channel on '" + log_)));
    EXPECT_THAT(notes, Contains(AllOf(
                           HasSubstr("mathchan: measured 1 channel of '" + log_ + "' in "),
                           HasSubstr(fmt::format(" s: window 0 s to {0} s ({0} s), the whole log",
                                                 kSimulatedSeconds)))));
  }
  const auto where = verbose_notes(
      {"measure", log_, "--where", "velocity > 1", "--from", "2", "--channels", "velocity"});
  EXPECT_THAT(where,
              Contains(HasSubstr("mathchan: evaluated 0 defined channels and 1 condition on '" +
                                 log_ + "' (")));
  EXPECT_THAT(where,
              Contains(HasSubstr(fmt::format(" s: window 2 s to {} s ({} s) where velocity > 1",
                                             kSimulatedSeconds, kSimulatedSeconds - 2))));
  const std::string png = dir_ + "/speed.png";
  const auto plotted =
      verbose_notes({"plot", log_, "velocity", "double_speed", "-c", channels_, "-o", png});
  EXPECT_THAT(plotted, Contains(HasSubstr(read_note())));
  EXPECT_THAT(plotted, Contains(HasSubstr("mathchan: evaluated 1 defined channel on '")));
  EXPECT_THAT(plotted,
              Contains(HasSubstr("mathchan: wrote '" + png + "' (plot of 2 curves in 2 panels, ")));
  expect_size_of(plotted, png);

  const std::string html = dir_ + "/report.html";
  for (const bool json : {false, true}) {
    std::vector<std::string> args{"report", log_, "--script", script_, "-o", html};
    if (json) args.emplace_back("--json");
    const auto notes = verbose_notes(args, json);
    EXPECT_THAT(notes, Contains(HasSubstr(read_note())));
    EXPECT_THAT(notes, Contains(HasSubstr("mathchan: ran '" + script_ + "' on 1 log in ")));
    EXPECT_THAT(notes,
                Contains(HasSubstr("mathchan: wrote '" + html + "' (HTML report of 1 log, ")));
    expect_size_of(notes, html);
  }
}

TEST_F(CliVerbose, RunSaysWhatTheScriptReadAndFound) {
  const std::string verdict = "1 value, 1 check (0 failed), verdict PASS";
  const auto human = verbose_notes({"run", script_, log_});
  EXPECT_THAT(human, Contains(HasSubstr(read_note())));
  EXPECT_THAT(human, Contains(AllOf(HasSubstr("mathchan: ran '" + script_ + "' on 1 log in "),
                                    HasSubstr(verdict))));
  const auto json = verbose_notes({"run", script_, log_, "--json", "-"}, true);
  EXPECT_THAT(json, Contains(HasSubstr(verdict)));
  const std::string results = dir_ + "/results.json";
  const auto to_file = verbose_notes({"run", script_, log_, "--json", results});
  EXPECT_THAT(to_file, Contains(HasSubstr("mathchan: wrote '" + results + "' (JSON results, ")));
  expect_size_of(to_file, results);

  // A batch: each run's notes and how long each log took.
  const std::string other = dir_ + "/other.vbo";
  std::filesystem::copy_file(log_, other);
  const auto batch = verbose_notes({"run", script_, log_, other, "--each", "--json", "-"}, true);
  EXPECT_EQ(std::count_if(batch.begin(), batch.end(),
                          [](const std::string& n) { return n.find(": ran '") != n.npos; }),
            2);
  EXPECT_THAT(batch, Contains(HasSubstr("mathchan: " + log_ + ": done in ")));
  EXPECT_THAT(batch, Contains(HasSubstr("mathchan: " + other + ": done in ")));
}

TEST_F(CliVerbose, NothingIsNotedWithoutVerbose) {
  const auto r = run_cli({"measure", log_, "-c", channels_, "--channels", "double_speed"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, IsEmpty());
  const auto v = run_cli({"measure", log_, "-c", channels_, "--channels", "double_speed", "-v"});
  EXPECT_THAT(v.err, HasSubstr("mathchan: read '"));
}

TEST_F(CliVerbose, AMultiLineErrorIsLaidOutTheSameInOneRunAndInABatch) {
  const std::string bad = dir_ + "/bad.lua";
  std::ofstream(bad) << "local log = mathchan.open(1)\nlocal x = nil\nprint(x.y)\n";
  const auto one = run_cli({"run", bad, log_});
  const auto batch = run_cli({"run", bad, log_, "--each"});
  EXPECT_EQ(one.exit_code, 8) << one.err;
  EXPECT_EQ(batch.exit_code, 8) << batch.err;
  const auto one_lines = lines_of(one.err);
  const auto batch_lines = lines_of(batch.err);
  ASSERT_GE(one_lines.size(), 3U) << one.err;  // the error, "stack traceback:", a frame
  EXPECT_THAT(one_lines[0], HasSubstr("mathchan: error: scripts/bad.lua:3: attempt to index"));
  // The batch names the file first; the context below is the same, indented by two spaces.
  EXPECT_EQ(batch_lines[0], "mathchan: error: " + log_ + ": " + one_lines[0].substr(17));
  EXPECT_EQ(std::vector<std::string>(batch_lines.begin() + 1, batch_lines.end()),
            std::vector<std::string>(one_lines.begin() + 1, one_lines.end()));
  EXPECT_EQ(one_lines[1], "  stack traceback:");
  for (std::size_t i = 1; i < one_lines.size(); ++i) {
    EXPECT_EQ(one_lines[i].substr(0, 2), "  ") << one.err;
  }
}

}  // namespace
