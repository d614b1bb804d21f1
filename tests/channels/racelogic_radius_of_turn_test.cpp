// channels/racelogic_radius_of_turn.ch: the app note's formulas run verbatim, checked against a
// rigid body on a circle built analytically.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "channels/circle_log.hpp"
#include "mathchan/graph.hpp"
#include "support/test_paths.hpp"

using mathchan::Graph;
using mathchan::GraphOptions;
using mathchan::Registry;
using mathchan::test::circle_log;

namespace {

constexpr double kDx = 3.8;
constexpr double kDy = 1.2;
// km/h -> m/s as 0.2777 and deg/s -> rad/s as 0.0174: b comes out 0.278 % too large.
const double kConstantsBias = (0.2777 * 3.6) / (0.0174 * 180.0 / std::numbers::pi) - 1.0;

std::string channel_file() {
  return mathchan::test::source_dir() + "/channels/racelogic_radius_of_turn.ch";
}

GraphOptions exact_distance() {
  GraphOptions options;
  options.constants = {{"dx", kDx}, {"dy", kDy}, {"c", std::hypot(kDx, kDy)}};
  return options;
}

double relative(double got, double want) { return got / want - 1.0; }

}  // namespace

TEST(RacelogicRadiusOfTurn, ConstantsCostTheDocumentedQuarterPercent) {
  EXPECT_NEAR(kConstantsBias, 0.0028, 0.0001);
}

TEST(RacelogicRadiusOfTurn, VerbatimFormulasMatchTheTruthOnAClockwiseCircle) {
  Registry registry;
  const auto circle = circle_log(true, 10.764, 18.7 / 3.6, 2.5, kDx, kDy);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}),
              exact_distance());
  const auto out = graph.evaluate();
  EXPECT_TRUE(graph.warnings().empty()) << graph.warnings().front();
  const auto& radius_b = *out.at("radius_b");
  const auto& radius_a = *out.at("radius_a");
  for (std::size_t i = 0; i < radius_a.size(); ++i) {
    // b is exactly V/r apart from the constants; a inherits at most their 0.28 %.
    ASSERT_NEAR(relative(radius_b[i], circle.reference_radius), kConstantsBias, 1e-9) << i;
    ASSERT_GT(relative(radius_a[i], circle.truth[i]), 0.0) << i;
    ASSERT_LE(relative(radius_a[i], circle.truth[i]), kConstantsBias) << i;
  }
  // The point is outside the antenna's circle in a right turn (front left of the car).
  EXPECT_NEAR(circle.truth[0], 12.409, 0.001);
}

TEST(RacelogicRadiusOfTurn, AngleASpikesAcrossNorthButCosineHidesIt) {
  Registry registry;
  const auto circle = circle_log(true, 10.764, 18.7 / 3.6, 2.5, kDx, kDy);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}),
              exact_distance());
  const auto angle = graph.channel("angle_A");
  double smallest = 1e9;
  double largest = -1e9;
  for (double a : angle->values()) {
    smallest = std::min(smallest, a);
    largest = std::max(largest, a);
  }
  const double steady = 90.0 - 2.5 + std::atan(kDy / kDx) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(smallest, steady, 1e-9);
  EXPECT_NEAR(largest, steady + 360.0, 1e-9);  // True_Head wrapped past 360 before heading
}

TEST(RacelogicRadiusOfTurn, VerbatimRadiusBIsNegativeOnAnAnticlockwiseRun) {
  Registry registry;
  const auto circle = circle_log(false, 10.764, 18.7 / 3.6, 2.5, kDx, kDy);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}),
              exact_distance());
  const auto radius_b = graph.channel("radius_b");
  for (double b : radius_b->values()) {
    ASSERT_NEAR(b, -circle.reference_radius * (1.0 + kConstantsBias), 1e-9);
  }
}

TEST(RacelogicRadiusOfTurn, AppNoteAnticlockwiseEditNeedsDyNegated) {
  // The app note: for anticlockwise runs swap the headings and invert b. Done alone, radius a
  // is 21.6 % off at the front left point; with dy negated as well it is right again.
  const auto circle = circle_log(false, 10.764, 18.7 / 3.6, 2.5, kDx, kDy);
  auto edited = mathchan::load_channel_files({channel_file()});
  for (auto& def : edited.back().channels) {
    if (def.name == "angle_A") def.expression = "90-(D-YK)+ARCTAN(dy/dx)";
    if (def.name == "radius_b") def.expression = "-((C*0.2777)/(YQ*0.0174))";
  }
  Registry registry;
  Graph as_published(registry, circle.log, edited, exact_distance());
  GraphOptions flipped = exact_distance();
  flipped.constants["dy"] = -kDy;
  Graph with_dy_negated(registry, circle.log, edited, flipped);
  const auto wrong = as_published.channel("radius_a");
  const auto right = with_dy_negated.channel("radius_a");
  for (std::size_t i = 0; i < wrong->size(); ++i) {
    ASSERT_GT(relative((*wrong)[i], circle.truth[i]), 0.20) << i;
    ASSERT_GT(relative((*right)[i], circle.truth[i]), 0.0) << i;
    ASSERT_LE(relative((*right)[i], circle.truth[i]), kConstantsBias) << i;
  }
}

TEST(RacelogicRadiusOfTurn, ChannelsCarryProvenance) {
  Registry registry;
  const auto circle = circle_log(true, 10.0, 5.0, 0.0, kDx, kDy, 10);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}));
  const auto a = graph.channel("radius_a");
  EXPECT_EQ(a->info().attributes.at("definition"), "SQRT((c^2)+(YY^2)-2*c*YY*cos(YX))");
  EXPECT_EQ(a->info().attributes.at("inputs"), "radius_b, angle_A");
  EXPECT_EQ(a->info().attributes.at("parameters"), "c=3.99");
  EXPECT_EQ(a->info().attributes.at("dialect"), "vbox");
  EXPECT_THAT(a->info().description, ::testing::HasSubstr("radius_poi"));
}
