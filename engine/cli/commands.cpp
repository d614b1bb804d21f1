#include "commands.hpp"

namespace mathchan::cli {

std::vector<Command> all_commands() {
  return {
      operators_command(),
      run_command(),
      info_command(),
      convert_command(),
      eval_command(),
      graph_command(),
  };
}

}  // namespace mathchan::cli
