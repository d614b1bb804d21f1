// channels/radius_of_turn.ch: the exact radius of turn at the antenna and at a body point.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "channels/circle_log.hpp"
#include "mathchan/graph.hpp"
#include "support/test_paths.hpp"
#include "vehicle/register_vehicle.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::Graph;
using mathchan::GraphOptions;
using mathchan::Operator;
using mathchan::OperatorArgs;
using mathchan::OperatorResult;
using mathchan::Registry;
using mathchan::test::circle_log;

namespace {

std::string channel_file() { return mathchan::test::source_dir() + "/channels/radius_of_turn.ch"; }

// Test doubles with the vehicle operators' signatures, for the graph mechanics only: they
// return their inputs and parameters so the test sees what the graph passed.
Operator double_of(const std::string& name, std::vector<mathchan::InputSpec> inputs,
                   std::vector<mathchan::ParamSpec> params) {
  mathchan::OperatorInfo meta;
  meta.name = name;
  meta.group = "test";
  meta.summary = "Stand in for the vehicle operator";
  meta.inputs = std::move(inputs);
  meta.params = std::move(params);
  return {meta, [](const OperatorArgs& args) {
            const auto& speed = args.inputs.at(0);
            const auto& yaw = args.inputs.at(1);
            const bool has_sideslip = args.inputs.size() > 2 && args.inputs[2];
            std::vector<double> v(speed->size());
            for (std::size_t i = 0; i < v.size(); ++i) {
              // speed (m/s) * 1e6 + yaw (deg/s) * 1e3 + sideslip (deg), then dx*10 + dy.
              v[i] =
                  (*speed)[i] * 1e6 + (*yaw)[i] * 1e3 + (has_sideslip ? (*args.inputs[2])[i] : 0.0);
              if (args.params.contains("dx"))
                v[i] += args.params.number("dx") * 10 + args.params.number("dy");
            }
            ChannelInfo info;
            info.name = "double";
            info.unit = "m";
            return OperatorResult{{Channel::create(info, speed->time_base(), v)}, {}};
          }};
}

Registry doubles() {
  Registry registry;
  registry.add(double_of("radius_of_turn",
                         {{"speed", "m/s", "", false}, {"yaw_rate", "deg/s", "", false}},
                         {{"straight_curvature", "1/m", 1e-4, ""}, {"min_speed", "m/s", 0.5, ""}}));
  registry.add(double_of("radius_at_point",
                         {{"speed", "m/s", "", false},
                          {"yaw_rate", "deg/s", "", false},
                          {"sideslip", "deg", "", true}},
                         {{"dx", "m", 0.0, ""},
                          {"dy", "m", 0.0, ""},
                          {"straight_curvature", "1/m", 1e-4, ""},
                          {"min_speed", "m/s", 0.5, ""},
                          {"absolute", "", 0.0, ""}}));
  return registry;
}

}  // namespace

TEST(RadiusOfTurnChannels, GraphPassesSpeedYawRateSideslipAndOffsets) {
  const Registry registry = doubles();
  const auto circle = circle_log(true, 10.0, 5.0, 2.5, 3.8, 1.2, 400);
  GraphOptions options;
  options.constants = {{"dx", 2.0}, {"dy", -0.5}};
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}), options);
  const auto ref = graph.channel("radius_ref");
  const auto poi = graph.channel("radius_poi");
  const double yaw = 5.0 / 10.0 * 180.0 / std::numbers::pi;
  for (std::size_t i = 0; i < ref->size(); ++i) {
    ASSERT_NEAR((*ref)[i], 5.0 * 1e6 + yaw * 1e3, 1e-6);  // velocity converted from km/h
    // the sideslip input is True_Head - heading, wrapped: 2.5 deg everywhere, also across north
    ASSERT_NEAR((*poi)[i], 5.0 * 1e6 + yaw * 1e3 + 2.5 + 2.0 * 10 - 0.5, 1e-6) << i;
  }
  EXPECT_EQ(poi->info().attributes.at("inputs"), "velocity, YawRate, True_Head, heading");
  EXPECT_EQ(poi->info().attributes.at("parameters"),
            "dx=2, dy=-0.5, radius_at_point.dx=2, radius_at_point.dy=-0.5");
  EXPECT_EQ(ref->info().convention, mathchan::SignConvention::kIso8855);
  EXPECT_THAT(poi->info().description, ::testing::HasSubstr("instead of radius_a"));
}

TEST(RadiusOfTurnChannels, GraphHasOneNodePerOperatorCall) {
  const Registry registry = doubles();
  const auto circle = circle_log(true, 10.0, 5.0, 0.0, 3.8, 1.2, 10);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}));
  std::vector<std::string> ids;
  for (const auto& node : graph.nodes()) ids.push_back(node.id);
  EXPECT_THAT(
      ids, ::testing::IsSupersetOf({"radius_ref/radius_of_turn#1", "radius_poi/radius_at_point#1",
                                    "radius_poi/radius_at_point#1.sideslip"}));
}

namespace {

Registry vehicle_registry() {
  Registry registry;
  mathchan::register_vehicle(registry);
  return registry;
}

// The channel file with the real vehicle operators against the analytic circle: the distance
// of the body point to the centre of the circle, computed from world positions.
void expect_exact_radii(bool clockwise, double sideslip_deg, double dx, double dy) {
  const Registry registry = vehicle_registry();
  const auto circle = circle_log(clockwise, 40.0, 15.0, sideslip_deg, dx, dy, 1500);
  GraphOptions options;
  options.constants = {{"dx", dx}, {"dy", dy}};
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}), options);
  const auto ref = graph.channel("radius_ref");
  const auto poi = graph.channel("radius_poi");
  const double sign = clockwise ? -1.0 : 1.0;  // ISO: + for a left (anticlockwise) turn
  ASSERT_EQ(poi->size(), circle.truth.size());
  for (std::size_t i = 0; i < poi->size(); ++i) {
    ASSERT_NEAR((*ref)[i], sign * 40.0, 40.0 * 1e-12) << i;
    ASSERT_NEAR((*poi)[i], sign * circle.truth[i], circle.truth[i] * 1e-9) << i;
  }
}

}  // namespace

TEST(RadiusOfTurnChannels, ExactAtAFrontCornerInAClockwiseTurn) {
  expect_exact_radii(true, 2.5, 3.8, 1.2);
}

TEST(RadiusOfTurnChannels, ExactAtAFrontCornerInAnAnticlockwiseTurn) {
  expect_exact_radii(false, -2.5, 3.8, 1.2);
}

TEST(RadiusOfTurnChannels, ExactAtARearCornerOnTheRightInBothDirections) {
  expect_exact_radii(true, 4.0, -2.1, -0.9);
  expect_exact_radii(false, -4.0, -2.1, -0.9);
}

TEST(RadiusOfTurnChannels, DefaultConstantsAreTheFileOnes) {
  const Registry registry = vehicle_registry();
  const auto circle = circle_log(false, 40.0, 15.0, 1.0, 3.8, 1.2, 200);
  Graph graph(registry, circle.log, mathchan::load_channel_files({channel_file()}));
  const auto poi = graph.channel("radius_poi");
  for (std::size_t i = 0; i < poi->size(); ++i) {
    ASSERT_NEAR((*poi)[i], circle.truth[i], circle.truth[i] * 1e-9) << i;
  }
}
