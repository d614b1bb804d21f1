#include "commands.hpp"

namespace mathchan::cli {

std::vector<Command> all_commands() {
  return {
      operators_command(),
      run_command(),
  };
}

}  // namespace mathchan::cli
