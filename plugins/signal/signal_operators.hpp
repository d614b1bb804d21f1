#pragma once

#include "mathchan/registry.hpp"

// One factory per operator of the group, each defined in its own source file.
namespace mathchan::signal {

Operator derivative_operator();

}  // namespace mathchan::signal
