#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "input_files.hpp"
#include "mathchan/atomic_file.hpp"
#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/measure.hpp"
#include "mathchan/report.hpp"
#include "mathchan/script.hpp"
#include "report_checks.hpp"
#include "terminal.hpp"

namespace mathchan::cli {

namespace {

// A limit given on the command line: a whole number above 0, said in words when it is not.
CLI::Validator positive_count(const char* what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (ec != std::errc() || ptr != end || value == 0) {
          return fmt::format("expected a whole number of {} above 0, got '{}'", what, text);
        }
        return "";
      },
      "POSITIVE");
}

struct RunOptions {
  std::vector<std::string> positional;  ///< SCRIPT LOG...
  std::vector<std::string> set;
  std::string json;
  std::string report;
  bool each = false;
  unsigned jobs = 0;
  bool help = false;
  std::uint64_t max_instructions = ScriptLimits{}.max_instructions;
  std::size_t max_memory_mib = ScriptLimits{}.max_memory_bytes >> 20;
};

std::map<std::string, std::string> parse_set(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(
          fmt::format("--set '{}' is not of the form key=value; e.g. --set max_growth=0.7", item));
    }
    const std::string key = item.substr(0, eq);
    if (out.contains(key)) throw UsageError(fmt::format("--set '{}' is given twice", key));
    out[key] = item.substr(eq + 1);
  }
  return out;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.4f}", v);
}

std::string with_unit(double v, const std::string& unit) {
  return unit.empty() ? number(v) : number(v) + " " + unit;
}

void print_help(std::ostream& out, const ScriptInfo& info) {
  out << "Usage: mathchan run " << info.path
      << " [LOG...] [--each] [--jobs N] [--set key=value ...] [--json OUT] [--report OUT.html]"
         "\n\n";
  out << info.header;
  if (!info.header.empty()) out << '\n';
  if (info.params.empty()) {
    out << "The script declares no parameters.\n";
    return;
  }
  out << "Parameters (--set key=value):\n";
  std::size_t width = 0;
  for (const auto& p : info.params) width = std::max(width, p.name.size());
  for (const auto& p : info.params) {
    std::string type(to_string(p.type));
    if (!p.unit.empty()) type += ", " + p.unit;
    out << "  " << p.name << std::string(width + 2 - p.name.size(), ' ') << p.description << " ("
        << type << "; default " << (p.default_value ? *p.default_value : "none") << ")\n";
  }
}

