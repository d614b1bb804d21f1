#include "mathchan/graph.hpp"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "signal/register_signal.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::ChannelPtr;
using mathchan::Dataset;
using mathchan::Graph;
using mathchan::GraphError;
using mathchan::GraphOptions;
using mathchan::Operator;
using mathchan::OperatorArgs;
using mathchan::OperatorResult;
using mathchan::parse_channel_file;
using mathchan::Registry;
using mathchan::TimeBase;
using ::testing::HasSubstr;

namespace {

constexpr std::size_t kSamples = 50;

ChannelInfo info(const std::string& name, const std::string& unit) {
  ChannelInfo out;
  out.name = name;
  out.unit = unit;
  return out;
}

// speed 36 km/h, yaw rate 18 deg/s, heading rising 2 deg per sample at 10 Hz (20 deg/s).
Dataset make_log() {
  const auto time = TimeBase::uniform(kSamples, 10.0);
  Dataset log;
  std::vector<double> speed(kSamples, 36.0);
  std::vector<double> yaw(kSamples, 18.0);
  std::vector<double> heading(kSamples);
  for (std::size_t i = 0; i < kSamples; ++i) heading[i] = 2.0 * static_cast<double>(i);
  log.add(Channel::create(info("speed", "km/h"), time, speed));
  log.add(Channel::create(info("yaw", "deg/s"), time, yaw));
  log.add(Channel::create(info("heading", "deg"), time, heading));
  return log;
}

// A test double with an optional second input and two parameters, to test how calls inside
// expressions map to inputs and parameters: out = (x + (y or 0)) * factor + offset.
Operator scale_operator() {
  mathchan::OperatorInfo meta;
  meta.name = "scale";
  meta.group = "test";
  meta.summary = "Scale a channel";
  meta.inputs = {{"x", "", "input", false}, {"y", "", "optional addend", true}};
  meta.params = {{"factor", "", 1.0, "factor"}, {"offset", "", 0.0, "offset"}};
  return {
      meta, [](const OperatorArgs& args) {
        const ChannelPtr& x = args.inputs.at(0);
        const ChannelPtr& y = args.inputs.at(1);
        std::vector<double> v(x->values().begin(), x->values().end());
        for (std::size_t i = 0; i < v.size(); ++i) {
          v[i] = (v[i] + (y ? (*y)[i] : 0.0)) * args.params.number("factor") +
                 args.params.number("offset");
        }
        return OperatorResult{{Channel::create(info("scaled", x->unit()), x->time_base(), v)}, {}};
      }};
}

struct Fixture {
  Registry registry;
  Fixture() {
    mathchan::register_signal(registry);
    registry.add(scale_operator());
  }
  Graph graph(const std::string& text, GraphOptions options = {}) {
    return Graph(registry, make_log(), {parse_channel_file(text, "set.ch")}, std::move(options));
  }
};

std::string graph_error(const std::string& text, GraphOptions options = {}) {
  Fixture f;
  try {
    (void)f.graph(text, std::move(options));
  } catch (const mathchan::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

}  // namespace

TEST(Graph, EvaluatesDefinitionsInDependencyOrder) {
  Fixture f;
  auto g = f.graph(
      "channel radius[m] = v / yaw[rad/s]\n"
      "channel v[m/s] = speed[m/s]\n");
  const ChannelPtr radius = g.channel("radius");
  ASSERT_EQ(radius->size(), kSamples);
  EXPECT_NEAR((*radius)[7], 10.0 / (18.0 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_EQ(radius->unit(), "m");
  EXPECT_TRUE(radius->aligned_with(*g.inputs().at("speed")));
  EXPECT_TRUE(g.warnings().empty());
}

TEST(Graph, EvaluatesOnlyWhatTheOutputsNeed) {
  Fixture f;
  auto g = f.graph(
      "channel a = speed * 2\n"
      "channel b = a + 1\n"
      "channel c = yaw * 3\n");
  const Dataset out = g.evaluate({"b"});
  EXPECT_EQ(g.evaluations(), 2u);
  EXPECT_TRUE(out.contains("b"));
  EXPECT_FALSE(out.contains("c"));
  EXPECT_TRUE(out.contains("speed"));
  EXPECT_EQ((*out.at("b"))[0], 73.0);
}

TEST(Graph, ChangingADefinitionRecomputesOnlyItsDependents) {
  Fixture f;
  auto g = f.graph(
      "channel a = speed * 2\n"
      "channel b = a + 1\n"
      "channel c = yaw * 3\n");
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 3u);
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 3u);  // nothing changed
  g.set_definition("a", "speed * 4");
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 5u);  // a and b
  EXPECT_EQ((*g.channel("b"))[0], 145.0);
  g.set_definition("c", "yaw * 5");
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 6u);  // c only
}

