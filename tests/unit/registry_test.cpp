#include "mathchan/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::Operator;
using mathchan::OperatorArgs;
using mathchan::OperatorError;
using mathchan::OperatorResult;
using mathchan::Registry;
using mathchan::TimeBase;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {

// scale(x; factor) = factor * x, a real operator to exercise the registry.
Operator scale_operator(const std::string& name = "scale") {
  mathchan::OperatorInfo info;
  info.name = name;
  info.group = "test";
  info.summary = "Multiply a channel by a factor";
  info.inputs = {{"x", "", "input", false}};
  info.params = {{"factor", "", 2.0, "multiplier"}, {"label", "", std::string("scaled"), "name"}};
  return {info, [](const OperatorArgs& args) {
            const auto& x = args.inputs[0];
            std::vector<double> v(x->values().begin(), x->values().end());
            for (double& value : v) value *= args.params.number("factor");
            ChannelInfo out;
            out.name = args.params.text("label");
            return OperatorResult{{Channel::create(out, x->time_base(), v)}, {}};
          }};
}

mathchan::ChannelPtr ramp() {
  ChannelInfo i;
  i.name = "x";
  return Channel::create(i, TimeBase::uniform(3, 1.0), {1.0, 2.0, 3.0});
}

}  // namespace

TEST(Registry, CallsOperatorWithDefaults) {
  Registry r;
  r.add(scale_operator());
  const auto result = r.call("scale", {ramp()});
  ASSERT_EQ(result.channels.size(), 1u);
  EXPECT_THAT(result.channels[0]->values(), ElementsAre(2.0, 4.0, 6.0));
  EXPECT_EQ(result.channels[0]->name(), "scaled");
}

TEST(Registry, CallOverridesParameter) {
  Registry r;
  r.add(scale_operator());
  const auto result = r.call("scale", {ramp()}, {{"factor", -1.0}});
  EXPECT_THAT(result.channels[0]->values(), ElementsAre(-1.0, -2.0, -3.0));
}

TEST(Registry, RejectsDuplicateName) {
  Registry r;
  r.add(scale_operator());
  try {
    r.add(scale_operator());
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'scale' is already registered"));
  }
}

TEST(Registry, UnknownNameAnsweredWithNearest) {
  Registry r;
  r.add(scale_operator());
  r.add(scale_operator("scala"));
  r.add(scale_operator("derivative"));
  try {
    (void)r.at("scal");
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown operator 'scal' (did you mean 'scala', 'scale'?)"));
  }
}

TEST(Registry, UnknownParameterAnsweredWithNearest) {
  Registry r;
  r.add(scale_operator());
  try {
    (void)r.call("scale", {ramp()}, {{"factr", 3.0}});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("operator 'scale' has no parameter 'factr' (did you mean 'factor'?)"));
  }
}

TEST(Registry, RejectsParameterOfWrongType) {
  Registry r;
  r.add(scale_operator());
  try {
    (void)r.call("scale", {ramp()}, {{"factor", std::string("two")}});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter 'factor' must be a number, got 'two'"));
  }
}

TEST(Registry, RejectsWrongInputCount) {
  Registry r;
  r.add(scale_operator());
  try {
    (void)r.call("scale", {ramp(), ramp()});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'scale' takes 1 input channel, got 2"));
  }
}

TEST(Registry, RejectsParameterNamedTwice) {
  Operator op = scale_operator();
  op.info.params.push_back(op.info.params.front());
  Registry r;
  EXPECT_THROW(r.add(op), OperatorError);
}

TEST(Registry, NamesAreSorted) {
  Registry r;
  r.add(scale_operator("b"));
  r.add(scale_operator("a"));
  EXPECT_THAT(r.names(), ElementsAre("a", "b"));
}

TEST(Registry, MarkdownDocumentsEveryParameter) {
  Registry r;
  r.add(scale_operator());
  const std::string md = r.markdown();
  EXPECT_THAT(md, HasSubstr("### `scale`"));
  EXPECT_THAT(md, HasSubstr("Multiply a channel by a factor"));
  EXPECT_THAT(md, HasSubstr("| `factor` | - | `2` | multiplier |"));
  EXPECT_THAT(md, HasSubstr("| `label` | - | `scaled` | name |"));
}

namespace {
Operator identity_in_metres_per_second() {
  mathchan::OperatorInfo info;
  info.name = "same";
  info.summary = "Return the input in m/s";
  info.inputs = {{"v", "m/s", "speed", false}};
  return {info, [](const OperatorArgs& args) { return OperatorResult{{args.inputs[0]}, {}}; }};
}
mathchan::ChannelPtr speed(const std::string& unit) {
  ChannelInfo i;
  i.name = "velocity";
  i.unit = unit;
  return Channel::create(i, TimeBase::uniform(2, 1.0), {36.0, 72.0});
}
}  // namespace

TEST(Registry, ConvertsInputsToExpectedUnit) {
  Registry r;
  r.add(identity_in_metres_per_second());
  const auto out = r.call("same", {speed("km/h")}).channels[0];
  EXPECT_EQ(out->unit(), "m/s");
  EXPECT_NEAR((*out)[0], 10.0, 1e-12);
  EXPECT_NEAR((*out)[1], 20.0, 1e-12);
}

TEST(Registry, InputWithoutUnitIsTakenAsExpected) {
  Registry r;
  r.add(identity_in_metres_per_second());
  EXPECT_DOUBLE_EQ((*r.call("same", {speed("")}).channels[0])[0], 36.0);
}

TEST(Registry, IncompatibleInputUnitIsAnError) {
  Registry r;
  r.add(identity_in_metres_per_second());
  try {
    (void)r.call("same", {speed("deg/s")});
    FAIL() << "expected an error";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'same': input 'v' (channel 'velocity'): cannot "
                                    "convert 'deg/s' (angle/time) to 'm/s' (length/time)"));
  }
}
