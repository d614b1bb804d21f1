#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;

namespace {

std::string channel_file(const std::string& name) {
  return mathchan::test::source_dir() + "/channels/" + name;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = mathchan::test::make_temp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(GraphCommand, ListsTheDefinitionsAndTheirInputs) {
  const auto r = run_cli({"graph", "-c", channel_file("racelogic_radius_of_turn.ch")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("angle_A  (channel)  <- True_Head, heading"));
  EXPECT_THAT(r.out, HasSubstr("radius_a  (channel)  <- radius_b, angle_A"));
}

TEST(GraphCommand, DotHasAnOperatorNodePerCall) {
  const auto r = run_cli({"graph", "-c", channel_file("racelogic_radius_of_turn.ch"), "--dot"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("digraph mathchan {"));
  EXPECT_THAT(r.out, HasSubstr("\"radius_b\" -> \"radius_a\";"));
}

TEST(GraphCommand, JsonListsNodes) {
  const std::string file = write_temp("d.ch", "channel turn[deg/s] = -(derivative(heading))\n");
  const auto r = run_cli({"graph", "-c", file, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto nodes = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& node : nodes) {
    if (node["id"] == "turn/derivative#1") {
      found = true;
      EXPECT_EQ(node["kind"], "operator");
      EXPECT_EQ(node["inputs"], nlohmann::json::array({"heading"}));
    }
  }
  EXPECT_TRUE(found) << r.out;
}

TEST(GraphCommand, CycleIsAGraphErrorWithThePlace) {
  const std::string file = write_temp("c.ch", "channel a = b + 1\nchannel b = a * 2\n");
  const auto r = run_cli({"graph", "-c", file});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err, HasSubstr("c.ch:1:1: channel definitions form a cycle: a -> b -> a"));
}

TEST(GraphCommand, BadFormulaIsAnExpressionErrorWithTheColumn) {
  const std::string file = write_temp("e.ch", "channel a = sqrt(x +* 2)\n");
  const auto r = run_cli({"graph", "-c", file});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_THAT(r.err, HasSubstr("e.ch:1:21: unexpected operator \"*\""));
}

TEST(GraphCommand, UnknownConstOverrideIsAGraphError) {
  const auto r =
      run_cli({"graph", "-c", channel_file("racelogic_radius_of_turn.ch"), "--const", "dz=1"});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err, HasSubstr("unknown constant 'dz' in --const (did you mean"));
  const auto bad =
      run_cli({"graph", "-c", channel_file("racelogic_radius_of_turn.ch"), "--const", "dx"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--const 'dx' is not name=value"));
}