TEST(Graph, ChangingAnInputRecomputesOnlyItsDependents) {
  Fixture f;
  auto g = f.graph(
      "channel a = speed * 2\n"
      "channel b = a + 1\n"
      "channel c = yaw * 3\n");
  (void)g.evaluate();
  const auto& old = g.inputs().at("yaw");
  g.set_input(
      Channel::create(info("yaw", "deg/s"), old->time_base(), std::vector<double>(kSamples, 1.0)));
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 4u);
  EXPECT_EQ((*g.channel("c"))[0], 3.0);
}

TEST(Graph, ChangingAConstantRecomputesOnlyItsUsers) {
  Fixture f;
  auto g = f.graph(
      "const k = 2\n"
      "channel a = speed * k\n"
      "channel b = a + 1\n"
      "channel c = yaw * 3\n"
      "channel d = scale(yaw, k)\n");
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 5u);  // a, b, c, d and d's operator node
  g.set_constant("k", 3.0);
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 9u);  // a, b, d's operator node, d
  EXPECT_EQ((*g.channel("a"))[0], 108.0);
  EXPECT_EQ((*g.channel("d"))[0], 54.0);
}

TEST(Graph, ComputesAnOperatorCallSharedBySeveralChannelsOnce) {
  Fixture f;
  auto g = f.graph(
      "channel turn = derivative(unwrap(heading))\n"
      "channel turn2 = derivative(unwrap(heading)) * 2\n"
      "channel other = derivative(unwrap(heading * 2))\n");
  (void)g.evaluate();
  // turn: unwrap, the argument expression "unwrap(heading)", derivative and the channel; turn2
  // reuses all three and adds only itself (it would be 4 without sharing); other has its own
  // "heading * 2", unwrap, argument expression, derivative and itself.
  EXPECT_EQ(g.evaluations(), 4u + 1u + 5u);
  EXPECT_NEAR((*g.channel("turn"))[10], 20.0, 1e-12);  // 2 deg per sample at 10 Hz
  EXPECT_NEAR((*g.channel("turn2"))[10], 40.0, 1e-12);
  EXPECT_NEAR((*g.channel("other"))[10], 40.0, 1e-12);
  EXPECT_EQ(g.channel("turn")->name(), "turn");
  EXPECT_EQ(g.channel("turn2")->name(), "turn2");
}

TEST(Graph, ChainAcrossAnOperatorCallOnBothPaths) {
  Fixture f;
  const std::string text =
      "channel a = heading * 2\n"        // rises 4 deg per sample: 40 deg/s
      "channel b = derivative(a) + a\n"  // reads a computed value through an operator
      "channel c = b - a\n";
  for (const auto path :
       {mathchan::EvaluationPath::kBlockKernels, mathchan::EvaluationPath::kMuparser}) {
    GraphOptions options;
    options.path = path;
    auto g = f.graph(text, options);
    const Dataset out = g.evaluate({"c", "a"});
    EXPECT_EQ(g.evaluations(), 4u);  // a, derivative, b, c
    for (std::size_t i = 0; i < kSamples; ++i) {
      EXPECT_EQ((*out.at("a"))[i], 4.0 * static_cast<double>(i));
      EXPECT_NEAR((*out.at("c"))[i], 40.0, 1e-9);
    }
    EXPECT_EQ(out.at("c")->name(), "c");
  }
}

TEST(Graph, IdenticalArgumentsOfOneCallAreComputedOnce) {
  Fixture f;
  auto g = f.graph("channel p = scale(speed * 2, speed * 2)\n");
  EXPECT_EQ((*g.channel("p"))[3], 144.0);  // (72 + 72) * 1
  EXPECT_EQ(g.evaluations(), 3u);          // one "speed * 2", the call and p
}

TEST(Graph, ChannelsOnTwoTimeBasesInOneEvaluation) {
  Fixture f;
  Dataset log = make_log();
  std::vector<double> slow(5);
  for (std::size_t i = 0; i < slow.size(); ++i) slow[i] = static_cast<double>(i);
  log.add(Channel::create(info("slow", "m"), TimeBase::uniform(5, 1.0), slow));
  Graph g(f.registry, log,
          {parse_channel_file("channel a = speed * 2\n"
                              "channel s = slow + 1\n"
                              "channel b = a + 1\n",
                              "set.ch")});
  const Dataset out = g.evaluate({"b", "s"});
  ASSERT_EQ(out.at("b")->size(), kSamples);
  ASSERT_EQ(out.at("s")->size(), 5u);
  EXPECT_EQ((*out.at("b"))[7], 73.0);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ((*out.at("s"))[i], static_cast<double>(i) + 1);
  EXPECT_EQ(g.evaluations(), 3u);
}

