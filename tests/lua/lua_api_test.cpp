#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "signal/register_signal.hpp"
#include "support/test_paths.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::Dataset;
using mathchan::ExitCode;
using mathchan::Registry;
using mathchan::ScriptOptions;
using mathchan::ScriptReport;
using mathchan::TimeBase;
using ::testing::DoubleNear;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// A log of 11 samples at 10 Hz: speed 36 km/h constant, x = t^2 in m, yaw = t (deg/s).
Dataset test_log(const std::string& path) {
  mathchan::FileMetadata meta;
  meta.source_path = path;
  meta.format = "vbo";
  meta.producer = "vbox";
  meta.comments = {"Log rate (Hz) : 10"};
  Dataset log(meta);
  auto time = TimeBase::uniform(11, 10.0);
  std::vector<double> speed(11, 36.0);
  std::vector<double> x(11);
  std::vector<double> yaw(11);
  for (std::size_t i = 0; i < 11; ++i) {
    x[i] = (*time)[i] * (*time)[i];
    yaw[i] = (*time)[i];
  }
  log.add(Channel::create({.name = "velocity",
                           .unit = "km/h",
                           .original_name = "",
                           .convention = {},
                           .description = "",
                           .attributes = {}},
                          time, speed));
  log.add(Channel::create({.name = "x",
                           .unit = "m",
                           .original_name = "",
                           .convention = {},
                           .description = "",
                           .attributes = {}},
                          time, x));
  log.add(Channel::create({.name = "yaw",
                           .unit = "deg/s",
                           .original_name = "Yaw Rate",
                           .convention = mathchan::SignConvention::kClockwisePositive,
                           .description = "",
                           .attributes = {}},
                          time, yaw));
  return log;
}

class LuaApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = mathchan::test::make_temp_dir();
    mathchan::register_signal(registry_);
    log_ = dir_ + "/run.vbo";
    std::ofstream(log_) << "stand-in\n";
    options_.logs = {log_};
    options_.open_log = [](const std::string& path) { return test_log(path); };
    options_.print = [this](const std::string& line) { out_ += line + "\n"; };
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "x.lua") {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  ScriptReport run(const std::string& text) {
    out_.clear();
    return mathchan::run_script(write(text), registry_, options_);
  }

  std::string failure(const std::string& text, ExitCode expected) {
    try {
      (void)run(text);
    } catch (const mathchan::Error& e) {
      EXPECT_EQ(e.exit_code(), expected) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "the script ran without an error";
    return "";
  }

  std::string dir_;
  std::string log_;
  std::string out_;
  Registry registry_;
  ScriptOptions options_;
};

constexpr const char* kOpen = "local log = mathchan.open(1)\nlocal x = log:channel('x')\n";

TEST_F(LuaApi, OpenGivesTheLogAndItsMetadata) {
  (void)run(
      "local log = mathchan.open(mathchan.inputs[1])\n"
      "print(log.path == mathchan.inputs[1], log.format, log.producer, #log:names(),\n"
      "      log:has('x'), log:has('y'), log:comments()[1], #log:warnings())\n");
  EXPECT_EQ(out_, "true\tvbo\tvbox\t3\ttrue\tfalse\tLog rate (Hz) : 10\t0\n");
}

TEST_F(LuaApi, UnknownChannelNamesTheNearest) {
  EXPECT_THAT(failure("local log = mathchan.open(1)\nlog:channel('velocty')\n", ExitCode::kGraph),
              AllOf(StartsWith("scripts/x.lua:2: "), HasSubstr("'velocity'")));
}

TEST_F(LuaApi, ChannelFieldsDescribeIt) {
  (void)run(
      "local c = mathchan.open(1):channel('yaw')\n"
      "print(c.name, c.unit, c.convention, c.original_name, #c, c.from, c.to, c.duration,\n"
      "      c.rate, c[1], c[11], c[12], tostring(c))\n");
  EXPECT_EQ(out_,
            "yaw\tdeg/s\tclockwise\tYaw Rate\t11\t0.0\t1.0\t1.0\t10.0\t0.0\t1.0\tnil\t"
            "channel 'yaw' [deg/s], 11 samples, 0.000 to 1.000 s\n");
}

TEST_F(LuaApi, UnknownChannelFieldIsAnError) {
  EXPECT_THAT(failure(std::string(kOpen) + "local _ = x.colour\n", ExitCode::kOperator),
              HasSubstr("scripts/x.lua:3: a channel has no field or method 'colour'"));
}

TEST_F(LuaApi, AtInterpolatesLinearly) {
  (void)run(std::string(kOpen) + "print(x:at(0.25), x:at(0.3), x:at(1))\n");
  // between 0.2 (0.04) and 0.3 (0.09): 0.065
  EXPECT_EQ(out_, "0.065\t0.09\t1.0\n");
}

TEST_F(LuaApi, AtOutsideTheChannelIsAnError) {
  EXPECT_THAT(failure(std::string(kOpen) + "x:at(2)\n", ExitCode::kOperator),
              HasSubstr("scripts/x.lua:3: time 2 s is outside channel 'x' [m]"));
}

TEST_F(LuaApi, ValuesAndTimeAreTables) {
  (void)run(std::string(kOpen) + "local v, t = x:values(), x:time()\nprint(#v, v[3], #t, t[3])\n");
  EXPECT_EQ(out_, "11\t0.04\t11\t0.2\n");
}

TEST_F(LuaApi, SlicesKeepAlignedChannelsAligned) {
  (void)run(std::string(kOpen) +
            "local v = log:channel('velocity')\n"
            "local w = mathchan.window(0.2, 0.5)\n"
            "local a, b = x:slice(w), v:slice(0.2, 0.5)\n"
            "print(#a, a[1], (a * b:convert('m/s'))[1], a.from, a.to)\n");
  EXPECT_EQ(out_, "4\t0.04\t0.4\t0.2\t0.5\n");
}

TEST_F(LuaApi, EmptySliceIsAnError) {
  EXPECT_THAT(failure(std::string(kOpen) + "x:slice(5, 6)\n", ExitCode::kOperator),
              HasSubstr("no samples of channel 'x' between 5 s and 6 s"));
}

TEST_F(LuaApi, ArithmeticProducesChannelsWithUnits) {
  (void)run(std::string(kOpen) +
            "local v = log:channel('velocity')\n"
            "local y = (x * 2 + 1 - x) / 2\n"
            "print(y[11], y.unit, (x * x).unit, (x / v).unit, (1 / x).unit, (x ^ 2).unit,\n"
            "      (-x)[11], (2 * x)[11], (10 - x)[11])\n");
  EXPECT_EQ(out_, "1.0\tm\tm*m\tm*h/km\t1/m\tm^2\t-1.0\t2.0\t9.0\n");
}

TEST_F(LuaApi, AddingCompatibleUnitsConverts) {
  (void)run(
      "local log = mathchan.open(1)\nlocal v = log:channel('velocity')\n"
      "local s = v + v:convert('m/s')\nprint(s.unit, s[1])\n");
  EXPECT_EQ(out_, "km/h\t72.0\n");
}

TEST_F(LuaApi, AddingIncompatibleUnitsIsAnError) {
  EXPECT_THAT(failure(std::string(kOpen) + "local v = log:channel('velocity')\n"
                                           "local _ = x + v\n",
                      ExitCode::kOperator),
              HasSubstr("scripts/x.lua:4: cannot add channel 'x' [m] and channel 'velocity' "
                        "[km/h]: the units do not match"));
}

TEST_F(LuaApi, CombiningMisalignedChannelsIsAnError) {
  EXPECT_THAT(failure(std::string(kOpen) + "local y = mathchan.channel{name='y', time={0, 1}, "
                                           "values={1, 2}}\nlocal _ = x * y\n",
                      ExitCode::kGraph),
              HasSubstr("scripts/x.lua:4: cannot combine ('*') channels 'x' and 'y': they are on "
                        "different time bases"));
}

TEST_F(LuaApi, ConvertChangesTheUnit) {
  (void)run("local v = mathchan.open(1):channel('velocity'):convert('m/s')\nprint(v.unit, v[1])\n");
  EXPECT_EQ(out_, "m/s\t10.0\n");
}

TEST_F(LuaApi, WithChangesMetadataOnly) {
  (void)run(std::string(kOpen) +
            "local y = x:with{name='dist', unit='ft', convention='iso8855', description='d'}\n"
            "print(y.name, y.unit, y.convention, y.description, y[11])\n");
  EXPECT_EQ(out_, "dist\tft\tiso8855\td\t1.0\n");
}

TEST_F(LuaApi, MapAbsAndComparisons) {
  (void)run(std::string(kOpen) +
            "local m = x:map(function(v) return v * 10 end, {name='x10', unit='dm'})\n"
            "print(m.name, m.unit, m[11], (-x):abs()[11], x:gt(0.5)[11], x:gt(0.5)[1],\n"
            "      x:le(0.05)[3], x:lt(x)[2], x:ge(x)[2], x:between(0.01, 0.04)[4])\n");
  EXPECT_EQ(out_, "x10\tdm\t10.0\t1.0\t1.0\t0.0\t1.0\t0.0\t1.0\t0.0\n");
}

TEST_F(LuaApi, StatisticsSkipNaN) {
  (void)run(
      "local c = mathchan.channel{name='c', unit='m', time={0, 1, 2, 3},\n"
      "  values={1, 0/0, 3, 5}}\n"
      "local s = c:stats()\n"
      "print(s.start, s.finish, s.difference, s.min, s.max, s.average, s.std, s.count,\n"
      "      s.duration, c:mean(), c:min(), c:max(), c:std(), c:first(), c:last(),\n"
      "      c:mean({from = 2, to = 3}))\n");
  EXPECT_EQ(out_, "1.0\t5.0\t4.0\t1.0\t5.0\t3.0\t2.0\t3\t3.0\t3.0\t1.0\t5.0\t2.0\t1.0\t5.0\t4.0\n");
}

TEST_F(LuaApi, StatisticOfNoFiniteSamplesIsAnError) {
  EXPECT_THAT(failure("local c = mathchan.channel{name='c', time={0, 1}, values={0/0, 0/0}}\n"
                      "c:mean()\n",
                      ExitCode::kOperator),
              HasSubstr("channel 'c' has no finite samples in the window"));
}

TEST_F(LuaApi, WhereFindsWindowsOfACondition) {
  (void)run(
      "local c = mathchan.channel{name='c', time={0, 1, 2, 3, 4, 5, 6},\n"
      "  values={0, 1, 1, 0, 1, 1, 1}}\n"
      "for _, w in ipairs(mathchan.where(c)) do print(w.from, w.to, w.duration) end\n"
      "print(#mathchan.where(c, {min_duration = 1.5}), tostring(mathchan.where(c)[1]))\n");
  EXPECT_EQ(out_, "1.0\t2.0\t1.0\n4.0\t6.0\t2.0\n1\twindow 1.000 to 2.000 s\n");
}

TEST_F(LuaApi, WindowThatEndsBeforeItStartsIsAnError) {
  EXPECT_THAT(failure("mathchan.window(3, 1)\n", ExitCode::kOperator),
              HasSubstr("window from 3 s to 1 s ends before it starts"));
}

TEST_F(LuaApi, ApplyCallsARegistryOperator) {
  // d(t^2)/dt = 2t exactly in the interior for numpy.gradient's second-order formula.
  (void)run(std::string(kOpen) +
            "local d = mathchan.apply('derivative', x)\n"
            "print(d.unit, d:at(0.5), mathchan.apply('derivative', {x = x})[6])\n");
  ASSERT_FALSE(out_.empty());
  EXPECT_THAT(out_, StartsWith("m/s\t1.0\t1.0"));
}

TEST_F(LuaApi, CallReturnsChannelsAndValues) {
  (void)run(std::string(kOpen) +
            "local r = mathchan.call('derivative', {x}, {})\n"
            "print(#r.channels, r.channel.unit, type(r.values))\n");
  EXPECT_EQ(out_, "1\tm/s\ttable\n");
}

TEST_F(LuaApi, UnknownOperatorParameterNamesTheNearest) {
  EXPECT_THAT(failure(std::string(kOpen) + "mathchan.apply('derivative', x, {smoth = 1})\n",
                      ExitCode::kOperator),
              StartsWith("scripts/x.lua:3: operator 'derivative'"));
}

TEST_F(LuaApi, OperatorsListsTheRegistry) {
  (void)run(
      "local names = mathchan.operators()\nlocal found = false\n"
      "for _, name in ipairs(names) do found = found or name == 'derivative' end\n"
      "print(#names > 0, found)\n");
  EXPECT_EQ(out_, "true\ttrue\n");
}

TEST_F(LuaApi, ParamsTakeDefaultsAndSetValues) {
  options_.set = {{"limit", "0.5"}, {"left", "no"}};
  const ScriptReport report =
      run("local p = mathchan.params{\n"
          "  {name='limit', default=0.7, unit='m', description='largest growth'},\n"
          "  {name='side', default='auto'},\n"
          "  {name='left', default=true},\n"
          "  {name='note', type='string'},\n"
          "}\n"
          "print(p.limit, p.side, p.left, p.note)\n");
  EXPECT_EQ(out_, "0.5\tauto\tfalse\tnil\n");
  ASSERT_EQ(report.parameters.size(), 3u);
  EXPECT_EQ(report.parameters[0].first, "limit");
  EXPECT_EQ(std::get<double>(report.parameters[0].second), 0.5);
  EXPECT_EQ(std::get<std::string>(report.parameters[2].second), "false");
}

TEST_F(LuaApi, SetOfAnUnknownParameterIsAUsageError) {
  options_.set = {{"limt", "0.5"}};
  EXPECT_THAT(failure("local p = mathchan.params{{name='limit', default=0.7}}\n", ExitCode::kUsage),
              HasSubstr("script 'scripts/x.lua' has no parameter 'limt' (did you mean 'limit'?)"));
}

TEST_F(LuaApi, SetOfAWrongTypeIsAUsageError) {
  options_.set = {{"limit", "big"}};
  EXPECT_THAT(failure("local p = mathchan.params{{name='limit', default=0.7, unit='m'}}\n",
                      ExitCode::kUsage),
              HasSubstr("parameter 'limit' (--set) must be a number in m, got 'big'"));
}

TEST_F(LuaApi, SetWithoutDeclaredParametersIsAUsageError) {
  options_.set = {{"limit", "1"}};
  EXPECT_THAT(failure("print(1)\n", ExitCode::kUsage),
              HasSubstr("script 'scripts/x.lua' declares no parameters"));
}

TEST_F(LuaApi, DescribeReadsHeaderAndParamsWithoutRunningTheRest) {
  const std::string path = write(
      "-- Checks something.\n-- Clause 1.\nlocal p = mathchan.params{\n"
      "  {name='limit', default=0.7, unit='m', description='largest growth'},\n"
      "  {name='out', type='output', description='summary file'},\n}\n"
      "error('the body must not run while describing')\n");
  const mathchan::ScriptInfo info = mathchan::describe_script(path, registry_);
  EXPECT_EQ(info.header, "Checks something.\nClause 1.\n");
  EXPECT_EQ(info.chunk_name, "scripts/x.lua");
  ASSERT_EQ(info.params.size(), 2u);
  EXPECT_EQ(info.params[0].name, "limit");
  EXPECT_EQ(info.params[0].default_value, "0.7");
  EXPECT_EQ(info.params[0].unit, "m");
  EXPECT_EQ(info.params[0].description, "largest growth");
  EXPECT_EQ(info.params[1].type, mathchan::ScriptParamType::kOutput);
  EXPECT_FALSE(info.params[1].default_value.has_value());
}

TEST_F(LuaApi, ValuesAreReportedInOrder) {
  const ScriptReport report =
      run("mathchan.value('R5', 24.5, 'm', 'radius at 5 km/h')\n"
          "mathchan.value{name='R25', value=25.0, unit='m'}\n");
  ASSERT_EQ(report.values.size(), 2u);
  EXPECT_EQ(report.values[0].name, "R5");
  EXPECT_EQ(report.values[0].value, 24.5);
  EXPECT_EQ(report.values[0].description, "radius at 5 km/h");
  EXPECT_EQ(report.values[1].unit, "m");
}

TEST_F(LuaApi, AValueReportedTwiceIsAnError) {
  EXPECT_THAT(failure("mathchan.value('R5', 1)\nmathchan.value('R5', 2)\n", ExitCode::kScript),
              HasSubstr("scripts/x.lua:2: value 'R5' is reported twice"));
}

TEST_F(LuaApi, ChecksCompareAndComputeMargins) {
  const ScriptReport report =
      run("print(mathchan.check{name='growth', value=0.55, limit=0.7, unit='m', clause='UN R79'})\n"
          "print(mathchan.check{name='speed', value=24, limit=25, compare='>='})\n"
          "print(mathchan.check{name='manual', value=1, pass=true})\n");
  EXPECT_EQ(out_, "true\nfalse\ntrue\n");
  ASSERT_EQ(report.checks.size(), 3u);
  EXPECT_THAT(report.checks[0].margin(), DoubleNear(0.15, 1e-12));
  EXPECT_EQ(report.checks[0].clause, "UN R79");
  EXPECT_THAT(report.checks[1].margin(), DoubleNear(-1.0, 1e-12));
  EXPECT_TRUE(std::isnan(report.checks[2].margin()));
  EXPECT_FALSE(report.passed());
}

TEST_F(LuaApi, CheckWithoutALimitIsAnError) {
  EXPECT_THAT(failure("mathchan.check{name='a', value=1}\n", ExitCode::kScript),
              HasSubstr("check 'a' needs a number 'limit' (or an explicit 'pass')"));
}

TEST_F(LuaApi, TablesAndPlotsAreRecorded) {
  const ScriptReport report =
      run(std::string(kOpen) +
          "mathchan.table{title='laps', columns={'lap', 'R'}, rows={{1, 24.5}, {2, 'n/a'}}}\n"
          "mathchan.plot{title='x', y=x, window={from=0, to=0.5}}\n");
  ASSERT_EQ(report.tables.size(), 1u);
  EXPECT_EQ(report.tables[0].rows[0][1], "24.5");
  EXPECT_EQ(report.tables[0].rows[1][1], "n/a");
  ASSERT_EQ(report.plots.size(), 1u);
  EXPECT_EQ(report.plots[0].y.at(0)->name(), "x");
  EXPECT_EQ(report.plots[0].to, 0.5);
}

TEST_F(LuaApi, MeasureGivesTheVboxTableOverAWindow) {
  const ScriptReport report = run(std::string(kOpen) +
                                  "local m = mathchan.measure({x}, {from=0.1, to=0.3})\n"
                                  "print(m.x.start, m.x.finish, m.x.average, m.x.count)\n");
  EXPECT_EQ(out_, "0.01\t0.09\t0.046666666666667\t3\n");
  ASSERT_EQ(report.tables.size(), 1u);
  EXPECT_EQ(report.tables[0].rows[0][0], "x");
}

TEST_F(LuaApi, WriteLogWritesANamedOutput) {
  Dataset written;
  std::string target;
  options_.write_log = [&](const Dataset& d, const std::string& path) {
    written = d;
    target = path;
  };
  options_.set = {{"out", dir_ + "/out.vbo"}};
  (void)run(
      "local p = mathchan.params{{name='out', type='output'}}\n"
      "local log = mathchan.open(1)\n"
      "log:add(log:channel('x') * 2, 'x2')\n"
      "mathchan.write_log(p.out, log)\n");
  EXPECT_EQ(target, dir_ + "/out.vbo");
  ASSERT_TRUE(written.contains("x2"));
  EXPECT_EQ((*written.find("x2"))[10], 2.0);
}

TEST_F(LuaApi, ChannelFromTablesChecksItsTime) {
  EXPECT_THAT(failure("mathchan.channel{name='c', time={0, 1, 1}, values={1, 2, 3}}\n",
                      ExitCode::kOperator),
              HasSubstr("scripts/x.lua:1: time of channel 'c'"));
}

}  // namespace

