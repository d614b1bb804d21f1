#pragma once

#include "mathchan/registry.hpp"

namespace mathchan {

/// Adds the vehicle-dynamics operators (radius of turn, translation to body points, sideslip
/// from one-antenna GPS, dual antenna and optical sensors, local position, circle fit) to
/// `registry`. Inside they work in ISO 8855 axes; inputs are converted from the sign convention
/// their channel metadata states (see docs/vehicle.md).
void register_vehicle(Registry& registry);

}  // namespace mathchan