TEST(Graph, AFailedEvaluationLeavesNothingPlannedBehind) {
  Fixture f;
  Dataset log = make_log();
  log.add(
      Channel::create(info("slow", "m"), TimeBase::uniform(5, 1.0), std::vector<double>(5, 1.0)));
  Graph g(f.registry, log,
          {parse_channel_file("channel a = speed * 2\n"
                              "channel bad = speed + slow\n"
                              "channel c = heading * 3\n",
                              "set.ch")});
  // a is planned, then bad fails its time-base check before anything is computed.
  EXPECT_THROW((void)g.evaluate({"a", "bad"}), GraphError);
  EXPECT_EQ(g.evaluations(), 0u);
  const Dataset out = g.evaluate({"c"});
  EXPECT_EQ((*out.at("c"))[5], 30.0);
  EXPECT_EQ(g.evaluations(), 1u);  // c only: nothing of the failed evaluation is computed
}

TEST(Graph, SharedCallsAreRecomputedWhenTheirInputChanges) {
  Fixture f;
  auto g = f.graph(
      "channel a = scale(yaw, factor=2)\n"
      "channel b = scale(yaw, factor=2) + 1\n"
      "channel c = scale(yaw, factor=3)\n");
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 2u + 3u);  // two distinct calls, three channels
  const auto& old = g.inputs().at("yaw");
  g.set_input(
      Channel::create(info("yaw", "deg/s"), old->time_base(), std::vector<double>(kSamples, 1.0)));
  (void)g.evaluate();
  EXPECT_EQ(g.evaluations(), 10u);
  EXPECT_EQ((*g.channel("a"))[0], 2.0);
  EXPECT_EQ((*g.channel("b"))[0], 3.0);
  EXPECT_EQ((*g.channel("c"))[0], 3.0);
}

TEST(Graph, ConstOverridesReplaceFileConstants) {
  Fixture f;
  GraphOptions options;
  options.constants = {{"k", 10.0}};
  auto g = f.graph("const k = 2\nchannel a = speed * k\n", options);
  EXPECT_EQ((*g.channel("a"))[0], 360.0);
  EXPECT_EQ(g.channel("a")->info().attributes.at("parameters"), "k=10");
}

TEST(Graph, FilesThatAgreeOnAConstantShareIt) {
  Fixture f;
  const auto one = parse_channel_file("const dx[m] = 2\nchannel a = speed + dx\n", "one.ch");
  const auto two = parse_channel_file("const dx[m] = 2\nchannel b = yaw * dx\n", "two.ch");
  GraphOptions options;
  options.constants["dx"] = 3.0;
  Graph g(f.registry, make_log(), {one, two}, options);
  EXPECT_EQ((*g.channel("a"))[0], 39.0);  // 36 + 3
  EXPECT_EQ((*g.channel("b"))[0], 54.0);  // 18 * 3
  const auto other = parse_channel_file("const dx[m] = 2.5\nchannel b = yaw * dx\n", "two.ch");
  try {
    Graph bad(f.registry, make_log(), {one, other});
    ADD_FAILURE() << "no error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("two.ch:1:1: constant 'dx' is defined twice with different "
                                    "values: 2.5 m here and 2 m at one.ch:1:1; give both the "
                                    "same value, or rename one"));
  }
  const auto unit = parse_channel_file("const dx[km] = 2\nchannel b = yaw * dx\n", "two.ch");
  EXPECT_THROW(Graph(f.registry, make_log(), {one, unit}), GraphError);
}

TEST(Graph, UnknownConstOverrideNamesTheKnownOnes) {
  GraphOptions options;
  options.constants = {{"kk", 1.0}};
  EXPECT_THAT(graph_error("const k = 2\nchannel a = speed * k\n", options),
              HasSubstr("unknown constant 'kk' in --const (did you mean 'k'?); the channel files "
                        "define 'k'"));
}

TEST(Graph, CycleIsNamedInFull) {
  EXPECT_THAT(graph_error("channel a = b + 1\nchannel b = c * 2\nchannel c = a - speed\n"),
              HasSubstr("set.ch:1:1: channel definitions form a cycle: a -> b -> c -> a"));
}

