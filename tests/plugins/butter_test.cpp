#include <cmath>
#include <complex>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "signal/signal_kernels.hpp"
#include "signal_test_support.hpp"
#include "support/test_paths.hpp"

using mathchan::signal::butter;
using mathchan::signal::FilterCoefficients;
using mathchan::signal::FilterType;
using mathchan::signal::lfilter_zi;
using mathchan::test::expect_near_all;
using mathchan::test::numbers;

namespace {

// |H(e^{jω})| of a digital filter at `fraction` of the Nyquist frequency.
double gain(const FilterCoefficients& f, double fraction) {
  const std::complex<double> z = std::polar(1.0, -std::numbers::pi * fraction);
  std::complex<double> num = 0.0;
  std::complex<double> den = 0.0;
  std::complex<double> power = 1.0;
  for (std::size_t k = 0; k < f.a.size(); ++k) {
    num += f.b[k] * power;
    den += f.a[k] * power;
    power *= z;
  }
  return std::abs(num / den);
}

void expect_design(const std::string& name, int order, double wn) {
  const auto c = mathchan::test::numerics_case(name);
  if (!c) GTEST_SKIP() << "shared/ is not beside the checkout";
  const FilterCoefficients f = butter(order, wn, FilterType::kLowpass);
  expect_near_all(f.b, numbers(c->at("b")), 1e-9);
  expect_near_all(f.a, numbers(c->at("a")), 1e-9);
  expect_near_all(lfilter_zi(f), numbers(c->at("lfilter_zi")), 1e-9);
}

}  // namespace

TEST(Butter, MatchesScipyOrder2At5HzOf100Hz) { expect_design("butter_design_order2_5hz", 2, 0.1); }
TEST(Butter, MatchesScipyOrder4At5HzOf100Hz) { expect_design("butter_design_order4_5hz", 4, 0.1); }
TEST(Butter, MatchesScipyOrder4At2HzOf100Hz) { expect_design("butter_design_order4_2hz", 4, 0.04); }

TEST(Butter, FirstOrderLowpassHasTheBilinearClosedForm) {
  // H(s) = 1/(1 + s/ωc) with ωc = 4 tan(π wn / 2) and s = 4 (z − 1)/(z + 1).
  const double wn = 0.3;
  const double k = std::tan(std::numbers::pi * wn / 2.0);
  const FilterCoefficients f = butter(1, wn, FilterType::kLowpass);
  ASSERT_EQ(f.b.size(), 2u);
  EXPECT_NEAR(f.b[0], k / (1.0 + k), 1e-15);
  EXPECT_NEAR(f.b[1], k / (1.0 + k), 1e-15);
  EXPECT_NEAR(f.a[0], 1.0, 1e-15);
  EXPECT_NEAR(f.a[1], (k - 1.0) / (k + 1.0), 1e-15);
}

TEST(Butter, RejectsOrderZeroAndCutoffOutsideNyquist) {
  EXPECT_THROW((void)butter(0, 0.1, FilterType::kLowpass), std::invalid_argument);
  EXPECT_THROW((void)butter(2, 0.0, FilterType::kLowpass), std::invalid_argument);
  EXPECT_THROW((void)butter(2, 1.0, FilterType::kHighpass), std::invalid_argument);
}

struct DesignCase {
  int order;
  double wn;
};

class ButterSweep : public ::testing::TestWithParam<DesignCase> {};

TEST_P(ButterSweep, LowpassIsMinus3DbAtCutoffOneAtDcZeroAtNyquist) {
  const auto [order, wn] = GetParam();
  const FilterCoefficients f = butter(order, wn, FilterType::kLowpass);
  EXPECT_NEAR(gain(f, wn), 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(gain(f, 0.0), 1.0, 1e-9);
  EXPECT_NEAR(gain(f, 1.0), 0.0, 1e-9);
  EXPECT_EQ(lfilter_zi(f).size(), static_cast<std::size_t>(order));
}

TEST_P(ButterSweep, HighpassIsMinus3DbAtCutoffZeroAtDcOneAtNyquist) {
  const auto [order, wn] = GetParam();
  const FilterCoefficients f = butter(order, wn, FilterType::kHighpass);
  EXPECT_NEAR(gain(f, wn), 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(gain(f, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(gain(f, 1.0), 1.0, 1e-9);
}

TEST_P(ButterSweep, MagnitudeIsMaximallyFlatButterworth) {
  // Digital Butterworth: |H|² = 1 / (1 + (tan(πf/2) / tan(πwn/2))^(2N)).
  const auto [order, wn] = GetParam();
  const FilterCoefficients f = butter(order, wn, FilterType::kLowpass);
  for (double fraction : {0.01, 0.2, 0.45, 0.7, 0.95}) {
    const double ratio =
        std::tan(std::numbers::pi * fraction / 2) / std::tan(std::numbers::pi * wn / 2);
    EXPECT_NEAR(gain(f, fraction), 1.0 / std::sqrt(1.0 + std::pow(ratio, 2 * order)), 1e-9)
        << "at " << fraction;
  }
}

INSTANTIATE_TEST_SUITE_P(OrdersAndCutoffs, ButterSweep,
                         ::testing::Values(DesignCase{1, 0.1}, DesignCase{2, 0.1},
                                           DesignCase{3, 0.25}, DesignCase{4, 0.04},
                                           DesignCase{5, 0.5}, DesignCase{6, 0.2},
                                           DesignCase{8, 0.3}, DesignCase{10, 0.6}));