void print_human(std::ostream& out, const ScriptReport& report, bool colour) {
  out << "script   " << report.script << '\n';
  for (const auto& input : report.inputs) out << "input    " << input << '\n';
  if (!report.parameters.empty()) {
    out << "parameters";
    for (const auto& [name, value] : report.parameters)
      out << ' ' << name << '=' << to_string(value);
    out << '\n';
  }
  for (const auto& table : report.tables) {
    out << '\n' << table.title << '\n';
    std::vector<std::size_t> widths(table.columns.size());
    for (std::size_t i = 0; i < table.columns.size(); ++i) widths[i] = table.columns[i].size();
    for (const auto& row : table.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
    }
    const auto line = [&](const std::vector<std::string>& cells) {
      out << ' ';
      for (std::size_t i = 0; i < cells.size(); ++i) {
        out << ' ' << cells[i] << std::string(widths[i] - cells[i].size(), ' ');
      }
      out << '\n';
    };
    line(table.columns);
    for (const auto& row : table.rows) line(row);
  }
  if (!report.values.empty()) {
    out << "\nvalues\n";
    std::size_t width = 0;
    for (const auto& v : report.values) width = std::max(width, v.name.size());
    for (const auto& v : report.values) {
      out << "  " << v.name << std::string(width + 2 - v.name.size(), ' ')
          << with_unit(v.value, v.unit);
      if (!v.description.empty()) out << "  " << v.description;
      out << '\n';
    }
  }
  if (!report.checks.empty()) {
    out << "\nchecks\n";
    for (const auto& c : report.checks) {
      out << "  " << coloured_verdict(c.pass ? "PASS" : "FAIL", c.pass, colour) << "  " << c.name;
      if (!c.clause.empty()) out << " (" << c.clause << ")";
      out << ": " << with_unit(c.value, c.unit);
      if (!c.comparison.empty()) {
        out << ' ' << c.comparison << ' ' << with_unit(c.limit, c.unit) << ", margin "
            << with_unit(c.margin(), c.unit);
      }
      out << '\n';
    }
  }
  out << "\nverdict: "
      << coloured_verdict(report.passed() ? "PASS" : "FAIL", report.passed(), colour) << '\n';
}

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// Adds one run to an HTML report: each log the script opened with its plotted channels, the
// Measure table over the script's window, and the checks and verdict on the first log.
void add_to_report(ReportContent& content, const ScriptReport& report) {
  static const Dataset kNoLog;
  std::vector<const Dataset*> logs;
  for (const auto& log : report.logs) logs.push_back(log.get());
  if (logs.empty()) logs.push_back(&kNoLog);
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const Dataset& dataset = *logs[i];
    ReportLog section;
    section.name = dataset.metadata().source_path.empty()
                       ? file_name(report.script)
                       : file_name(dataset.metadata().source_path);
    section.dataset = &dataset;
    std::set<std::string> seen;
    std::optional<std::pair<double, double>> plot_window;
    for (const auto& plot : report.plots) {
      for (const auto& channel : plot.y) {
        const ChannelPtr in_log = dataset.find(channel->name());
        if (in_log && in_log->aligned_with(*channel) && seen.insert(channel->name()).second) {
          section.plot_channels.push_back(channel->name());
        }
      }
      if (!plot_window && plot.from && plot.to) plot_window = std::make_pair(*plot.from, *plot.to);
    }
    const auto window = report.measure_window ? report.measure_window : plot_window;
    const double inf = std::numeric_limits<double>::infinity();
    double from = window ? window->first : -inf;
    double to = window ? window->second : inf;
    if (!dataset.empty()) {
      const TimeBase& time = *dataset.channels().front()->time_base();
      if (!time.empty()) {
        from = std::max(from, time.front());
        to = std::min(to, time.back());
      }
    }
    section.window_from = std::isfinite(from) ? from : 0.0;
    section.window_to = std::isfinite(to) ? to : 0.0;
    std::vector<std::string> measured = section.plot_channels;
    if (measured.empty()) measured = dataset.names();
    for (const auto& name : measured) {
      section.measure.push_back(measure_channel(*dataset.at(name), from, to));
    }
    if (i == 0) {
      for (const auto& c : report.checks) {
        ReportCheck check;
        check.name = c.name;
        check.passed = c.pass;
        check.value = with_unit(c.value, c.unit);
        if (!c.comparison.empty()) check.limit = c.comparison + " " + with_unit(c.limit, c.unit);
        check.detail = c.clause;
        if (!c.comparison.empty()) {
          check.detail += (check.detail.empty() ? "" : "; ") + std::string("margin ") +
                          with_unit(c.margin(), c.unit);
        }
        section.checks.push_back(std::move(check));
      }
      section.verdict = report.passed() ? "PASS" : "FAIL";
    }
    content.logs.push_back(std::move(section));
  }
  for (const auto& input : report.inputs) {
    content.provenance.push_back({"log", input, sha256_of_file(input)});
  }
}

ScriptOptions script_options(const Context& context, const RunOptions& o,
                             const std::vector<std::string>& logs) {
  ScriptOptions options;
  options.logs = logs;
  options.set = parse_set(o.set);
  options.limits.max_instructions = o.max_instructions;
  options.limits.max_memory_bytes = o.max_memory_mib << 20;
  options.open_log = [&context](const std::string& path) { return read_input_log(context, path); };
  options.write_log = [&context](const Dataset& dataset, const std::string& path) {
    write_output(context, path, "log written by the script", [&] { write_log(dataset, path); });
  };
  return options;
}

void write_json(const Context& context, const std::string& path, const nlohmann::json& json,
                const std::vector<std::string>& inputs) {
  write_output(context, path, "JSON results", [&] {
    write_file_atomically(
        path, [&](std::ostream& out) { out << json.dump(2) << '\n'; }, inputs);
  });
}

