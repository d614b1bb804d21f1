#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/registry.hpp"
#include "signal/register_signal.hpp"
#include "support/test_paths.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::ChannelPtr;
using mathchan::Registry;
using mathchan::TimeBase;

namespace {

ChannelPtr make(std::vector<double> t, std::vector<double> x, std::string unit = "m") {
  ChannelInfo info;
  info.name = "x";
  info.unit = std::move(unit);
  return Channel::create(info, TimeBase::create(std::move(t)), std::move(x));
}

ChannelPtr derivative(const ChannelPtr& x) {
  Registry registry;
  mathchan::register_signal(registry);
  return registry.call("derivative", {x}).channels.at(0);
}

}  // namespace

TEST(Derivative, MatchesNumpyGradientUniform) {
  const auto reference = mathchan::test::numerics();
  MATHCHAN_REQUIRE_SHARED(reference);
  const auto expected = mathchan::test::numerics_case("gradient_uniform")->at("y");
  const auto d = derivative(make(reference->at("t"), reference->at("x")));
  ASSERT_EQ(d->size(), expected.size());
  for (std::size_t i = 0; i < d->size(); ++i) {
    EXPECT_NEAR((*d)[i], expected[i].get<double>(), 1e-9) << "sample " << i;
  }
}

TEST(Derivative, MatchesNumpyGradientNonUniform) {
  const auto c = mathchan::test::numerics_case("gradient_nonuniform");
  MATHCHAN_REQUIRE_SHARED(c);
  const auto d = derivative(make(c->at("t"), c->at("x")));
  for (std::size_t i = 0; i < d->size(); ++i) {
    EXPECT_NEAR((*d)[i], c->at("y")[i].get<double>(), 1e-9) << "sample " << i;
  }
}

TEST(Derivative, ExactForQuadraticInsideOnUnevenSteps) {
  const std::vector<double> t{0.0, 0.1, 0.25, 0.3, 0.7, 0.75};
  std::vector<double> x;
  for (double ti : t) x.push_back(3.0 * ti * ti - ti + 2.0);
  const auto d = derivative(make(t, x));
  for (std::size_t i = 1; i + 1 < t.size(); ++i) EXPECT_NEAR((*d)[i], 6.0 * t[i] - 1.0, 1e-12);
}

TEST(Derivative, KeepsTimeBaseLengthAndUnit) {
  const auto x = make({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0}, "m");
  const auto d = derivative(x);
  EXPECT_TRUE(d->aligned_with(*x));
  EXPECT_EQ(d->unit(), "m/s");
  EXPECT_EQ(derivative(make({0.0, 1.0}, {0.0, 2.0}, "m/s"))->unit(), "m/s^2");
}

TEST(Derivative, NanSplitsIntoSegments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto d = derivative(make({0, 1, 2, 3, 4, 5}, {0, 1, nan, 10, 12, 14}));
  EXPECT_DOUBLE_EQ((*d)[0], 1.0);
  EXPECT_DOUBLE_EQ((*d)[1], 1.0);
  EXPECT_TRUE(std::isnan((*d)[2]));
  EXPECT_DOUBLE_EQ((*d)[3], 2.0);
  EXPECT_DOUBLE_EQ((*d)[5], 2.0);
}

TEST(Derivative, HandlesZeroAndOneSample) {
  EXPECT_EQ(derivative(make({}, {}))->size(), 0u);
  EXPECT_TRUE(std::isnan((*derivative(make({0.0}, {1.0})))[0]));
}

TEST(Derivative, TwoSamplesGiveTheSlopeAtBoth) {
  const auto d = derivative(make({1.0, 1.5}, {2.0, 3.0}));
  EXPECT_DOUBLE_EQ((*d)[0], 2.0);
  EXPECT_DOUBLE_EQ((*d)[1], 2.0);
}

TEST(Derivative, AllNanStaysNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto d = derivative(make({0, 1, 2}, {nan, nan, nan}));
  for (double v : d->values()) EXPECT_TRUE(std::isnan(v));
}

TEST(Derivative, TimeGapSplitsIntoSegments) {
  // 10 Hz, then a 3 s dropout: the slope must not bridge it (it would be about 1/3).
  const auto d = derivative(make({0.0, 0.1, 0.2, 3.2, 3.3, 3.4}, {0.0, 0.1, 0.2, 1.2, 1.1, 1.0}));
  EXPECT_NEAR((*d)[2], 1.0, 1e-12);
  EXPECT_NEAR((*d)[3], -1.0, 1e-12);
}

TEST(Derivative, MaxGapParameterOverridesTheAutomaticSplit) {
  Registry registry;
  mathchan::register_signal(registry);
  const auto x = make({0.0, 0.1, 0.2, 3.2, 3.3, 3.4}, {0.0, 0.1, 0.2, 1.2, 1.1, 1.0});
  const auto d = registry.call("derivative", {x}, {{"max_gap", 10.0}}).channels.at(0);
  // One segment now: the second-order formula spans the dropout at sample 2.
  EXPECT_NEAR((*d)[2], (0.01 * 1.2 + (9.0 - 0.01) * 0.2 - 9.0 * 0.1) / (0.1 * 3.0 * 3.1), 1e-12);
}

TEST(Derivative, ConvertsUnitOfRateAndKeepsSignConvention) {
  ChannelInfo info;
  info.name = "heading";
  info.unit = "deg";
  info.convention = mathchan::SignConvention::kCompass;
  const auto x = Channel::create(info, TimeBase::create({0.0, 1.0, 2.0}), {10.0, 20.0, 30.0});
  const auto d = derivative(x);
  EXPECT_EQ(d->unit(), "deg/s");
  EXPECT_EQ(d->convention(), mathchan::SignConvention::kCompass);
}

TEST(Derivative, UnknownMethodListsTheChoices) {
  Registry registry;
  mathchan::register_signal(registry);
  try {
    (void)registry.call("derivative", {make({0, 1}, {0, 1})}, {{"method", std::string("spline")}});
    FAIL();
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("operator 'derivative': parameter 'method' must be "
                                               "one of 'gradient', 'savgol', got 'spline'"));
  }
}

class DerivativeOfPolynomial : public ::testing::TestWithParam<double> {};

// The second-order formula is exact for quadratics at every inner sample, for any rate.
TEST_P(DerivativeOfPolynomial, ExactForQuadraticAtAnyRate) {
  const double rate = GetParam();
  std::vector<double> t;
  std::vector<double> x;
  for (int i = 0; i < 50; ++i) {
    t.push_back(i / rate);
    x.push_back(-0.5 * t.back() * t.back() + 4.0 * t.back());
  }
  const auto d = derivative(make(t, x));
  for (std::size_t i = 1; i + 1 < t.size(); ++i) EXPECT_NEAR((*d)[i], -t[i] + 4.0, 1e-9);
  EXPECT_NEAR((*d)[0], -0.5 * t[1] + 4.0, 1e-9);  // one-sided: slope of the chord
}

INSTANTIATE_TEST_SUITE_P(Rates, DerivativeOfPolynomial,
                         ::testing::Values(1.0, 10.0, 20.0, 100.0, 1000.0));
