#pragma once

#include <vector>

#include "mathchan/dataset.hpp"
#include "simulator/motion.hpp"
#include "simulator/rig.hpp"

namespace mathchan::sim {

/// The exact kinematics at `time` (names and conventions in docs/simulator.md).
[[nodiscard]] Dataset record_truth(const Motion& motion, const Rig& rig, double steering_ratio,
                                   const TimeBasePtr& time, const std::vector<double>& gps_valid);

}  // namespace mathchan::sim