// One run of a batch: what it printed and reported, kept by index until every run is done.
struct BatchRun {
  std::string printed;  ///< the script's prints, then its human output
  nlohmann::json json;
  std::optional<ScriptReport> report;  ///< kept only for --report
  SummaryRow row;
  bool passed = false;
};

// `run SCRIPT LOG... --each` (or a folder or pattern): the script once per log, --jobs at once;
// the output of each run in input order, then the summary table.
int run_batch_of_logs(const RunOptions& o, Context& context, const std::string& script,
                      const std::vector<std::string>& files) {
  std::vector<BatchRun> runs(files.size());
  const bool json_to_stdout = o.json == "-";
  const bool colour = !json_to_stdout && colour_on_stdout();
  const BatchErrors errors = run_batch(context, files, o.jobs, [&](std::size_t i) {
    ScriptOptions options = script_options(context, o, {files[i]});
    std::ostringstream printed;
    options.print = [&printed](const std::string& line) { printed << line << '\n'; };
    ScriptReport report = run_script_noted(context, script, options);
    if (!json_to_stdout) print_human(printed, report, colour);
    BatchRun& run = runs[i];
    run.printed = printed.str();
    run.json = script_report_json(report);
    run.passed = report.passed();
    run.row.file = files[i];
    if (!report.logs.empty() && !report.logs.front()->empty()) {
      const Channel& first = *report.logs.front()->channels().front();
      run.row.samples = first.size();
      run.row.duration = first.time_base()->duration();
    }
    run.row.verdict = run.passed ? "PASS" : "FAIL";
    run.row.key_values = key_values(report);
    if (!o.report.empty()) run.report = std::move(report);
  });

  nlohmann::json json_runs = nlohmann::json::array();
  std::vector<SummaryRow> rows;
  BatchCounts counts;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (errors[i]) {
      ++counts.errors;
      json_runs.push_back({{"script", script},
                           {"inputs", {files[i]}},
                           {"error", batch_error_json(*errors[i])},
                           {"verdict", "error"}});
      rows.push_back({files[i], 0, 0.0, "ERROR", first_line(errors[i]->message)});
      continue;
    }
    const BatchRun& run = runs[i];
    (run.passed ? counts.passed : counts.failed) += 1;
    json_runs.push_back(run.json);
    rows.push_back(run.row);
    if (json_to_stdout) {
      context.err << run.printed;
    } else if (!context.quiet) {
      context.out << fmt::format("=== {} (run {} of {}) ===\n", files[i], i + 1, files.size())
                  << run.printed << '\n';
    }
  }
  print_batch_errors(context.err, files, errors);
  const nlohmann::json json{{"runs", json_runs}, {"summary", batch_summary_json(counts)}};
  if (json_to_stdout) {
    context.out << json.dump(2) << '\n';
  } else {
    if (!context.quiet) context.out << "summary\n";
    context.out << summary_table(rows, colour);
    if (!o.json.empty()) {
      std::vector<std::string> inputs = files;
      inputs.push_back(script);
      write_json(context, o.json, json, inputs);
    }
  }
  if (!o.report.empty()) {
    ReportContent content;
    content.title = fmt::format("mathchan run {}: {} logs", file_name(script), files.size());
    for (const auto& run : runs) {
      if (run.report) add_to_report(content, *run.report);
    }
    content.provenance.push_back({"script", script, sha256_of_file(script)});
    if (content.logs.empty()) {
      context.err << fmt::format("mathchan: no run succeeded; {} was not written\n", o.report);
    } else {
      write_output(context, o.report, "HTML report of " + count_text(content.logs.size(), "log"),
                   [&] { write_report(content, o.report); });
    }
  }
  return batch_exit_code(errors, counts.failed > 0);
}

}  // namespace

