#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/registry.hpp"
#include "mathchan/report.hpp"
#include "mathchan/script.hpp"

namespace mathchan::cli {

/// What a test script said about one log, in the report's terms.
struct ScriptOutcome {
  std::vector<ReportCheck> checks;
  bool passed = true;
  std::string key_values;  ///< "R25-R5 = 0.55 m, ..." for the summary table
  nlohmann::json json;     ///< the run as `mathchan run SCRIPT LOG --json` writes it
};

/// A script run as `mathchan run --json` writes it (docs/cli.md): script, inputs, parameters,
/// values, checks, tables, verdict; a number that is not finite is null.
[[nodiscard]] nlohmann::json script_report_json(const ScriptReport& report);

/// The script's values as "name = value unit, ..." for a summary table.
[[nodiscard]] std::string key_values(const ScriptReport& report);

/// Checks once, before a batch runs `script` on many logs, that every `--set` item is
/// "key=value" and names a parameter the script declares (UsageError with the nearest names), so
/// a typo stops the batch instead of failing every run.
void check_script_settings(const Registry& registry, const std::string& script,
                           const std::vector<std::string>& set);

/// run_script() with the context's registry, noting with -v the time it took, the checks and
/// the verdict.
[[nodiscard]] ScriptReport run_script_noted(const Context& context, const std::string& script,
                                            const ScriptOptions& options);

/// Runs `script` on `log` (read with read_input_log()) in the sandbox with `--set` values
/// ("key=value"); the script cannot write logs.
/// ScriptError etc. propagate with their exit codes.
[[nodiscard]] ScriptOutcome run_checks(const Context& context, const std::string& script,
                                       const std::string& log, const std::vector<std::string>& set);

/// One line of the summary printed after a batch.
struct SummaryRow {
  std::string file;
  std::size_t samples = 0;
  double duration = 0.0;
  std::string verdict;  ///< "PASS", "FAIL", "ERROR" (samples and duration shown as "-") or ""
  std::string key_values;
};

/// The aligned summary table (file, samples, duration, verdict, key values); verdicts in colour
/// when `colour`.
[[nodiscard]] std::string summary_table(const std::vector<SummaryRow>& rows, bool colour);

}  // namespace mathchan::cli
