#pragma once

#include "mathchan/registry.hpp"

namespace mathchan {

/// Adds the signal-processing operators (derivative, integral, filters, ...) to `registry`.
void register_signal(Registry& registry);

}  // namespace mathchan