Command run_command() {
  return {
      "run", "Run a Lua test script on logs and print its values, checks and verdict",
      [](CLI::App& app, Context& context) -> Action {
        auto o = std::make_shared<RunOptions>();
        app.set_help_flag();
        app.add_flag("-h,--help", o->help,
                     "Print this help; with SCRIPT, print the script's description and "
                     "parameters");
        app.add_option("SCRIPT LOG", o->positional, "The script, then the logs it reads")
            ->type_name("PATH");
        app.add_option("--set", o->set, "Set a script parameter (repeatable)")
            ->type_name("KEY=VALUE");
        app.add_option("--json", o->json, "Write the results as JSON to OUT ('-' for stdout)")
            ->type_name("OUT");
        app.add_option("--report", o->report,
                       "Write a self-contained HTML report of the logs, plots and checks")
            ->type_name("OUT.html");
        app.add_flag("--each", o->each,
                     "Run the script once per log (implied by a folder or a pattern)");
        add_jobs_option(app, o->jobs);
        app.add_option("--max-instructions", o->max_instructions,
                       "Stop the script after this many Lua instructions")
            ->capture_default_str()
            ->check(positive_count("instructions"));
        app.add_option("--max-memory", o->max_memory_mib,
                       "Stop the script when it uses more than this many MiB")
            ->capture_default_str()
            ->check(positive_count("MiB"));
        app.footer(
            "Logs named one by one are the inputs of one run; --each, a folder or a pattern runs "
            "the script once per log and ends with a summary table.\n"
            "Exit codes: 0 every check passed, 1 a check failed, others an error (docs/cli.md).\n"
            "The script may read only the LOGs and 'input' parameters, and write only 'output' "
            "parameters, named on this command line.");
        return [o, &app, &context]() {
          ScriptLimits limits;
          limits.max_instructions = o->max_instructions;
          limits.max_memory_bytes = o->max_memory_mib << 20;
          if (o->positional.empty()) {
            if (o->help) {
              context.out << app.help();
              return 0;
            }
            throw UsageError("run needs a SCRIPT; e.g. 'mathchan run scripts/NAME.lua LOG.vbo'");
          }
          const std::string& script = o->positional.front();
          if (o->help) {
            print_help(context.out, describe_script(script, context.registry, limits));
            return 0;
          }
          const std::vector<std::string> logs(o->positional.begin() + 1, o->positional.end());
          const bool batch = o->each || std::any_of(logs.begin(), logs.end(), names_several);
          if (batch) {
            (void)parse_set(o->set);
            check_script_settings(context.registry, script, o->set);
            const auto files = expand_inputs(logs);
            if (files.empty()) {
              throw UsageError(
                  fmt::format("--each needs logs; e.g. 'mathchan run {} --each runs/'", script));
            }
            return run_batch_of_logs(*o, context, script, files);
          }
          if (logs.size() > 1 && !context.quiet) {
            context.err << fmt::format(
                "mathchan: note: the {} logs are the inputs of one run; add --each to run the "
                "script once per log\n",
                logs.size());
          }
          ScriptOptions options = script_options(context, *o, logs);
          const bool json_to_stdout = o->json == "-";
          std::ostream& printed = json_to_stdout ? context.err : context.out;
          options.print = [&printed](const std::string& line) { printed << line << '\n'; };
          const ScriptReport report = run_script_noted(context, script, options);
          if (json_to_stdout) {
            context.out << script_report_json(report).dump(2) << '\n';
          } else {
            if (!context.quiet || o->json.empty()) {
              print_human(context.out, report, colour_on_stdout());
            }
            if (!o->json.empty()) {
              std::vector<std::string> inputs = logs;
              inputs.push_back(script);
              write_json(context, o->json, script_report_json(report), inputs);
            }
          }
          if (!o->report.empty()) {
            ReportContent content;
            content.title = "mathchan run " + file_name(script);
            add_to_report(content, report);
            content.provenance.push_back({"script", script, sha256_of_file(script)});
            write_output(context, o->report,
                         "HTML report of " + count_text(content.logs.size(), "log"),
                         [&] { write_report(content, o->report); });
          }
          return static_cast<int>(report.passed() ? ExitCode::kOk : ExitCode::kCheckFailed);
        };
      }};
}

}  // namespace mathchan::cli
