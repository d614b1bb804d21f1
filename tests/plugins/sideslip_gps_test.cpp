#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/registry.hpp"
#include "support/rigid_body_motion.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::ChannelPtr;
using mathchan::OperatorError;
using mathchan::OperatorResult;
using mathchan::ParamValue;
using mathchan::Registry;
using mathchan::SignConvention;
using mathchan::TimeBase;
using mathchan::TimeBasePtr;
using mathchan::test::kDegree;
using mathchan::test::make_channel;
using mathchan::test::TurnManoeuvre;
using ::testing::HasSubstr;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBias = 0.03;  // deg/s in the logged (clockwise) sense
// The trapezoid's error on ψ while the yaw rate ramps: h²/12·max|ṙ| = (0.01 s)²/12 · 15 °/s²
// = 1.25e-4°; it vanishes again once the ramp is over (ṙ = 0 at both ends).
constexpr double kTrapezoid = 1.3e-4;

using Params = std::map<std::string, ParamValue, std::less<>>;

// A VBOX log of the manoeuvre at 100 Hz: compass heading, clockwise YawRate with a bias, speed.
struct Log {
  TimeBasePtr time;
  ChannelPtr heading, yaw_rate, speed;
  TurnManoeuvre motion;
};

Log vbox_log(const TurnManoeuvre& m, double duration, double dropout_start = -1.0,
             double dropout_end = -1.0) {
  const auto n = static_cast<std::size_t>(duration * 100.0) + 1;
  Log log{TimeBase::uniform(n, 100.0), nullptr, nullptr, nullptr, m};
  std::vector<double> heading(n), yaw(n), speed(n, 50.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = (*log.time)[i];
    heading[i] = m.compass_heading(t);
    yaw[i] = -m.r(t) / kDegree + kBias;
    if (t >= dropout_start && t < dropout_end) {
      // What a VBOX writes in a dropout: speed 0, heading held.
      speed[i] = 0.0;
      heading[i] = heading[i - 1];
    }
  }
  log.heading = make_channel("heading", "deg", SignConvention::kCompass, log.time, heading);
  log.yaw_rate =
      make_channel("YawRate", "deg/s", SignConvention::kClockwisePositive, log.time, yaw);
  log.speed = make_channel("velocity", "km/h", SignConvention::kNone, log.time, speed);
  return log;
}

OperatorResult sideslip(const Log& log, const Params& params = {}) {
  Registry registry;
  mathchan::register_vehicle(registry);
  return registry.call("sideslip_gps", {log.heading, log.yaw_rate, log.speed}, params);
}

// Largest |estimate − truth| in degrees over samples with t in [from, to]; counts NaNs.
struct Error {
  double max = 0.0;
  std::size_t nan = 0;
};

Error compare(const Log& log, const mathchan::Channel& beta, double from, double to) {
  Error e;
  for (std::size_t i = 0; i < beta.size(); ++i) {
    const double t = (*log.time)[i];
    if (t < from || t > to) continue;
    if (std::isnan(beta[i])) {
      ++e.nan;
      continue;
    }
    e.max = std::max(e.max, std::abs(beta[i] - log.motion.beta(t) / kDegree));
  }
  return e;
}

TurnManoeuvre turn(int direction) {
  TurnManoeuvre m;
  m.yaw_rate = direction * 20.0 * kDegree;
  m.sideslip = -direction * 1.5 * kDegree;  // a car at speed: velocity points outward
  m.yaw0 = 95.0 * kDegree;                  // heading 355°: the turn crosses North either way
  return m;
}

class SideslipGps : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(SideslipGps, AngleFormIsExactWithAManualAnchor) {
  const Log log = vbox_log(turn(GetParam()), 20.0);
  const auto out = sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}});
  const Error e = compare(log, *out.channels[0], 0.0, 20.0);
  EXPECT_EQ(e.nan, 0u);
  EXPECT_LT(e.max, kTrapezoid);
  EXPECT_LT(compare(log, *out.channels[0], 7.5, 20.0).max, 1e-6);
  EXPECT_NEAR(out.values.at("gyro_bias").value, -kBias, 1e-9);  // ISO sign
  EXPECT_EQ(out.channels[0]->unit(), "deg");
  EXPECT_EQ(out.channels[0]->convention(), SignConvention::kIso8855);
}

TEST_P(SideslipGps, CorrectedYawRateIsTheTrueYawRate) {
  const Log log = vbox_log(turn(GetParam()), 20.0);
  const mathchan::ChannelPtr r_channel =
      sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}}).channels.at(1);
  const auto& r = *r_channel;
  for (std::size_t i = 0; i < r.size(); i += 97) {
    EXPECT_NEAR(r[i], log.motion.r((*log.time)[i]) / kDegree, 1e-9);
  }
}

TEST_P(SideslipGps, RateFormAgreesToDifferentiationError) {
  const Log log = vbox_log(turn(GetParam()), 20.0);
  const auto out = sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}, {"method", "rate"}});
  EXPECT_LT(compare(log, *out.channels[0], 0.0, 20.0).max, 2e-3);
}

