#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/version.hpp"
#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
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
