#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "mathchan/simulator.hpp"
#include "signal/register_signal.hpp"
#include "support/test_paths.hpp"

using mathchan::ParamValue;
using mathchan::ScriptReport;

namespace {

struct R79Case {
  std::string direction;
  double growth;
  bool passes;
};

std::string case_name(const ::testing::TestParamInfo<R79Case>& info) {
  return info.param.direction + (info.param.growth < 0.7 ? "Pass" : "Fail");
}

class EceR79Script : public ::testing::TestWithParam<R79Case> {};

double value_of(const ScriptReport& report, const std::string& name) {
  for (const auto& v : report.values) {
    if (v.name == name) return v.value;
  }
  ADD_FAILURE() << "no value '" << name << "'";
  return std::nan("");
}

// The shipped script on a simulated UN R79 run (a trailer GPS/IMU with dual antenna, default
// sensor noise) against the simulator's exact corner radii.
TEST_P(EceR79Script, VerdictAndGrowthMatchTheSimulatorTruth) {
  const R79Case c = GetParam();
  const std::map<std::string, ParamValue, std::less<>> params{
      {"direction", c.direction}, {"growth", c.growth}, {"seed", 7.0}};
  const mathchan::SimulationResult sim = mathchan::simulate("un_r79_trailer", params);
  mathchan::Registry registry;
  mathchan::register_signal(registry);
  mathchan::ScriptOptions options;
  options.logs = {"simulated.vbo"};
  options.open_log = [&](const std::string&) { return sim.log; };
  const ScriptReport report = mathchan::run_script(
      mathchan::test::source_dir() + "/scripts/ece_r79_trailer_circle.lua", registry, options);
  EXPECT_NEAR(value_of(report, "R5"), sim.summary.at("R5").value, 0.05);
  EXPECT_NEAR(value_of(report, "R25"), sim.summary.at("R25").value, 0.05);
  EXPECT_NEAR(value_of(report, "delta_R"), sim.summary.at("R25_minus_R5").value, 0.05);
  ASSERT_EQ(report.checks.size(), 1u);
  EXPECT_EQ(report.checks[0].clause, "UN R79 6.3.2");
  EXPECT_EQ(report.checks[0].limit, 0.7);
  EXPECT_EQ(report.passed(), c.passes);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, EceR79Script,
                         ::testing::Values(R79Case{"left", 0.55, true},
                                           R79Case{"left", 0.85, false},
                                           R79Case{"right", 0.55, true},
                                           R79Case{"right", 0.85, false}),
                         case_name);

}  // namespace
