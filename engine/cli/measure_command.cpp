#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "commands.hpp"
#include "input_files.hpp"
#include "log_session.hpp"
#include "mathchan/error.hpp"
#include "measure_table.hpp"
#include "parallel.hpp"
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
};

MeasureResult measure_one(const Context& context, const std::string& file,
                          const ChannelSet& channel_set, const MeasureOptions& o) {
  LogSession session(context.registry, file, channel_set);
  std::vector<ChannelPtr> channels = selected_channels(session, o.channels);
  MeasureResult result{file, select_window(context.registry, session, channels, o.window), {}};
  result.rows = measure_channels(context.registry, channels, result.window.from, result.window.to,
                                 result.window.mask);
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
            app.add_option("-c,--channels-file", o->channel_files,
                           "Channel file whose definitions can be measured (repeatable)")
                ->type_name("FILE.ch");
            add_window_options(app, o->window);
            app.add_option("--channels", o->channels, "Channels to measure (default: all)")
                ->delimiter(',')
                ->type_name("A,B,...");
            app.add_flag("--csv", o->csv, "Write CSV (one header row, a file column)");
            app.add_flag("--json", o->json, "Write JSON");
            app.add_option("--jobs", o->jobs, "Logs processed at once (default: every core)");
            return [o, &context]() {
              if (o->csv && o->json) throw UsageError("choose one of --csv and --json");
              const auto files = expand_inputs(o->logs);
              const ChannelSet channel_set = load_channel_set(o->channel_files);
              std::vector<std::optional<MeasureResult>> results(files.size());
              for_each_index(files.size(), job_count(o->jobs), [&](std::size_t i) {
                results[i] = measure_one(context, files[i], channel_set, *o);
              });
              if (o->json) {
                nlohmann::json logs = nlohmann::json::array();
                for (const auto& r : results) {
                  logs.push_back({{"file", r->file},
                                  {"window", window_json(r->window)},
                                  {"channels", measure_json(r->rows)}});
                }
                context.out << nlohmann::json{{"logs", logs}}.dump(2) << '\n';
              } else if (o->csv) {
                for (std::size_t i = 0; i < results.size(); ++i) {
                  context.out << measure_csv(results[i]->rows,
                                             files.size() > 1 ? results[i]->file : "", i == 0);
                }
              } else {
                for (std::size_t i = 0; i < results.size(); ++i) {
                  const auto& r = *results[i];
                  if (i > 0) context.out << '\n';
                  if (!context.quiet) {
                    context.out << fmt::format("{}: {}\n", r.file, describe_window(r.window));
                  }
                  context.out << measure_text(r.rows);
                }
              }
              return 0;
            };
          }};
}

}  // namespace mathchan::cli
