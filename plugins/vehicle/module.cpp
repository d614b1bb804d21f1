#include "mathchan/plugin.hpp"
#include "vehicle/register_vehicle.hpp"

MATHCHAN_DEFINE_PLUGIN(mathchan::register_vehicle)
