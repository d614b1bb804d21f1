#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"
#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

constexpr const char* kGrowthScript = R"(-- Checks a growth against a limit.
-- Clause: UN R79 6.3.2 (demo).
local p = mathchan.params{
  {name = 'growth', default = 0.55, unit = 'm', description = 'measured growth'},
  {name = 'max_growth', default = 0.7, unit = 'm', description = 'largest allowed growth'},
}
print('checking')
mathchan.value('delta_R', p.growth, 'm', 'R25 - R5')
mathchan.check{name = 'delta_R', value = p.growth, limit = p.max_growth, unit = 'm',
               clause = 'UN R79 6.3.2'}
)";

class RunCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = mathchan::test::make_temp_dir();
    script_ = dir_ + "/growth.lua";
    std::ofstream(script_) << kGrowthScript;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
  std::string script_;
};

TEST_F(RunCommand, HelpWithAScriptPrintsItsHeaderAndParameters) {
  const auto r = run_cli({"run", script_, "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Checks a growth against a limit.\nClause: UN R79 6.3.2 (demo)."));
  EXPECT_THAT(r.out, HasSubstr("max_growth  largest allowed growth (number, m; default 0.7)"));
  EXPECT_THAT(r.out, Not(HasSubstr("checking")));
}

TEST_F(RunCommand, PassingCheckPrintsValuesChecksAndVerdict) {
  const auto r = run_cli({"run", script_});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("checking\n"));
  EXPECT_THAT(r.out, HasSubstr("delta_R  0.5500 m  R25 - R5"));
  EXPECT_THAT(r.out,
              HasSubstr("PASS  delta_R (UN R79 6.3.2): 0.5500 m <= 0.7000 m, margin 0.1500 m"));
  EXPECT_THAT(r.out, HasSubstr("verdict: PASS"));
}

TEST_F(RunCommand, FailingCheckExitsWithOne) {
  const auto r = run_cli({"run", script_, "--set", "growth=0.85"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("FAIL  delta_R (UN R79 6.3.2): 0.8500 m <= 0.7000 m, margin "
                               "-0.1500 m"));
  EXPECT_THAT(r.out, HasSubstr("verdict: FAIL"));
}

TEST_F(RunCommand, JsonToStdoutFollowsTheSchema) {
  const auto r = run_cli({"run", script_, "--set", "max_growth=0.5", "--json", "-"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("checking"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("script"), script_);
  EXPECT_EQ(j.at("inputs"), nlohmann::json::array());
  EXPECT_EQ(j.at("parameters").at("max_growth"), 0.5);
  EXPECT_EQ(j.at("values").at("delta_R").at("value"), 0.55);
  EXPECT_EQ(j.at("values").at("delta_R").at("unit"), "m");
  const auto& check = j.at("checks").at(0);
  EXPECT_EQ(check.at("name"), "delta_R");
  EXPECT_EQ(check.at("clause"), "UN R79 6.3.2");
  EXPECT_EQ(check.at("value"), 0.55);
  EXPECT_EQ(check.at("limit"), 0.5);
  EXPECT_EQ(check.at("unit"), "m");
  EXPECT_EQ(check.at("pass"), false);
  EXPECT_EQ(j.at("verdict"), "fail");
}

TEST_F(RunCommand, JsonToAFileIsWrittenBesideTheHumanOutput) {
  const std::string out = dir_ + "/result.json";
  const auto r = run_cli({"run", script_, "--json", out});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("verdict: PASS"));
  std::ifstream in(out);
  ASSERT_TRUE(in);
  EXPECT_EQ(nlohmann::json::parse(in).at("verdict"), "pass");
}

TEST_F(RunCommand, ReportIsAnHtmlPageWithTheChecksAndVerdict) {
  const std::string out = dir_ + "/report.html";
  const auto r = run_cli({"run", script_, "--set", "growth=0.85", "--report", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  std::ifstream in(out);
  ASSERT_TRUE(in);
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_THAT(html.str(), HasSubstr("<html"));
  EXPECT_THAT(html.str(), HasSubstr("\"verdict\":\"FAIL\""));
  EXPECT_THAT(html.str(), HasSubstr("\"name\":\"delta_R\""));
}

TEST_F(RunCommand, JsonOverTheScriptIsRefused) {
  const auto r = run_cli({"run", script_, "--json", script_});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_THAT(r.err, HasSubstr("it is one of the inputs"));
  std::ifstream in(script_);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), kGrowthScript);
}

TEST_F(RunCommand, EceR79ScriptGivesTheVerdictOnASimulatedVboLog) {
  for (const double growth : {0.55, 0.85}) {
    const auto sim = mathchan::simulate("un_r79_trailer", {{"growth", growth}, {"seed", 3.0}});
    const std::string log = dir_ + "/r79.vbo";
    mathchan::write_log(sim.log, log);
    const auto r =
        run_cli({"run", mathchan::test::source_dir() + "/scripts/ece_r79_trailer_circle.lua", log,
                 "--json", "-"});
    EXPECT_EQ(r.exit_code, growth < 0.7 ? 0 : 1) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j.at("values").at("delta_R").at("value").get<double>(),
                sim.summary.at("R25_minus_R5").value, 0.05);
    EXPECT_EQ(j.at("verdict"), growth < 0.7 ? "pass" : "fail");
  }
}

TEST_F(RunCommand, UnknownParameterIsAUsageError) {
  const auto r = run_cli({"run", script_, "--set", "max_grwth=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              HasSubstr("has no parameter 'max_grwth' (did you mean 'max_growth', 'growth'?)"));
}

TEST_F(RunCommand, MalformedSetIsAUsageError) {
  const auto r = run_cli({"run", script_, "--set", "max_growth"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--set 'max_growth' is not of the form key=value"));
}

TEST_F(RunCommand, MissingScriptIsAUsageError) {
  const auto r = run_cli({"run"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("run needs a SCRIPT"));
}

TEST_F(RunCommand, UnreadableScriptIsAnInputError) {
  const auto r = run_cli({"run", dir_ + "/none.lua"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("cannot open '" + dir_ + "/none.lua'"));
}

TEST_F(RunCommand, InstructionBudgetIsSetOnTheCommandLine) {
  const std::string loop = dir_ + "/loop.lua";
  std::ofstream(loop) << "local n = 0\nfor i = 1, 1e7 do n = n + i end\n";
  EXPECT_EQ(run_cli({"run", loop}).exit_code, 0);
  const auto r = run_cli({"run", loop, "--max-instructions", "100000"});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("scripts/loop.lua:2: the script exceeded its instruction budget "
                               "of 100000 instructions"));
}

TEST_F(RunCommand, MemoryLimitIsSetOnTheCommandLine) {
  const std::string bomb = dir_ + "/bomb.lua";
  std::ofstream(bomb) << "local t = {}\nfor i = 1, 2e5 do t[i] = string.rep('x', 100) .. i end\n";
  EXPECT_EQ(run_cli({"run", bomb}).exit_code, 0);
  const auto r = run_cli({"run", bomb, "--max-memory", "4"});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("the script exceeded its memory limit of 4 MiB"));
}

TEST_F(RunCommand, ScriptErrorIsReportedWithLineAndTraceback) {
  const std::string bad = dir_ + "/bad.lua";
  std::ofstream(bad) << "local x = nil\nprint(x.y)\n";
  const auto r = run_cli({"run", bad});
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_THAT(r.err, HasSubstr("mathchan: error: scripts/bad.lua:2: attempt to index a nil value "
                               "(local 'x')\n  stack traceback:"));
}

}  // namespace
