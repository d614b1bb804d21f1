#include "report_checks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "batch.hpp"
#include "diagnostics.hpp"
#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/script.hpp"
#include "measure_table.hpp"
#include "terminal.hpp"

namespace mathchan::cli {

namespace {

std::string with_unit(double value, const std::string& unit) {
  return unit.empty() ? format_number(value) : fmt::format("{} {}", format_number(value), unit);
}

nlohmann::json param_json(const ParamValue& value) {
  if (const auto* n = std::get_if<double>(&value)) return *n;
  const auto& text = std::get<std::string>(value);
  if (text == "true") return true;
  if (text == "false") return false;
  return text;
}

nlohmann::json number_json(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace

nlohmann::json script_report_json(const ScriptReport& report) {
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [name, value] : report.parameters) parameters[name] = param_json(value);
  nlohmann::json values = nlohmann::json::object();
  for (const auto& v : report.values) {
    values[v.name] = {{"value", number_json(v.value)}, {"unit", v.unit}};
  }
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : report.checks) {
    checks.push_back({{"name", c.name},
                      {"clause", c.clause},
                      {"value", number_json(c.value)},
                      {"limit", number_json(c.limit)},
                      {"unit", c.unit},
                      {"pass", c.pass}});
  }
  nlohmann::json tables = nlohmann::json::array();
  for (const auto& t : report.tables) {
    tables.push_back({{"title", t.title}, {"columns", t.columns}, {"rows", t.rows}});
  }
  return {{"script", report.script},
          {"inputs", report.inputs},
          {"parameters", parameters},
          {"values", values},
          {"checks", checks},
          {"tables", tables},
          {"verdict", report.passed() ? "pass" : "fail"}};
}

std::string key_values(const ScriptReport& report) {
  std::string values;
  for (const auto& v : report.values) {
    if (!values.empty()) values += ", ";
    values += fmt::format("{} = {}", v.name, with_unit(v.value, v.unit));
  }
  return values;
}

void check_script_settings(const Registry& registry, const std::string& script,
                           const std::vector<std::string>& set) {
  if (set.empty()) return;
  const ScriptInfo info = describe_script(script, registry);
  std::vector<std::string> names;
  for (const auto& p : info.params) names.push_back(p.name);
  for (const auto& item : set) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(
          fmt::format("--set '{}' is not KEY=VALUE; write e.g. --set radius=25", item));
    }
    const std::string key = item.substr(0, eq);
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw UsageError(
          fmt::format("script '{}' has no parameter '{}'{}; 'mathchan run {} --help' "
                      "lists them",
                      script, key, did_you_mean(nearest_names(key, names)), script));
    }
  }
}

ScriptReport run_script_noted(const Context& context, const std::string& script,
                              const ScriptOptions& options) {
  const Stopwatch watch;
  ScriptReport report = run_script(script, context.registry, options);
  if (verbose(context)) {
    std::size_t failed = 0;
    for (const auto& check : report.checks) failed += check.pass ? 0 : 1;
    note(context, fmt::format("ran '{}' on {} in {:.3f} s: {}, {} ({} failed), verdict {}", script,
                              count_text(options.logs.size(), "log"), watch.seconds(),
                              count_text(report.values.size(), "value"),
                              count_text(report.checks.size(), "check"), failed,
                              report.passed() ? "PASS" : "FAIL"));
  }
  return report;
}

ScriptOutcome run_checks(const Context& context, const std::string& script, const std::string& log,
                         const std::vector<std::string>& set) {
  ScriptOptions options;
  options.logs = {log};
  for (const auto& item : set) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(
          fmt::format("--set '{}' is not KEY=VALUE; write e.g. --set radius=25", item));
    }
    options.set[item.substr(0, eq)] = item.substr(eq + 1);
  }
  options.open_log = [&context](const std::string& path) { return read_input_log(context, path); };
  options.print = [](const std::string&) {};
  const ScriptReport report = run_script_noted(context, script, options);
  ScriptOutcome outcome;
  outcome.passed = report.passed();
  outcome.json = script_report_json(report);
  for (const auto& c : report.checks) {
    ReportCheck check;
    check.name = c.name;
    check.passed = c.pass;
    check.value = with_unit(c.value, c.unit);
    check.limit =
        c.comparison.empty() ? "" : fmt::format("{} {}", c.comparison, with_unit(c.limit, c.unit));
    check.detail = c.clause;
    outcome.checks.push_back(std::move(check));
  }
  outcome.key_values = key_values(report);
  return outcome;
}

std::string summary_table(const std::vector<SummaryRow>& rows, bool colour) {
  const bool verdicts =
      std::any_of(rows.begin(), rows.end(), [](const SummaryRow& r) { return !r.verdict.empty(); });
  std::vector<std::vector<std::string>> cells{{"file", "samples", "duration [s]"}};
  if (verdicts) {
    cells[0].push_back("verdict");
    cells[0].push_back("key values");
  }
  for (const auto& r : rows) {
    const bool errored = r.verdict == "ERROR";  // nothing was read
    std::vector<std::string> line{r.file, errored ? "-" : std::to_string(r.samples),
                                  errored ? "-" : format_number(r.duration)};
    if (verdicts) {
      line.push_back(r.verdict);
      line.push_back(r.key_values);
    }
    cells.push_back(std::move(line));
  }
  std::vector<std::size_t> widths(cells[0].size(), 0);
  for (const auto& line : cells)
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  std::string out;
  for (std::size_t l = 0; l < cells.size(); ++l) {
    const auto& line = cells[l];
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c) {
      const std::string pad(widths[c] - line[c].size(), ' ');
      std::string cell = line[c];
      if (c == 3 && l > 0) cell = coloured_verdict(cell, cell == "PASS", colour);
      if (c > 0) text += "  ";
      text += (c == 1 || c == 2) ? pad + cell : cell + pad;
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text + '\n';
  }
  return out;
}

}  // namespace mathchan::cli
