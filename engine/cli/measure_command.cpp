#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "input_files.hpp"
#include "log_session.hpp"
#include "mathchan/error.hpp"
#include "measure_table.hpp"
#include "terminal.hpp"
#include "window_selection.hpp"

namespace mathchan::cli {

namespace {

struct MeasureOptions {
  std::vector<std::string> logs;
  std::vector<std::string> channel_files;
  WindowOptions window;
  std::vector<std::string> channels;
  bool csv = false;
  bool json = false;
  unsigned jobs = 0;
};

struct MeasureResult {
  std::string file;
  SelectedWindow window;
  std::vector<MeasureRow> rows;
  std::vector<std::string> warnings;
};

MeasureResult measure_one(const Context& context, const std::string& file,
                          const ChannelSet& channel_set, const MeasureOptions& o) {
  LogSession session(context, file, channel_set);
  std::vector<ChannelPtr> channels = selected_channels(session, o.channels);
  MeasureResult result{file, select_window(context.registry, session, channels, o.window), {}, {}};
  session.note_evaluation();
  const Stopwatch watch;
  result.rows = measure_channels(context.registry, channels, result.window.from, result.window.to,
                                 result.window.mask);
  note(context,
       fmt::format("measured {} of '{}' in {:.3f} s: {}", count_text(result.rows.size(), "channel"),
                   file, watch.seconds(), describe_window(result.window)));
  result.warnings = session.warnings();
  return result;
}

}  // namespace

Command measure_command() {
  return {"measure",
          "Print the Measure table (start, end, difference, max, min, average, sigma, "
          "count, duration) of a window",
          [](CLI::App& app, Context& context) -> Action {
            auto o = std::make_shared<MeasureOptions>();
            app.add_option("LOG", o->logs, "Logs, folders or patterns")->required();
            add_channel_file_option(app, o->channel_files,
                                    "Channel file whose definitions can be measured (repeatable)");
            add_window_options(app, o->window);
            app.add_option("--channels", o->channels, "Channels to measure (default: all)")
                ->delimiter(',')
                ->type_name("A,B,...");
            app.add_flag("--csv", o->csv, "Write CSV (one header row, a file column)");
            app.add_flag("--json", o->json, "Write JSON");
            add_jobs_option(app, o->jobs);
            return [o, &context]() {
              if (o->csv && o->json) throw UsageError("choose one of --csv and --json");
              const auto files = expand_inputs(o->logs);
              const ChannelSet channel_set = load_channel_set(context, o->channel_files);
              std::vector<std::optional<MeasureResult>> results(files.size());
              const BatchErrors errors = run_batch(context, files, o->jobs, [&](std::size_t i) {
                results[i] = measure_one(context, files[i], channel_set, *o);
              });
              for (const auto& r : results) {
                if (r) print_log_warnings(context, r->file, r->warnings);
              }
              if (!o->json && std::none_of(results.begin(), results.end(),
                                           [](const auto& r) { return r.has_value(); })) {
                print_batch_errors(context.err, files, errors);
                return batch_exit_code(errors, false);
              }
              if (o->json) {
                nlohmann::json logs = nlohmann::json::array();
                for (const auto& r : results) {
                  if (!r) continue;
                  logs.push_back({{"file", r->file},
                                  {"window", window_json(r->window)},
                                  {"channels", measure_json(r->rows)}});
                }
                nlohmann::json failed = nlohmann::json::array();
                for (std::size_t i = 0; i < files.size(); ++i) {
                  if (!errors[i]) continue;
                  nlohmann::json entry = batch_error_json(*errors[i]);
                  entry["file"] = files[i];
                  failed.push_back(std::move(entry));
                }
                context.out << nlohmann::json{{"logs", logs}, {"errors", failed}}.dump(2) << '\n';
              } else if (o->csv) {
                bool header = true;
                for (const auto& r : results) {
                  if (!r) continue;
                  context.out << measure_csv(r->rows, files.size() > 1 ? r->file : "", header);
                  header = false;
                }
              } else {
                bool first = true;
                for (const auto& result : results) {
                  if (!result) continue;
                  const auto& r = *result;
                  if (!first) context.out << '\n';
                  first = false;
                  if (!context.quiet) {
                    context.out << fmt::format("{}: {}\n", r.file, describe_window(r.window));
                  }
                  context.out << measure_text(r.rows);
                }
              }
              print_batch_errors(context.err, files, errors);
              return batch_exit_code(errors, false);
            };
          }};
}

}  // namespace mathchan::cli
