// The signal operators chained on a simulated VBOX log, checked against the simulator's ground
// truth: heading unwrap through a GPS dropout, yaw from the integrated yaw rate, the heading rate,
// and a filtered noisy gyro.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/simulator.hpp"
#include "signal_test_support.hpp"

using mathchan::ChannelPtr;
using mathchan::SimulationResult;
using namespace mathchan::test;

namespace {

// 1 s straight, a 2 s ramp, then a steady circle for the rest of a minute (several turns); no
// sensor noise unless asked for.
SimulationResult circle(const std::string& direction, double yaw_noise = 0.0) {
  return mathchan::simulate("steady_circle", {{"direction", direction},
                                              {"straight_time", 1.0},
                                              {"ramp_time", 2.0},
                                              {"duration", 60.0},
                                              {"rate", 100.0},
                                              {"gps_velocity_noise", 0.0},
                                              {"gps_position_noise", 0.0},
                                              {"gps_latency", 0.0},
                                              {"imu_yaw_noise", yaw_noise},
                                              {"imu_yaw_bias", 0.0},
                                              {"imu_yaw_scale_error", 0.0},
                                              {"gps_dropouts", 2.0},
                                              {"gps_dropout_duration", 1.5}});
}

class SimulatedCircle : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(SimulatedCircle, GyroAidedUnwrapFollowsTheYawThroughDropouts) {
  const auto run = circle(GetParam());
  const auto sats = run.log.find("sats");
  const auto heading = run.log.find("heading");
  const auto course = run.truth.find("course_antenna");
  ASSERT_TRUE(sats && heading && course);
  std::size_t dropped = 0;
  for (double s : sats->values()) dropped += s == 0.0 ? 1 : 0;
  ASSERT_GT(dropped, 100u) << "the run must contain the dropouts this test is about";

  const auto valid = call_channel("gps_valid", {sats});
  const auto masked = call_channel("apply_mask", {heading, valid});
  const auto unwrapped = call_channel("unwrap", {masked, run.log.find("YawRate")});
  // Compass heading turns clockwise, the ISO course anticlockwise: u − u0 = −(ν − ν0).
  std::size_t checked = 0;
  for (std::size_t i = 0; i < unwrapped->size(); ++i) {
    if ((*valid)[i] == 0.0) {
      EXPECT_TRUE(std::isnan((*unwrapped)[i]));
      continue;
    }
    EXPECT_NEAR((*unwrapped)[i] - (*unwrapped)[0], -((*course)[i] - (*course)[0]), 1e-6)
        << "sample " << i;
    ++checked;
  }
  EXPECT_EQ(checked + dropped, unwrapped->size());
  EXPECT_GT(std::abs((*course)[course->size() - 1] - (*course)[0]), 720.0);  // several turns
}

TEST_P(SimulatedCircle, IntegratedYawRateIsTheYawAngle) {
  const auto run = circle(GetParam());
  const auto yaw = run.truth.find("yaw");
  const auto psi = call_channel("integral", {run.log.find("YawRate")});
  EXPECT_EQ(psi->unit(), "deg");
  for (std::size_t i = 0; i < psi->size(); i += 97) {
    EXPECT_NEAR((*psi)[i], -((*yaw)[i] - (*yaw)[0]), 1e-3) << i;  // trapezoid error in the ramp
  }
}

TEST_P(SimulatedCircle, DerivativeOfUnwrappedHeadingIsTheYawRate) {
  const auto run = circle(GetParam());
  const auto valid = call_channel("gps_valid", {run.log.find("sats")});
  const auto heading =
      call_channel("unwrap", {call_channel("apply_mask", {run.log.find("heading"), valid})});
  const auto rate = call_channel("derivative", {heading});
  const auto truth = run.truth.find("yaw_rate");
  EXPECT_EQ(rate->unit(), "deg/s");
  const auto t = rate->time_base()->seconds();
  for (std::size_t i = 0; i < rate->size(); ++i) {
    if (std::isnan((*rate)[i]) || t[i] < 3.05) continue;  // steady circle: course rate = yaw rate
    EXPECT_NEAR((*rate)[i], -(*truth)[i], 1e-6) << i;
  }
}

TEST_P(SimulatedCircle, LowpassRemovesMostGyroNoiseWithoutBias) {
  const auto run = circle(GetParam(), 0.5);
  const auto truth = run.truth.find("yaw_rate");
  const auto raw = run.log.find("YawRate");
  const auto smooth = call_channel("lowpass", {raw}, {{"cutoff", 2.0}});
  double raw_error = 0.0;
  double smooth_error = 0.0;
  double bias = 0.0;
  double raw_bias = 0.0;
  const std::size_t n = raw->size();
  for (std::size_t i = 0; i < n; ++i) {
    raw_error += std::pow((*raw)[i] + (*truth)[i], 2) / static_cast<double>(n);
    smooth_error += std::pow((*smooth)[i] + (*truth)[i], 2) / static_cast<double>(n);
    bias += ((*smooth)[i] + (*truth)[i]) / static_cast<double>(n);
    raw_bias += ((*raw)[i] + (*truth)[i]) / static_cast<double>(n);
  }
  // White noise of 0.5 deg/s at 100 Hz through a 2 Hz filter: about sqrt(2·2/50) of it remains.
  EXPECT_NEAR(std::sqrt(raw_error), 0.5, 0.02);
  EXPECT_LT(std::sqrt(smooth_error), 0.2);
  // A low-pass filter keeps the mean: it adds no bias to what the noise itself averages to.
  EXPECT_NEAR(bias, raw_bias, 0.002);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, SimulatedCircle, ::testing::Values("left", "right"));
