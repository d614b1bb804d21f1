#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;

namespace {

// Runs a script through `mathchan run`; the first line of what it printed on stderr.
class ScriptBadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string run(const std::string& text, const std::vector<std::string>& extra = {}) {
    const std::string path = dir_ + "/x.lua";
    std::ofstream(path, std::ios::binary) << text;
    std::vector<std::string> args{"run", path};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    exit_code_ = r.exit_code;
    out_ = r.out;
    return r.err.substr(0, r.err.find('\n'));
  }

  std::string dir_;
  std::string out_;
  int exit_code_ = -1;
};

constexpr const char* kRamp =
    "local c = mathchan.channel{name='c', unit='m', time={0, 0.1, 0.2, 0.3, 0.4},\n"
    "  values={0, 1, 2, 3, 4}}\n";

}  // namespace

TEST_F(ScriptBadInput, TruncatedScriptIsASyntaxError) {
  EXPECT_EQ(
      run("local p = mathchan.params{\n  {name = 'k', default = 1},\n"),
      "mathchan: error: scripts/x.lua:3: unexpected symbol near <eof>; fix the syntax and run "
      "again");
  EXPECT_EQ(exit_code_, 8);
}

TEST_F(ScriptBadInput, BinaryGarbageIsASyntaxError) {
  EXPECT_EQ(run(std::string("\x01\x02\x03", 3)),
            "mathchan: error: scripts/x.lua:1: unexpected symbol near '<\\1>'; fix the syntax and "
            "run again");
  EXPECT_EQ(exit_code_, 8);
}

TEST_F(ScriptBadInput, NonUtf8IdentifierIsASyntaxError) {
  EXPECT_EQ(run("local ok = 1\nlocal \xff = 2\n"),
            "mathchan: error: scripts/x.lua:2: <name> expected near '<\\255>'; fix the syntax and "
            "run again");
  EXPECT_EQ(exit_code_, 8);
}

TEST_F(ScriptBadInput, HugeLineRunsAndLaterErrorsKeepTheirLine) {
  EXPECT_EQ(
      run("-- " + std::string(2'000'000, 'x') + "\nlocal s = ('y'):rep(1000000)\nerror('stop')\n"),
      "mathchan: error: scripts/x.lua:3: stop");
  EXPECT_EQ(exit_code_, 8);
}

TEST_F(ScriptBadInput, EmptyScriptPassesWithNothingReported) {
  EXPECT_EQ(run(""), "");
  EXPECT_EQ(exit_code_, 0);
  EXPECT_NE(out_.find("verdict: PASS"), std::string::npos) << out_;
}

TEST_F(ScriptBadInput, ChannelWithoutSamplesIsAllowed) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={}, values={}}\n"), "");
  EXPECT_EQ(exit_code_, 0);
}

TEST_F(ScriptBadInput, ChannelWithConstantTime) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={5, 5, 5}, values={1, 2, 3}}\n"),
            "mathchan: error: scripts/x.lua:1: time of channel 'c': time must increase strictly, "
            "but sample 1 (5 s) is not after sample 0 (5 s); remove duplicated rows or split the "
            "log at backward jumps");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, ChannelWithNanTime) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={0, 0/0, 2}, values={1, 2, 3}}\n"),
            "mathchan: error: scripts/x.lua:1: time of channel 'c': time at sample 1 is not a "
            "finite number");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, ChannelWithInfiniteTime) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={0, 1, math.huge}, values={1, 2, 3}}\n"),
            "mathchan: error: scripts/x.lua:1: time of channel 'c': time at sample 2 is not a "
            "finite number");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, ValuesAndTimeOfDifferentLengths) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={0, 1, 2}, values={1, 2}}\n"),
            "mathchan: error: scripts/x.lua:1: channel 'c' has 2 values but its time base has 3 "
            "samples; every value needs a time");
  EXPECT_NE(exit_code_, 0);
}

