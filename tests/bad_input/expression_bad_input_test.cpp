#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/expression.hpp"

using mathchan::Dialect;
using mathchan::Expression;
using mathchan::ExpressionError;
using mathchan::ExpressionOptions;

namespace {

// Options of an expression written at set.ch line 4 column 13 (after "channel x = ").
ExpressionOptions at_line_four(Dialect dialect = Dialect::kStandard) {
  ExpressionOptions options;
  options.dialect = dialect;
  options.location = {"set.ch", 4, 13};
  return options;
}

std::string error_of(const std::string& text, ExpressionOptions options = at_line_four()) {
  try {
    const Expression e(text, std::move(options));
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.exit_code(), mathchan::ExitCode::kExpression);
    return e.what();
  }
  ADD_FAILURE() << "no error for '" << text << "'";
  return "";
}

}  // namespace

TEST(ExpressionBadInput, BlankExpression) {
  EXPECT_EQ(error_of("  \t "), "set.ch:4:13: the expression is empty; write a formula");
}

TEST(ExpressionBadInput, UnclosedBracket) {
  EXPECT_EQ(
      error_of("(speed + 1"),
      "set.ch:4:23: missing parenthesis in '(speed + 1'; check the expression at that column");
}

TEST(ExpressionBadInput, TrailingOperator) {
  EXPECT_EQ(error_of("speed +"),
            "set.ch:4:20: unexpected end of expression in 'speed +'; check the expression at that "
            "column");
}

TEST(ExpressionBadInput, MisspelledFunctionNamesTheNearest) {
  EXPECT_EQ(error_of("sine(speed)"),
            "set.ch:4:13: unknown function 'sine' (did you mean 'sin', 'sinh', 'asin'?) in "
            "'sine(speed)'; see docs/channel-files.md for the functions of each dialect");
}

TEST(ExpressionBadInput, UnitRequestWithoutAChannel) {
  EXPECT_EQ(error_of("2 * [m]"),
            "set.ch:4:17: a unit request '[...]' must follow a channel name in '2 * [m]'; write "
            "it as channel[unit], e.g. Speed[m/s]");
}

TEST(ExpressionBadInput, UnknownUnitRequest) {
  EXPECT_EQ(error_of("speed[furlong] * 2"),
            "set.ch:4:19: unknown unit 'furlong' in 'speed[furlong] * 2'; use a unit such as m/s, "
            "km/h, deg, rad/s, g (docs/channel-files.md)");
}

TEST(ExpressionBadInput, TruncatedUnitRequest) {
  EXPECT_EQ(error_of("speed[km/h"),
            "set.ch:4:18: unit request of 'speed' has no closing ']' in 'speed[km/h'; close it, "
            "e.g. Speed[m/s]");
}

TEST(ExpressionBadInput, QuotedTextOutsideAnOperator) {
  EXPECT_EQ(error_of("a + \"x\""),
            "set.ch:4:17: text in quotes is only allowed as an operator parameter in 'a + "
            "\"x\"'; remove the quotes or pass the text to an operator");
}

TEST(ExpressionBadInput, BuiltInConstantCannotBeRedefined) {
  ExpressionOptions options = at_line_four();
  options.constants["G"] = 9.81;
  EXPECT_EQ(error_of("speed * G", options),
            "set.ch:4:13: constant 'G' is built in and cannot be redefined; choose another name");
}

TEST(ExpressionBadInput, TwoResults) {
  EXPECT_EQ(error_of("speed, 2"),
            "set.ch:4:13: an expression has exactly one result, 'speed, 2' has 2; remove the "
            "extra commas");
}

TEST(ExpressionBadInput, NonUtf8Byte) {
  EXPECT_EQ(error_of("speed \xff 2"),
            "set.ch:4:19: unexpected token \"\xff 2 \" in 'speed \xff 2'; check the expression at "
            "that column");
}

TEST(ExpressionBadInput, AddingSpeedToYawRateIsAUnitProblem) {
  const Expression e("speed + yaw", at_line_four());
  const auto check = e.check_units({"km/h", "deg/s"});
  ASSERT_EQ(check.problems.size(), 1u);
  EXPECT_EQ(check.problems[0],
            "set.ch:4:13: adding 'speed' (length/time) and 'yaw' (angle/time) in 'speed + yaw'");
}

TEST(ExpressionBadInput, InputOfTheWrongLength) {
  const Expression e("a + b", at_line_four());
  const std::vector<double> a{1, 2, 3};
  const std::vector<double> b{1, 2};
  const std::vector<std::span<const double>> inputs{a, b};
  try {
    (void)e.evaluate(inputs, 3);
    ADD_FAILURE() << "no error";
  } catch (const ExpressionError& error) {
    EXPECT_STREQ(error.what(), "'a + b': input 'b' has 2 samples, expected 3");
  }
}

TEST(ExpressionBadInput, DivisionByAZeroYawRateIsInfiniteNotAnError) {
  const Expression e("speed / yaw", at_line_four());
  const std::vector<double> speed{10, 10, 0};
  const std::vector<double> yaw{0, -0.0, 0};
  const std::vector<std::span<const double>> inputs{speed, yaw};
  const auto r = e.evaluate(inputs, 3);
  EXPECT_EQ(r[0], INFINITY);
  EXPECT_EQ(r[1], -INFINITY);
  EXPECT_TRUE(std::isnan(r[2]));
}

TEST(ExpressionBadInput, NanInputsGiveNanOnBothPaths) {
  const Expression e("a * 2 + sin(a)", at_line_four());
  const std::vector<double> a{NAN, INFINITY, 1.0};
  const std::vector<std::span<const double>> inputs{a};
  for (const auto path :
       {mathchan::EvaluationPath::kBlockKernels, mathchan::EvaluationPath::kMuparser}) {
    const auto r = e.evaluate(inputs, 3, path);
    EXPECT_TRUE(std::isnan(r[0]));
    EXPECT_TRUE(std::isnan(r[1]));
    EXPECT_DOUBLE_EQ(r[2], 2.0 + std::sin(1.0));
  }
}

TEST(ExpressionBadInput, OverlongExpressionIsRefused) {
  std::string text = "a";
  for (int i = 0; i < 5000; ++i) text += " + 1";
  EXPECT_EQ(error_of(text), "set.ch:4:13: expression too long in '" + text +
                                "'; check the expression at that column");
}

TEST(ExpressionBadInput, LongSumBelowTheLimitEvaluates) {
  std::string text = "a";
  for (int i = 0; i < 1000; ++i) text += " + 1";
  const Expression e(text, at_line_four());
  const std::vector<double> a{0.5};
  const std::vector<std::span<const double>> inputs{a};
  EXPECT_EQ(e.evaluate(inputs, 1)[0], 1000.5);
}

TEST(ExpressionBadInput, ZeroSamplesGiveAnEmptyResult) {
  const Expression e("a * 2", at_line_four());
  const std::vector<double> a;
  const std::vector<std::span<const double>> inputs{a};
  EXPECT_TRUE(e.evaluate(inputs, 0).empty());
}
