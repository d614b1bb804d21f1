#pragma once

#include "command.hpp"

namespace mathchan::cli {

// One factory per sub-command, each in its own <name>_command.cpp.
Command operators_command();
Command run_command();
Command info_command();
Command convert_command();
Command graph_command();
Command eval_command();

}  // namespace mathchan::cli
