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
  for (const char* command : {"operators", "run", "info", "convert", "eval", "graph"}) {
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
