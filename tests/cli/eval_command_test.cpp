#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "channels/circle_log.hpp"
#include "mathchan/log_io.hpp"
#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;

namespace {

std::string channel_file(const std::string& name) {
  return mathchan::test::source_dir() + "/channels/" + name;
}

// A clockwise circle written as a .vbo by the engine's own writer.
struct CircleFile {
  mathchan::test::CircleLog circle;
  std::string dir;
  std::string path;
};

CircleFile circle_file() {
  CircleFile f{mathchan::test::circle_log(true, 10.764, 18.7 / 3.6, 2.5, 3.8, 1.2, 500),
               mathchan::test::make_temp_dir(), ""};
  f.path = f.dir + "/circle.vbo";
  mathchan::write_log(f.circle.log, f.path);
  return f;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(EvalCommand, WritesTheAppNoteChannelsIntoAVbo) {
  const auto f = circle_file();
  const std::string out = f.dir + "/out.vbo";
  const auto r = run_cli({"eval", f.path, "-c", channel_file("racelogic_radius_of_turn.ch"),
                          "--const", "c=3.98497", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = mathchan::read_log(out);
  const auto radius_a = result.at("radius_a");
  ASSERT_EQ(radius_a->size(), f.circle.truth.size());
  for (std::size_t i = 0; i < radius_a->size(); ++i) {
    // the .vbo keeps a few decimals: agreement within the constants' 0.28 % plus rounding
    ASSERT_NEAR((*radius_a)[i] / f.circle.truth[i] - 1.0, 0.0023, 0.001) << i;
  }
  EXPECT_THAT(read_text(out),
              HasSubstr("mathchan: radius_a [m] = SQRT((c^2)+(YY^2)-2*c*YY*cos(YX))"));
}

TEST(EvalCommand, OnlyEvaluatesTheRequestedChannelsAndWritesCsv) {
  const auto f = circle_file();
  const std::string out = f.dir + "/out.csv";
  const auto r = run_cli({"eval", f.path, "-c", channel_file("racelogic_radius_of_turn.ch"),
                          "--only", "radius_b", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = mathchan::read_log(out);
  EXPECT_TRUE(result.contains("radius_b"));
  EXPECT_FALSE(result.contains("radius_a"));
  EXPECT_NEAR((*result.at("radius_b"))[10], 10.764 * 1.00278, 0.01);
}

TEST(EvalCommand, JsonSummaryWithoutOutput) {
  const auto f = circle_file();
  const auto r = run_cli({"eval", f.path, "-c", channel_file("racelogic_radius_of_turn.ch"),
                          "--only", "radius_b", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto list = nlohmann::json::parse(r.out);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "radius_b");
  EXPECT_EQ(list[0]["unit"], "m");
  EXPECT_EQ(list[0]["samples"], 500);
  EXPECT_NEAR(list[0]["mean"].get<double>(), 10.794, 0.01);
  EXPECT_EQ(list[0]["attributes"]["dialect"], "vbox");
}

TEST(EvalCommand, UnitProblemWarnsAndStrictFails) {
  const auto f = circle_file();
  const std::string file = f.dir + "/bad.ch";
  std::ofstream(file) << "channel bad = velocity + YawRate\n";
  const auto warn = run_cli({"eval", f.path, "-c", file});
  EXPECT_EQ(warn.exit_code, 0) << warn.err;
  EXPECT_THAT(warn.err, HasSubstr("warning: "));
  EXPECT_THAT(warn.err, HasSubstr("adding 'velocity' (length/time) and 'YawRate' (angle/time)"));
  const auto strict = run_cli({"eval", f.path, "-c", file, "--strict"});
  EXPECT_EQ(strict.exit_code, 5);
  EXPECT_THAT(strict.err, HasSubstr("(an error because of --strict)"));
}

TEST(EvalCommand, UnknownChannelPointsAtTheDefinition) {
  const auto f = circle_file();
  const std::string file = f.dir + "/typo.ch";
  std::ofstream(file) << "channel v = velocty * 2\n";
  const auto r = run_cli({"eval", f.path, "-c", file});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err,
              HasSubstr("typo.ch:1:13: unknown channel 'velocty' (did you mean 'velocity'?)"));
}

TEST(EvalCommand, RefusesToOverwriteTheInput) {
  const auto f = circle_file();
  const auto r =
      run_cli({"eval", f.path, "-c", channel_file("racelogic_radius_of_turn.ch"), "-o", f.path});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_THAT(r.err, HasSubstr("it is one of the inputs"));
}

TEST(EvalCommand, BothShippedRadiusFilesTogetherShareThePointOfInterest) {
  const auto f = circle_file();
  auto mean_of = [&](const std::vector<std::string>& extra, const std::string& channel) {
    std::vector<std::string> args{"eval",  f.path,
                                  "-c",    channel_file("racelogic_radius_of_turn.ch"),
                                  "-c",    channel_file("radius_of_turn.ch"),
                                  "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const auto& c : nlohmann::json::parse(r.out)) {
      if (c["name"] == channel) return c["mean"].get<double>();
    }
    ADD_FAILURE() << channel << " not evaluated";
    return 0.0;
  };
  // The app note's radius a and the exact radius at the same point agree within the 0.28 %
  // the app note's constants cost (the circle is clockwise, as the verbatim form needs), and
  // one --const moves the point for both files.
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{},
        std::vector<std::string>{"--const", "dx=1.5", "--const", "c=1.921"}}) {
    const double app_note = mean_of(extra, "radius_a");
    const double exact = std::fabs(mean_of(extra, "radius_poi"));
    EXPECT_NEAR(app_note / exact, 1.0028, 0.002) << (extra.empty() ? "defaults" : "moved");
  }
  EXPECT_GT(std::fabs(mean_of({}, "radius_poi") - mean_of({"--const", "dx=1.5"}, "radius_poi")),
            0.1);
}

TEST(GraphCommand, WithALogResolvesItsChannels) {
  const auto f = circle_file();
  const auto r = run_cli({"graph", f.path, "-c", channel_file("racelogic_radius_of_turn.ch")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("radius_b  (channel)  <- velocity, YawRate"));
  // The log's channels are the input nodes, labelled with their units.
  const auto json =
      run_cli({"graph", f.path, "-c", channel_file("racelogic_radius_of_turn.ch"), "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  std::map<std::string, std::string> labels;
  for (const auto& node : nlohmann::json::parse(json.out)) {
    if (node["kind"] == "input") labels[node["id"]] = node["label"];
  }
  EXPECT_EQ(labels["velocity"], "km/h");
  EXPECT_EQ(labels["YawRate"], "deg/s");
}

TEST(GraphCommand, WithALogAnUnknownChannelIsAnError) {
  const auto f = circle_file();
  const std::string file = f.dir + "/typo.ch";
  std::ofstream(file) << "channel v = velocty * 2\n";
  // Without a log the name can only be taken as an input channel.
  const auto alone = run_cli({"graph", "-c", file});
  EXPECT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_THAT(alone.out, HasSubstr("v  (channel)  <- velocty"));
  const auto r = run_cli({"graph", f.path, "-c", file});
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.err,
              HasSubstr("typo.ch:1:13: unknown channel 'velocty' (did you mean 'velocity'?)"));
}
