#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"
#include "mathchan/registry.hpp"

namespace mathchan {

/// The kind of value a script parameter holds.
enum class ScriptParamType {
  kNumber,   ///< a number; `--set k=2.5`
  kString,   ///< a text; `--set k=left`
  kBoolean,  ///< true/false (also yes/no, on/off, 1/0)
  kInput,    ///< a file the script may read; naming it with --set grants the access
  kOutput,   ///< a file the script may write; naming it with --set grants the access
};

/// "number", "string", "boolean", "input" or "output".
[[nodiscard]] MATHCHAN_API std::string_view to_string(ScriptParamType type) noexcept;

/// A parameter a script declares at its top with `mathchan.params{...}`.
struct ScriptParam {
  std::string name;
  ScriptParamType type = ScriptParamType::kNumber;
  /// The default as the text `--set` would give; nullopt when the parameter has none (it is then
  /// nil in the script unless set).
  std::optional<std::string> default_value;
  std::string unit;  ///< unit of a number ("" = none)
  std::string description;
};

/// What `mathchan run SCRIPT --help` shows: the script's header comment and its parameters.
struct ScriptInfo {
  std::string path;
  std::string chunk_name;  ///< "scripts/NAME.lua": the name error messages use
  std::string header;      ///< the leading `--` comment lines without the dashes
  std::vector<ScriptParam> params;
};

/// A number the script reports with `mathchan.value`.
struct ScriptValue {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string description;
};

/// A pass/fail check the script reports with `mathchan.check`.
struct ScriptCheck {
  std::string name;
  std::string clause;      ///< the regulation or standard clause, e.g. "UN R79 6.3.2"
  double value = 0.0;      ///< the measured quantity
  double limit = 0.0;      ///< the limit it is compared with
  std::string comparison;  ///< "<=", "<", ">=", ">" or "" when the script decided `pass` itself
  std::string unit;
  bool pass = false;
  /// How far inside the limit the value is (negative when outside); NaN without a comparison.
  [[nodiscard]] MATHCHAN_API double margin() const noexcept;
};

/// A table the script asks the report to show.
struct ScriptTable {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< cells as text, numbers already formatted
};

/// A plot the script asks the report to draw: channels over time (or over `x`), optionally
/// limited to a time window.
struct ScriptPlot {
  std::string title;
  std::vector<ChannelPtr> y;
  ChannelPtr x;  ///< null: plot over time
  std::optional<double> from;
  std::optional<double> to;
};

/// What one script run produced, in the order the script reported it.
struct ScriptReport {
  std::string script;               ///< the script's path as given
  std::vector<std::string> inputs;  ///< the logs named on the command line
  std::vector<std::pair<std::string, ParamValue>> parameters;  ///< every declared parameter
  std::vector<ScriptValue> values;
  std::vector<ScriptCheck> checks;
  std::vector<ScriptTable> tables;
  std::vector<ScriptPlot> plots;
  /// The logs the script opened, with the channels it added (for the report).
  std::vector<std::shared_ptr<const Dataset>> logs;
  /// The window of the script's last `mathchan.measure`, if any (the report's initial window).
  std::optional<std::pair<double, double>> measure_window;
  /// "pass" when every check passed (also when there are none), "fail" otherwise.
  [[nodiscard]] MATHCHAN_API bool passed() const noexcept;
};

/// Limits that stop a runaway or hostile script with a ScriptError.
struct ScriptLimits {
  std::uint64_t max_instructions = 2'000'000'000;  ///< Lua VM instructions (count hook)
  std::size_t max_memory_bytes = 512u << 20;       ///< Lua heap plus channels made by the script
};

/// How to run a script. Files: the script may read only `logs` and the values of `input`
/// parameters given with `set`, and write only the values of `output` parameters given with
/// `set` (never over an input).
struct ScriptOptions {
  std::vector<std::string> logs;
  std::map<std::string, std::string> set;  ///< `--set key=value`, checked against the params
  ScriptLimits limits;
  /// Reads a log the script opens (the CLI passes read_log). Null: opening a log is an error.
  std::function<Dataset(const std::string& path)> open_log;
  /// Writes a log for `mathchan.write_log` (the CLI passes write_log). Null: an error.
  std::function<void(const Dataset& dataset, const std::string& path)> write_log;
  /// Receives what the script prints with `print` (one call per line, without the newline).
  std::function<void(const std::string& line)> print;
};

/// Reads the script's header comment and runs it only up to its `mathchan.params{...}`
/// declaration (nothing else: no logs are opened). Throws FileError when the script cannot be
/// read and ScriptError when it fails before declaring its parameters.
[[nodiscard]] MATHCHAN_API ScriptInfo describe_script(const std::string& path,
                                                      const Registry& registry,
                                                      const ScriptLimits& limits = {});

/// Runs a script in the sandbox (docs/lua-api.md) and returns what it reported. Throws
/// UsageError for a `set` key the script does not declare or a value of the wrong type,
/// FileError when the script cannot be read, and ScriptError with
/// "scripts/NAME.lua:LINE: message" plus a traceback when the script fails, runs out of its
/// instruction budget or memory, or touches a file it was not given. An error raised by an
/// engine call inside the script keeps that error's exit code.
[[nodiscard]] MATHCHAN_API ScriptReport run_script(const std::string& path,
                                                   const Registry& registry,
                                                   const ScriptOptions& options);

}  // namespace mathchan
