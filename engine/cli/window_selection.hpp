#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "log_session.hpp"
#include "mathchan/registry.hpp"

namespace mathchan::cli {

/// `--from/--to`, `--where` and `--steady` as the user gave them.
struct WindowOptions {
  std::optional<double> from;
  std::optional<double> to;
  std::string where;
  bool steady = false;
  std::vector<std::string> steady_on;
  std::vector<double> tolerance{1.0};
  double min_duration = 2.0;
};

/// Adds the window options to a sub-command.
void add_window_options(CLI::App& app, WindowOptions& options);

/// The window a command works on.
struct SelectedWindow {
  double from = 0.0;  ///< seconds
  double to = 0.0;
  ChannelPtr mask;     ///< 1 where a --where condition holds; null otherwise
  std::string kind;    ///< "log", "time", "where" or "steady"
  std::string detail;  ///< the condition, or what was steady
};

/// The channels named (inputs or definitions; GraphError with the nearest names), or every
/// channel of the evaluated dataset when `names` is empty.
[[nodiscard]] std::vector<ChannelPtr> selected_channels(LogSession& session,
                                                        const std::vector<std::string>& names);

/// Resolves the options on one log: the whole log by default; --from/--to clamp it; --where
/// adds a condition mask; --steady takes the longest window in which the --steady-on channels
/// (up to four) stay within ±--tolerance for at least --min-duration (the registry's
/// steady_state operator).
/// Throws UsageError for an empty window or contradictory options.
[[nodiscard]] SelectedWindow select_window(const Registry& registry, LogSession& session,
                                           const std::vector<ChannelPtr>& channels,
                                           const WindowOptions& options);

[[nodiscard]] nlohmann::json window_json(const SelectedWindow& window);
/// "window 1.5 s to 9 s (7.5 s) where velocity > 20", for people.
[[nodiscard]] std::string describe_window(const SelectedWindow& window);

}  // namespace mathchan::cli
