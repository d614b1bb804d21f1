#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "input_files.hpp"
#include "log_session.hpp"
#include "mathchan/error.hpp"
#include "mathchan/report.hpp"
#include "measure_table.hpp"
#include "report_checks.hpp"
#include "terminal.hpp"
#include "window_selection.hpp"

namespace mathchan::cli {

namespace {

struct ReportOptions {
  std::vector<std::string> logs;
  std::vector<std::string> channel_files;
  std::string script;
  std::vector<std::string> set;
  std::vector<std::string> channels;
  WindowOptions window;
  std::string title;
  std::string output;
  unsigned jobs = 0;
  bool json = false;
};

// Channels a report plots by default: what the file holds, not what the reader derived.
std::vector<std::string> default_plot_channels(const Dataset& dataset) {
  std::vector<std::string> names;
  for (const auto& c : dataset.channels()) {
    const auto& attributes = c->info().attributes;
    const auto derived = attributes.find("derived");
    if (derived != attributes.end() && derived->second == "standard") continue;
    names.push_back(c->name());
  }
  return names;
}

struct LogResult {
  std::unique_ptr<LogSession> session;
  ReportLog section;
  std::vector<ProvenanceEntry> provenance;
  ScriptOutcome outcome;
  std::size_t samples = 0;
  double duration = 0.0;
};

LogResult process(const Context& context, const std::string& file, const ChannelSet& channel_set,
                  const ReportOptions& o) {
  LogResult r;
  r.session = std::make_unique<LogSession>(context, file, channel_set);
  Dataset& dataset = r.session->dataset();
  r.section.name = file;
  r.section.dataset = &dataset;
  r.section.plot_channels = o.channels.empty() ? default_plot_channels(dataset) : o.channels;
  std::vector<ChannelPtr> channels;
  for (const auto& name : r.section.plot_channels) channels.push_back(dataset.at(name));
  const SelectedWindow window = select_window(context.registry, *r.session, channels, o.window);
  r.section.window_from = window.from;
  r.section.window_to = window.to;
  // Without the engine's operator the page computes the first table itself.
  if (has_window_statistics(context.registry)) {
    r.section.measure =
        measure_channels(context.registry, channels, window.from, window.to, window.mask);
  }
  r.session->note_evaluation();
  r.provenance = r.session->provenance();
  if (!o.script.empty()) {
    r.outcome = run_checks(context, o.script, file, o.set);
    r.section.checks = r.outcome.checks;
    r.section.verdict = r.outcome.passed ? "PASS" : "FAIL";
  }
  if (!dataset.empty()) {
    r.samples = dataset.channels().front()->size();
    r.duration = dataset.channels().front()->time_base()->duration();
  }
  return r;
}

}  // namespace

Command report_command() {
  return {"report", "Write one self-contained interactive HTML report for one or more logs",
          [](CLI::App& app, Context& context) -> Action {
            auto o = std::make_shared<ReportOptions>();
            app.add_option("LOG", o->logs, "Logs, folders or patterns")->required();
            add_channel_file_option(app, o->channel_files,
                                    "Channel file whose definitions the report shows (repeatable)");
            app.add_option("--script", o->script, "Lua test script whose checks the report shows")
                ->type_name("S.lua");
            app.add_option("--set", o->set, "Set a script parameter (repeatable)")
                ->type_name("KEY=VALUE");
            app.add_option("--channels", o->channels, "Channels to plot (default: the file's own)")
                ->delimiter(',')
                ->type_name("A,B,...");
            add_window_options(app, o->window);
            app.add_option("--title", o->title, "Title of the report");
            add_jobs_option(app, o->jobs);
            app.add_flag("--json", o->json,
                         "Print the summary as JSON (runs and summary) instead of the table");
            app.add_option("-o,--output", o->output, "Report to write")
                ->required()
                ->type_name("REPORT.html");
            return [o, &context]() {
              const auto files = expand_inputs(o->logs);
              const ChannelSet channel_set = load_channel_set(context, o->channel_files);
              if (!o->script.empty()) check_script_settings(context.registry, o->script, o->set);
              std::vector<std::optional<LogResult>> results(files.size());
              const BatchErrors errors = run_batch(context, files, o->jobs, [&](std::size_t i) {
                results[i] = process(context, files[i], channel_set, *o);
              });
              for (const auto& r : results) {
                if (r) print_log_warnings(context, r->section.name, r->session->warnings());
              }
              print_batch_errors(context.err, files, errors);

              ReportContent content;
              content.title = !o->title.empty() ? o->title
                              : files.size() == 1
                                  ? fmt::format("mathchan report: {}", files[0])
                                  : fmt::format("mathchan report: {} logs", files.size());
              for (auto& r : results) {
                if (!r) continue;
                content.logs.push_back(r->section);
                for (auto& p : r->provenance) content.provenance.push_back(p);
              }
              if (!o->script.empty()) {
                content.provenance.push_back({"script", o->script, sha256_of_file(o->script)});
              }
              if (!content.logs.empty()) {
                write_output(context, o->output,
                             "HTML report of " + count_text(content.logs.size(), "log"),
                             [&] { write_report(content, o->output); });
              }

              std::vector<SummaryRow> summary;
              nlohmann::json runs = nlohmann::json::array();
              BatchCounts counts;
              for (std::size_t i = 0; i < results.size(); ++i) {
                if (errors[i]) {
                  ++counts.errors;
                  summary.push_back({files[i], 0, 0.0, "ERROR", first_line(errors[i]->message)});
                  runs.push_back({{"file", files[i]},
                                  {"error", batch_error_json(*errors[i])},
                                  {"verdict", "error"}});
                  continue;
                }
                const auto& r = *results[i];
                summary.push_back({r.section.name, r.samples, r.duration, r.section.verdict,
                                   r.outcome.key_values});
                nlohmann::json run{{"file", files[i]},
                                   {"samples", r.samples},
                                   {"duration", r.duration},
                                   {"verdict", nullptr}};
                if (!o->script.empty()) {
                  run["verdict"] = r.outcome.passed ? "pass" : "fail";
                  run["script"] = r.outcome.json;
                }
                runs.push_back(std::move(run));
                (o->script.empty() || r.outcome.passed ? counts.passed : counts.failed) += 1;
              }
              const bool written = !content.logs.empty();
              if (o->json) {
                context.out << nlohmann::json{{"report", written ? nlohmann::json(o->output)
                                                                 : nlohmann::json()},
                                              {"runs", runs},
                                              {"summary", batch_summary_json(counts)}}
                                   .dump(2)
                            << '\n';
              } else if (!context.quiet) {
                context.out << summary_table(summary, colour_on_stdout());
              }
              if (!written) {
                context.err << fmt::format("mathchan: no log could be read; {} was not written\n",
                                           o->output);
              }
              const bool any_failed = counts.failed > 0;
              return batch_exit_code(errors, any_failed);
            };
          }};
}

}  // namespace mathchan::cli