TEST(Graph, UnknownNameSuggestsTheNearest) {
  EXPECT_THAT(graph_error("channel a = 2 * speeed\n"),
              HasSubstr("set.ch:1:17: unknown channel 'speeed' (did you mean 'speed'?)"));
}

TEST(Graph, DuplicateDefinitionNamesBothPlaces) {
  EXPECT_THAT(
      graph_error("channel a = speed\n\nchannel a = yaw\n"),
      HasSubstr("set.ch:3:1: channel 'a' is defined twice: at set.ch:1:1 and at set.ch:3:1"));
}

TEST(Graph, DefinitionMayNotShadowALogChannel) {
  EXPECT_THAT(graph_error("channel speed = yaw\n"),
              HasSubstr("set.ch:1:1: channel 'speed' is already in the log"));
}

TEST(Graph, TimeBaseMismatchSaysHowToFix) {
  Fixture f;
  Dataset log = make_log();
  log.add(
      Channel::create(info("slow", "m"), TimeBase::uniform(5, 1.0), std::vector<double>(5, 1.0)));
  Graph g(f.registry, log, {parse_channel_file("channel a = speed + slow\n", "set.ch")});
  try {
    (void)g.channel("a");
    ADD_FAILURE() << "no error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("set.ch:1:13: channel 'a' reads channels on different time "
                                    "bases: 'speed' (50 samples at 10 Hz) and 'slow' (5 samples "
                                    "at 1 Hz); resample one onto the other first"));
  }
}

TEST(Graph, OperatorCallInsideAnExpressionIsItsOwnNode) {
  Fixture f;
  auto g = f.graph("channel turn[deg/s] = -(derivative(heading))\n");
  const ChannelPtr turn = g.channel("turn");
  for (std::size_t i = 0; i < kSamples; ++i) EXPECT_NEAR((*turn)[i], -20.0, 1e-9);
  bool found = false;
  for (const auto& node : g.nodes()) {
    if (node.id == "turn/derivative#1") {
      found = true;
      EXPECT_EQ(node.kind, mathchan::GraphNode::Kind::kOperator);
      EXPECT_EQ(node.children, std::vector<std::string>{"heading"});
    }
  }
  EXPECT_TRUE(found);
}

TEST(Graph, SubExpressionArgumentsBecomeNodes) {
  Fixture f;
  auto g = f.graph("channel r = derivative(heading * 3 + derivative(heading))\n");
  EXPECT_NEAR((*g.channel("r"))[10], 60.0, 1e-9);
  std::vector<std::string> ids;
  for (const auto& node : g.nodes()) ids.push_back(node.id);
  EXPECT_THAT(ids, ::testing::Contains("r/derivative#1.x"));
  EXPECT_THAT(ids, ::testing::Contains("r/derivative#1.x/derivative#1"));
}

TEST(Graph, ParametersByPositionAndByName) {
  Fixture f;
  auto g = f.graph(
      "const two = 2\n"
      "channel a = scale(speed, 2, 1)\n"
      "channel b = scale(speed, yaw, offset=-1, factor=two)\n"
      "channel c = scale(speed)\n");
  EXPECT_EQ((*g.channel("a"))[0], 73.0);
  EXPECT_EQ((*g.channel("b"))[0], 107.0);
  EXPECT_EQ((*g.channel("c"))[0], 36.0);
}

TEST(Graph, BadOperatorArgumentsPointAtTheArgument) {
  EXPECT_THAT(graph_error("channel a = scale(speed, factr=2)\n"),
              HasSubstr("set.ch:1:32: operator 'scale' has no parameter 'factr' (did you mean "
                        "'factor'?)"));
  EXPECT_THAT(graph_error("channel a = scale(speed, 1, 2, 3)\n"),
              HasSubstr("set.ch:1:32: too many arguments for operator 'scale'"));
  EXPECT_THAT(graph_error("channel a = scale(speed, factor=fast)\n"),
              HasSubstr("set.ch:1:33: parameter 'factor' of operator 'scale' must be a number"));
  EXPECT_THAT(graph_error("channel a = 1 + scale(2)\n"),
              HasSubstr("set.ch:1:17: operator 'scale' needs the input(s) 'x', got 0"));
}

