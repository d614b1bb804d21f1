#include <algorithm>
#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "mathchan/graph.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

namespace {

std::vector<std::string> split_list(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    std::stringstream stream(item);
    std::string name;
    while (std::getline(stream, name, ',')) {
      if (!name.empty()) out.push_back(name);
    }
  }
  return out;
}

struct Summary {
  std::size_t valid = 0;
  double min = NAN;
  double max = NAN;
  double mean = NAN;
};

Summary summarise(const Channel& channel) {
  Summary s;
  double sum = 0.0;
  for (double v : channel.values()) {
    if (std::isnan(v)) continue;
    if (s.valid == 0) s.min = s.max = v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    sum += v;
    ++s.valid;
  }
  if (s.valid > 0) s.mean = sum / static_cast<double>(s.valid);
  return s;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

Command eval_command() {
  return {"eval", "Evaluate channel files on a log; write the result (-o) or summarise it",
          [](CLI::App& app, Context& context) -> Action {
            struct Options {
              std::string log;
              std::vector<std::string> files;
              std::string output;
              std::vector<std::string> only;
              std::vector<std::string> constants;
              std::string path = "auto";
              bool strict = false;
              bool json = false;
            };
            auto o = std::make_shared<Options>();
            app.add_option("log", o->log, "Input log (.vbo, .csv)")->required()->type_name("LOG");
            add_channel_file_option(app, o->files, "Channel file (repeatable)")->required();
            app.add_option("-o,--output", o->output,
                           "Write the log plus the derived channels (.vbo or .csv)")
                ->type_name("OUT");
            app.add_option("--only", o->only, "Evaluate only these channels (comma-separated)")
                ->type_name("A,B");
            app.add_option("--const", o->constants, "Override a constant: name=value")
                ->type_name("NAME=VALUE");
            app.add_flag("--strict", o->strict, "Unit problems are errors, not warnings");
            app.add_option("--path", o->path, "Evaluation path: auto, kernels or muparser")
                ->type_name("PATH");
            app.add_flag("--json", o->json, "Print the summary as JSON");
            return [o, &context]() {
              GraphOptions options;
              for (const auto& text : o->constants) {
                options.constants.insert(parse_constant_assignment(text));
              }
              options.strict = o->strict;
              options.path = evaluation_path_from_string(o->path);
              Dataset log = read_input_log(context, o->log);
              for (const auto& warning : log.metadata().warnings) {
                if (!context.quiet) context.err << labelled_message("warning", warning);
              }
              Graph graph(context.registry, std::move(log), read_channel_files(context, o->files),
                          options);
              const std::vector<std::string> outputs = split_list(o->only);
              const Stopwatch watch;
              Dataset result = graph.evaluate(outputs);
              const double evaluation_seconds = watch.seconds();
              for (const auto& warning : graph.warnings()) {
                context.err << labelled_message("warning", warning);
              }
              const std::vector<std::string> derived =
                  outputs.empty() ? graph.definitions() : outputs;
              note_evaluation(context, o->log, count_text(derived.size(), "defined channel"),
                              graph.evaluations(), evaluation_seconds);
              for (const auto& name : derived) {
                const ChannelInfo& info = result.at(name)->info();
                if (!info.attributes.contains("definition")) continue;
                std::string line = fmt::format("mathchan: {}", name);
                if (!info.unit.empty()) line += fmt::format(" [{}]", info.unit);
                line += fmt::format(" = {}  ({}", info.attributes.at("definition"),
                                    info.attributes.at("file"));
                if (!info.attributes.at("parameters").empty()) {
                  line += "; " + info.attributes.at("parameters");
                }
                result.metadata().comments.push_back(line + ")");
              }
              if (!o->output.empty()) {
                write_output(context, o->output,
                             "log with " + count_text(derived.size(), "derived channel"),
                             [&] { write_log(result, o->output); });
              }
              if (o->json) {
                nlohmann::json list = nlohmann::json::array();
                for (const auto& name : derived) {
                  const auto& channel = *result.at(name);
                  const Summary s = summarise(channel);
                  list.push_back({{"name", name},
                                  {"unit", channel.unit()},
                                  {"samples", channel.size()},
                                  {"valid", s.valid},
                                  {"min", number(s.min)},
                                  {"max", number(s.max)},
                                  {"mean", number(s.mean)},
                                  {"attributes", channel.info().attributes}});
                }
                context.out << list.dump(2) << '\n';
              } else if (o->output.empty() || !context.quiet) {
                std::ostream& table = o->output.empty() ? context.out : context.err;
                for (const auto& name : derived) {
                  const auto& channel = *result.at(name);
                  const Summary s = summarise(channel);
                  table << fmt::format(
                      "{:<16} {:<8} {:>8} samples  min {:<12.6g} max {:<12.6g} "
                      "mean {:.6g}\n",
                      name, channel.unit().empty() ? "-" : channel.unit(), channel.size(), s.min,
                      s.max, s.mean);
                }
              }
              return 0;
            };
          }};
}

}  // namespace mathchan::cli
