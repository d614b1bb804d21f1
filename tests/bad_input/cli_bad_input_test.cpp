#include <string>

#include <gtest/gtest.h>

#include "support/run_cli.hpp"

using mathchan::test::run_cli;

namespace {

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST(CliBadInput, UnknownOption) {
  const auto r = run_cli({"operators", "--colour"});
  EXPECT_EQ(r.err,
            "mathchan: error: the following argument was not expected: --colour; 'mathchan "
            "operators --help' lists the options\n");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliBadInput, MissingSubCommand) {
  const auto r = run_cli({"-q"});
  EXPECT_EQ(r.err,
            "mathchan: error: a subcommand is required; 'mathchan --help' lists the options\n");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliBadInput, RunWithoutAScript) {
  const auto r = run_cli({"run"});
  EXPECT_EQ(first_line(r.err),
            "mathchan: error: run needs a SCRIPT; e.g. 'mathchan run scripts/NAME.lua LOG.vbo'");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliBadInput, SetWithoutEqualsSign) {
  const auto r = run_cli({"run", "x.lua", "--set", "radius"});
  EXPECT_EQ(first_line(r.err),
            "mathchan: error: --set 'radius' is not of the form key=value; e.g. --set "
            "max_growth=0.7");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliBadInput, NonUtf8Argument) {
  const auto r = run_cli({"run", "\xff\xfe.lua"});
  EXPECT_EQ(first_line(r.err),
            "mathchan: error: cannot open '\xff\xfe.lua': no such file or not "
            "readable");
  EXPECT_EQ(r.exit_code, 3);
}

TEST(CliBadInput, PluginFolderThatDoesNotExist) {
  const auto r = run_cli({"--plugin-dir", "no-such-folder", "operators"});
  EXPECT_EQ(first_line(r.err),
            "mathchan: warning: plugin folder 'no-such-folder' does not exist or is not a folder");
  EXPECT_EQ(r.exit_code, 0);
}

TEST(CliBadInput, ScriptLimitThatIsNotAPositiveWholeNumber) {
  auto r = run_cli({"run", "x.lua", "--max-instructions", "many"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "mathchan: error: --max-instructions: expected a whole number of instructions above "
            "0, got 'many'; 'mathchan run --help' lists the options\n");
  r = run_cli({"run", "x.lua", "--max-memory", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-memory: expected a whole number of MiB above 0, got '0'"),
            std::string::npos)
      << r.err;
}
