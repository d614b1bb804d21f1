#pragma once

// A small log the channel-file, expression and Lua targets evaluate against.

#include <cmath>
#include <string>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/registry.hpp"
#include "signal/register_signal.hpp"
#include "vehicle/register_vehicle.hpp"

namespace mathchan::fuzz {

/// 32 samples at 10 Hz of speed [km/h], yaw [deg/s], heading [deg] and x [m], with a NaN, an
/// infinity, zeros and a sign change among them.
[[nodiscard]] inline std::vector<double> sample_values(double scale) {
  std::vector<double> v(32);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = scale * (static_cast<double>(i) - 8.0);
  v[3] = std::nan("");
  v[5] = 0.0;
  v[7] = scale > 0 ? INFINITY : -INFINITY;
  return v;
}

[[nodiscard]] inline Dataset sample_log(const std::string& path) {
  FileMetadata meta;
  meta.source_path = path;
  meta.format = "vbo";
  meta.producer = "vbox";
  Dataset log(meta);
  const auto time = TimeBase::uniform(32, 10.0);
  const auto add = [&](const char* name, const char* unit, double scale) {
    log.add(Channel::create({.name = name,
                             .unit = unit,
                             .original_name = "",
                             .convention = {},
                             .description = "",
                             .attributes = {}},
                            time, sample_values(scale)));
  };
  add("speed", "km/h", 3.5);
  add("yaw", "deg/s", -1.25);
  add("heading", "deg", 11.0);
  add("x", "m", 0.5);
  return log;
}

/// The registry with the built-in operator groups, made once.
[[nodiscard]] inline const Registry& builtin_registry() {
  static Registry registry;
  static const bool registered = [] {
    register_signal(registry);
    register_vehicle(registry);
    return true;
  }();
  (void)registered;
  return registry;
}

}  // namespace mathchan::fuzz
