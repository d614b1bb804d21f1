#include "vehicle/register_vehicle.hpp"

#include "vehicle/vehicle_operators.hpp"

namespace mathchan {

void register_vehicle(Registry& registry) {
  using namespace vehicle;
  for (auto make :
       {radius_of_turn_operator, curvature_operator, path_radius_operator,
        lateral_acceleration_operator, radius_at_point_operator, speed_at_point_operator,
        sideslip_at_point_operator, radius_cosine_rule_operator, sideslip_gps_operator,
        radius_at_point_one_antenna_operator, sideslip_dual_antenna_operator,
        sideslip_optical_operator, local_position_operator, local_east_operator,
        local_north_operator, circle_fit_operator}) {
    registry.add(make());
  }
}

}  // namespace mathchan
