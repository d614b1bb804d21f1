#include "signal/register_signal.hpp"

#include "signal/signal_operators.hpp"

namespace mathchan {

void register_signal(Registry& registry) { registry.add(signal::derivative_operator()); }

}  // namespace mathchan
