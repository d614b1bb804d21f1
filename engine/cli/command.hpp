#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mathchan/log_io.hpp"
#include "mathchan/registry.hpp"

namespace mathchan::cli {

/// What every sub-command may use. The registry is filled (built-ins, then plugin folders) after
/// the command line is parsed and before the selected command runs.
struct Context {
  Registry& registry;
  std::ostream& out;  ///< data and results for people or pipelines
  std::ostream& err;  ///< progress and diagnostics
  bool quiet = false;
  bool verbose = false;
  /// How every command reads logs: the global --producer, --convention, --unit, --time-column.
  ReadOptions read_options;
};

/// Runs a parsed sub-command and returns the process exit code.
using Action = std::function<int()>;

/// One row of the dispatch table: `define` adds the sub-command's options to `app` and returns
/// the action that runs it.
struct Command {
  std::string name;
  std::string summary;
  std::function<Action(CLI::App& app, Context& context)> define;
};

/// Every sub-command, in the order `mathchan --help` lists them.
[[nodiscard]] std::vector<Command> all_commands();

}  // namespace mathchan::cli
