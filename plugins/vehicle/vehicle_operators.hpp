#pragma once

#include "mathchan/registry.hpp"

// One factory per operator of the group; the source file that defines each is named after the
// topic it belongs to.
namespace mathchan::vehicle {

// turn_radius.cpp
Operator radius_of_turn_operator();
Operator curvature_operator();
Operator path_radius_operator();
Operator lateral_acceleration_operator();

// body_point.cpp
Operator radius_at_point_operator();
Operator speed_at_point_operator();
Operator sideslip_at_point_operator();
Operator radius_cosine_rule_operator();

// sideslip_gps.cpp
Operator sideslip_gps_operator();
Operator radius_at_point_one_antenna_operator();

// sideslip_sensors.cpp
Operator sideslip_dual_antenna_operator();
Operator sideslip_optical_operator();

// local_position.cpp
Operator local_position_operator();
Operator local_east_operator();
Operator local_north_operator();

// circle_fit.cpp
Operator circle_fit_operator();

}  // namespace mathchan::vehicle