TEST_P(SideslipGps, FindsTheStraightByItself) {
  const Log log = vbox_log(turn(GetParam()), 20.0);
  const auto out = sideslip(log);
  EXPECT_NEAR(out.values.at("anchor_start").value, 0.0, 1e-12);
  EXPECT_GT(out.values.at("anchor_end").value, 4.9);
  EXPECT_LT(out.values.at("anchor_end").value, 5.2);
  EXPECT_NEAR(out.values.at("gyro_bias").value, -kBias, 1e-4);
  EXPECT_LT(compare(log, *out.channels[0], 0.0, 20.0).max, 5e-3);
}

TEST_P(SideslipGps, NeverIntegratesAcrossADropout) {
  // Dropout in the steady turn: the part after it has no straight to anchor on.
  const Log log = vbox_log(turn(GetParam()), 20.0, 12.0, 12.5);
  const auto out = sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}});
  EXPECT_LT(compare(log, *out.channels[0], 0.0, 11.99).max, kTrapezoid);
  const Error after = compare(log, *out.channels[0], 12.0, 20.0);
  EXPECT_EQ(after.nan, 801u);
  EXPECT_EQ(out.values.at("unanchored_segments").value, 1.0);
}

TEST_P(SideslipGps, BridgesAShortDropoutWithTheGyroWhenAsked) {
  const Log log = vbox_log(turn(GetParam()), 20.0, 12.0, 12.5);
  const auto out = sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}, {"bridge_gaps", 1.0}});
  const Error gap = compare(log, *out.channels[0], 12.0, 12.49);
  EXPECT_EQ(gap.nan, 50u);
  EXPECT_LT(compare(log, *out.channels[0], 12.5, 20.0).max, 1e-6);
  EXPECT_EQ(out.values.at("unanchored_segments").value, 0.0);
}

TEST_P(SideslipGps, DriftCorrectionRemovesAnUnestimatedBias) {
  TurnManoeuvre m = turn(GetParam());
  m.turn_out = 12.0;
  const Log log = vbox_log(m, 24.0);
  const auto raw = sideslip(log, {{"estimate_bias", 0.0}});
  EXPECT_GT(compare(log, *raw.channels[0], 0.0, 24.0).max, 0.3);
  const auto fixed = sideslip(log, {{"estimate_bias", 0.0}, {"drift_correction", 1.0}});
  EXPECT_NEAR(fixed.values.at("drift_rate").value, kBias, 1e-3);  // added back, ISO
  EXPECT_LT(compare(log, *fixed.channels[0], 0.0, 24.0).max, 0.01);
  const auto manual = sideslip(log, {{"estimate_bias", 0.0},
                                     {"drift_correction", 1.0},
                                     {"t_start", 0.5},
                                     {"t_end", 4.5},
                                     {"drift_t_start", 19.5},
                                     {"drift_t_end", 23.5}});
  EXPECT_LT(compare(log, *manual.channels[0], 0.0, 24.0).max, kTrapezoid);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, SideslipGps, ::testing::Values(1, -1),
                         [](const auto& p) { return p.param > 0 ? "Left" : "Right"; });

TEST(SideslipGpsConventions, IsoInputsGiveTheSameAnswerAsVbox) {
  const Log vbox = vbox_log(turn(1), 20.0);
  // The same motion as ISO course (deg from East) and ISO yaw rate.
  std::vector<double> course, yaw;
  for (std::size_t i = 0; i < vbox.time->size(); ++i) {
    const double t = (*vbox.time)[i];
    course.push_back(std::remainder(vbox.motion.course(t) / kDegree, 360.0));
    yaw.push_back(vbox.motion.r(t) / kDegree - kBias);
  }
  Log iso = vbox;
  iso.heading = make_channel("course", "deg", SignConvention::kIso8855, vbox.time, course);
  iso.yaw_rate = make_channel("r", "deg/s", SignConvention::kNone, vbox.time, yaw);
  const Params p{{"t_start", 0.5}, {"t_end", 4.5}};
  const mathchan::ChannelPtr a_channel = sideslip(vbox, p).channels[0];
  const auto& a = *a_channel;
  const mathchan::ChannelPtr b_channel = sideslip(iso, p).channels[0];
  const auto& b = *b_channel;
  for (std::size_t i = 0; i < a.size(); i += 50) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
}

TEST(SideslipGpsErrors, SaysWhenThereIsNoStraight) {
  TurnManoeuvre m = turn(1);
  m.turn_in = 0.0;
  const Log log = vbox_log(m, 10.0);
  try {
    (void)sideslip(log);
    FAIL() << "a run without a straight was anchored";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("operator 'sideslip_gps': found no straight-running window"));
    EXPECT_THAT(e.what(), HasSubstr("give the anchor window with 't_start' and 't_end'"));
  }
}

TEST(SideslipGpsErrors, RefusesAnAnchorAcrossADropout) {
  const Log log = vbox_log(turn(1), 20.0, 2.0, 2.5);
  try {
    (void)sideslip(log, {{"t_start", 0.5}, {"t_end", 4.5}});
    FAIL() << "an anchor across a dropout was accepted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("window 0.5 s to 4.5 s ('t_start', 't_end') is not inside "
                                    "one valid segment"));
  }
}

TEST(SideslipGpsErrors, RefusesAnUnknownMethodAndHalfAWindow) {
  const Log log = vbox_log(turn(1), 10.0);
  EXPECT_THROW((void)sideslip(log, {{"method", "magic"}}), OperatorError);
  try {
    (void)sideslip(log, {{"t_start", 0.5}});
    FAIL() << "a window without an end was accepted";
  } catch (const OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("give both 't_start' and 't_end' or neither"));
  }
}