TEST(Graph, UnitProblemsWarnAndAreErrorsWhenStrict) {
  Fixture f;
  auto g = f.graph("channel bad = speed + yaw\n");
  (void)g.channel("bad");
  ASSERT_EQ(g.warnings().size(), 1u);
  EXPECT_THAT(g.warnings()[0], HasSubstr("set.ch:1:15: adding 'speed' (length/time) and 'yaw' "
                                         "(angle/time)"));
  GraphOptions strict;
  strict.strict = true;
  auto s = f.graph("channel bad = speed + yaw\n", strict);
  try {
    (void)s.channel("bad");
    ADD_FAILURE() << "no error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("(an error because of --strict)"));
  }
}

TEST(Graph, WrongDeclaredUnitWarns) {
  Fixture f;
  auto g = f.graph("channel radius[m/s] = speed[m/s] / yaw[rad/s]\n");
  (void)g.channel("radius");
  ASSERT_EQ(g.warnings().size(), 1u);
  EXPECT_THAT(g.warnings()[0], HasSubstr("set.ch:1:1: channel 'radius' declares 'm/s' "
                                         "(length/time) but its formula gives length"));
}

TEST(Graph, DerivedChannelsCarryProvenance) {
  Fixture f;
  auto g = f.graph(
      "const k = 2\n"
      "channel a[km/h] = speed * k\n"
      "  description: twice the speed\n"
      "channel b = derivative(a) + yaw + scale(heading, factor=3)\n");
  const auto a = g.channel("a");
  EXPECT_EQ(a->info().description, "twice the speed");
  EXPECT_EQ(a->info().attributes.at("definition"), "speed * k");
  EXPECT_EQ(a->info().attributes.at("inputs"), "speed");
  EXPECT_EQ(a->info().attributes.at("parameters"), "k=2");
  EXPECT_EQ(a->info().attributes.at("file"), "set.ch:2:1");
  EXPECT_EQ(a->info().attributes.at("dialect"), "standard");
  const auto b = g.channel("b");
  EXPECT_EQ(b->info().attributes.at("inputs"), "yaw, a, heading");
  EXPECT_EQ(b->info().attributes.at("parameters"), "scale.factor=3");
}

TEST(Graph, VboxDialectWithAliases) {
  Fixture f;
  auto g = f.graph(
      "dialect vbox\n"
      "alias C = speed\n"
      "alias YQ = yaw\n"
      "channel r[m] = ((C*0.2777)/(YQ*0.0174))\n"
      "channel s = SIN(30) * yq\n");
  EXPECT_NEAR((*g.channel("r"))[0], 36.0 * 0.2777 / (18.0 * 0.0174), 1e-12);
  EXPECT_NEAR((*g.channel("s"))[0], 9.0, 1e-12);
  EXPECT_TRUE(g.warnings().empty()) << g.warnings().front();
}

TEST(Graph, BothEvaluationPathsAgree) {
  Fixture f;
  const std::string text =
      "channel a = sqrt(speed^2 + 3*yaw) * cos(rad(heading)) - min(speed, 4)\n";
  GraphOptions slow;
  slow.path = mathchan::EvaluationPath::kMuparser;
  GraphOptions fast;
  fast.path = mathchan::EvaluationPath::kBlockKernels;
  auto gs = f.graph(text, slow);
  auto gf = f.graph(text, fast);
  const auto a = gs.channel("a");
  const auto b = gf.channel("a");
  for (std::size_t i = 0; i < kSamples; ++i)
    EXPECT_NEAR((*a)[i], (*b)[i], 1e-12 * std::fabs((*a)[i]));
}

TEST(Graph, DotListsNodesAndEdges) {
  Fixture f;
  auto g = f.graph("channel v[m/s] = speed[m/s]\nchannel t = -(derivative(heading)) + v\n");
  const std::string dot = g.dot();
  EXPECT_THAT(dot, HasSubstr("digraph mathchan {"));
  EXPECT_THAT(dot, HasSubstr("\"speed\" -> \"speed[m/s]\";"));
  EXPECT_THAT(dot, HasSubstr("\"speed[m/s]\" -> \"v\";"));
  EXPECT_THAT(dot, HasSubstr("\"heading\" -> \"t/derivative#1\";"));
  EXPECT_THAT(dot, HasSubstr("\"t/derivative#1\" -> \"t\";"));
  EXPECT_THAT(dot, HasSubstr("shape=hexagon"));
}

TEST(Graph, UnknownOutputSuggestsDefinitions) {
  Fixture f;
  auto g = f.graph("channel radius = speed\n");
  try {
    (void)g.evaluate({"radus"});
    ADD_FAILURE() << "no error";
  } catch (const GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown output channel 'radus' (did you mean 'radius'?)"));
  }
}
