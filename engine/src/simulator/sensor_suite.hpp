#pragma once

#include <cstdint>
#include <vector>

#include "mathchan/dataset.hpp"
#include "simulator/motion.hpp"
#include "simulator/rig.hpp"

namespace mathchan::sim {

/// Noise, bias and timing of every simulated sensor (set any of them to 0 for exact logs).
struct SensorSuite {
  std::uint64_t seed = 1;
  double latitude = 52.0;   ///< deg North of the local origin
  double longitude = -1.0;  ///< deg East of the local origin (the log writes West positive)
  double height = 100.0;    ///< m
  double satellites = 12.0;
  double gps_latency = 0.0;            ///< s, GPS outputs show the motion this long ago
  double gps_velocity_noise = 0.03;    ///< m/s per horizontal component (heading noise ~ this/V)
  double gps_position_noise = 0.02;    ///< m per horizontal component
  double gps_height_noise = 0.05;      ///< m
  double gps_dropouts = 0.0;           ///< number of dropouts, placed at seeded random times
  double gps_dropout_duration = 0.5;   ///< s each
  double dual_heading_noise = 0.05;    ///< deg, True_Head
  double imu_yaw_bias = 0.1;           ///< deg/s, added to the logged (clockwise) YawRate
  double imu_yaw_scale_error = 0.005;  ///< ratio, YawRate = (1 + e) * true rate
  double imu_yaw_noise = 0.05;         ///< deg/s per sample
  double imu_accel_bias = 0.002;       ///< g
  double imu_accel_noise = 0.005;      ///< g per sample
  double optical_noise = 0.05;         ///< km/h per component
  double steering_noise = 0.05;        ///< deg
};

/// What the logger recorded at `time`: VBOX channel names, units and sign conventions.
/// `gps_valid` receives 1 or 0 per sample (0 during a dropout).
[[nodiscard]] Dataset record_log(const Motion& motion, const Rig& rig, const SensorSuite& sensors,
                                 double steering_ratio, const TimeBasePtr& time,
                                 std::vector<double>& gps_valid);

}  // namespace mathchan::sim
