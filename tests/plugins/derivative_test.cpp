#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
