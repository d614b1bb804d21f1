#include "mathchan/plugin.hpp"
#include "signal/register_signal.hpp"

MATHCHAN_DEFINE_PLUGIN(mathchan::register_signal)
