#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mathchan/log_io.hpp"

namespace mathchan::cli {

/// The global options that say how logs are read, as typed.
struct ReadSettings {
  std::string producer;
  std::vector<std::string> conventions;  ///< "CHANNEL=CONVENTION"
  std::vector<std::string> units;        ///< "CHANNEL=UNIT"
  std::string time_column;
};

/// Adds --producer, --convention, --unit and --time-column to the top-level command line.
void add_read_options(CLI::App& app, ReadSettings& settings);

/// The reader options of `settings`; throws UsageError for a malformed assignment or an unknown
/// sign convention (an unknown producer is refused by the reader, naming the valid ones).
[[nodiscard]] ReadOptions read_options_from(const ReadSettings& settings);

}  // namespace mathchan::cli