namespace {

TEST_F(LuaApi, DefineEvaluatesAnExpressionChannel) {
  (void)run(
      "local log = mathchan.open(1)\n"
      "local v2 = log:define('v2', 'velocity[m/s] * 2', {unit = 'm/s'})\n"
      "local a = log:define('a', 'SQRT(x) * 2', {dialect = 'vbox'})\n"
      "print(v2.name, v2.unit, v2[1], log:has('v2'), a[11])\n");
  EXPECT_EQ(out_, "v2\tm/s\t20.0\ttrue\t2.0\n");
}

TEST_F(LuaApi, DefineWithABadExpressionIsAnExpressionError) {
  EXPECT_THAT(
      failure("local log = mathchan.open(1)\nlog:define('y', 'x * * 2')\n", ExitCode::kExpression),
      StartsWith("scripts/x.lua:2: "));
}

TEST_F(LuaApi, LoadChannelsEvaluatesANamedChannelFile) {
  const std::string file = dir_ + "/double.ch";
  std::ofstream(file) << "const k = 2\nchannel x2[m] = x * k\n";
  options_.set = {{"channels", file}};
  (void)run(
      "local p = mathchan.params{{name = 'channels', type = 'input'}}\n"
      "local log = mathchan.open(1)\n"
      "local defs = log:load_channels(p.channels, {k = 3})\n"
      "print(defs.x2.unit, defs.x2[11], log:channel('x2')[11])\n");
  EXPECT_EQ(out_, "m\t3.0\t3.0\n");
}

TEST_F(LuaApi, LoadChannelsOfAFileNotNamedIsRefused) {
  const std::string file = dir_ + "/double.ch";
  std::ofstream(file) << "channel x2[m] = x * 2\n";
  EXPECT_THAT(failure("mathchan.open(1):load_channels('" + file + "')\n", ExitCode::kScript),
              HasSubstr("the script may not read '" + file + "'"));
}

}  // namespace

namespace {

TEST_F(LuaApi, LapsSplitACircleIntoWholeTurns) {
  // A compass heading turning at 36 deg/s (sampled at 0.3 s, wrapped into 0..360): one lap per
  // 10 s, so [0.6, 25] holds laps ending at 10.6 s and 20.6 s.
  (void)run(
      "local t, v = {}, {}\n"
      "for i = 1, 101 do t[i] = (i - 1) * 0.3; v[i] = (360 - 36 * t[i]) % 360 end\n"
      "local h = mathchan.channel{name = 'heading', unit = 'deg', time = t, values = v}\n"
      "local laps = mathchan.laps(h, {from = 0.6, to = 25})\n"
      "print(#laps, string.format('%.9f %.9f %.9f', laps[1].from, laps[1].to, laps[2].to))\n"
      "print(#mathchan.laps(h, {from = 0, to = 9}))\n");
  EXPECT_EQ(out_, "2\t0.600000000 10.600000000 20.600000000\n0\n");
}

}  // namespace