TEST_F(ScriptBadInput, TextAmongTheValues) {
  EXPECT_EQ(run("mathchan.channel{name='c', time={0, 1}, values={1, 'two'}}\n"),
            "mathchan: error: scripts/x.lua:1: 'values' must hold only numbers; element 2 is a "
            "string");
  EXPECT_EQ(exit_code_, 8);
}

TEST_F(ScriptBadInput, AllNanChannelHasNoStatistics) {
  EXPECT_EQ(run("local c = mathchan.channel{name='c', time={0, 1, 2}, values={0/0, 0/0, 0/0}}\n"
                "print(c:max())\n"),
            "mathchan: error: scripts/x.lua:2: channel 'c' has no finite samples in the window; "
            "choose a window with data");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, StatisticsOverAWindowInsideAGap) {
  EXPECT_EQ(run("local c = mathchan.channel{name='c', time={0, 1, 10, 11}, values={1, 2, 3, 4}}\n"
                "print(c:mean({from = 3, to = 7}))\n"),
            "mathchan: error: scripts/x.lua:2: no samples of channel 'c' between 3 s and 7 s; "
            "choose a window inside 0.000 to 11.000 s");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, MisspelledOperatorNamesTheNearest) {
  EXPECT_EQ(run(std::string(kRamp) + "mathchan.apply('derivativ', c)\n"),
            "mathchan: error: scripts/x.lua:3: unknown operator 'derivativ' (did you mean "
            "'derivative'?); 'mathchan operators' lists them all");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, OperatorParameterOfTheWrongType) {
  EXPECT_EQ(run(std::string(kRamp) + "mathchan.apply('lowpass', c, {cutoff = 'fast'})\n"),
            "mathchan: error: scripts/x.lua:3: operator 'lowpass': parameter 'cutoff' must be a "
            "number, got 'fast'");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, OperatorParameterWithAUnitIsRefused) {
  EXPECT_EQ(run(std::string(kRamp) + "mathchan.apply('lowpass', c, {cutoff = '2 s'})\n"),
            "mathchan: error: scripts/x.lua:3: operator 'lowpass': parameter 'cutoff' must be a "
            "number, got '2 s'");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, NegativeCutoffIsRefused) {
  EXPECT_EQ(run(std::string(kRamp) + "mathchan.apply('lowpass', c, {cutoff = -1})\n"),
            "mathchan: error: scripts/x.lua:3: operator 'lowpass': set parameter 'cutoff' to the "
            "cutoff frequency in Hz (above 0); got -1");
  EXPECT_EQ(exit_code_, 6);
}

TEST_F(ScriptBadInput, ScriptParameterGivenInAnotherUnit) {
  EXPECT_EQ(run("local p = mathchan.params{{name = 'radius', default = 40, unit = 'm'}}\n",
                {"--set", "radius=40km"}),
            "mathchan: error: scripts/x.lua:1: parameter 'radius' (--set) must be a number in m, "
            "got '40km'");
  EXPECT_EQ(exit_code_, 2);
}

TEST_F(ScriptBadInput, ScriptParameterNanIsRefused) {
  EXPECT_EQ(run("local p = mathchan.params{{name = 'radius', default = 40, unit = 'm'}}\n",
                {"--set", "radius=nan"}),
            "mathchan: error: scripts/x.lua:1: parameter 'radius' (--set) must be a number in m, "
            "got 'nan'");
  EXPECT_EQ(exit_code_, 2);
}

TEST_F(ScriptBadInput, OpeningALogThatWasNotGiven) {
  EXPECT_EQ(
      run("mathchan.open(1)\n"),
      "mathchan: error: scripts/x.lua:1: the script asks for log 1 but 0 log(s) were named on "
      "the command line; run it as 'mathchan run " +
          dir_ + "/x.lua LOG...'");
  EXPECT_EQ(exit_code_, 2);
}
