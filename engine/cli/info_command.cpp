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
#include "input_files.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

namespace {

std::string utc_text(std::optional<double> utc) {
  if (!utc) return "unknown";
  const double s = *utc;
  const auto whole = static_cast<long>(std::floor(s));
  return fmt::format("{:02}:{:02}:{:06.3f}", whole / 3600, (whole / 60) % 60,
                     s - static_cast<double>(whole / 60 * 60));
}

std::string attribute(const ChannelInfo& info, const std::string& key) {
  const auto it = info.attributes.find(key);
  return it == info.attributes.end() ? std::string() : it->second;
}

struct GpsQuality {
  bool known = false;
  double sats_min = 0.0;
  double sats_max = 0.0;
  std::size_t no_fix = 0;
  std::size_t samples = 0;
  std::optional<double> dgps_share;
};

GpsQuality gps_quality(const Dataset& dataset) {
  GpsQuality q;
  const ChannelPtr sats = dataset.find("sats_count");
  if (!sats || sats->size() == 0) return q;
  q.known = true;
  q.samples = sats->size();
  q.sats_min = std::numeric_limits<double>::infinity();
  q.sats_max = -std::numeric_limits<double>::infinity();
  for (const double v : sats->values()) {
    if (std::isnan(v)) continue;
    q.sats_min = std::min(q.sats_min, v);
    q.sats_max = std::max(q.sats_max, v);
    if (v < 4) ++q.no_fix;
  }
  if (const ChannelPtr dgps = dataset.find("dgps"); dgps && dgps->size() > 0) {
    double on = 0;
    for (const double v : dgps->values()) on += v > 0.5 ? 1.0 : 0.0;
    q.dgps_share = on / static_cast<double>(dgps->size());
  }
  return q;
}

nlohmann::json to_json(const Dataset& dataset) {
  const FileMetadata& meta = dataset.metadata();
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : dataset.channels()) {
    channels.push_back({{"name", c->name()},
                        {"original_name", c->info().original_name},
                        {"unit", c->unit()},
                        {"convention", std::string(to_string(c->convention()))},
                        {"derived", attribute(c->info(), "derived") == "standard"},
                        {"samples", c->size()}});
  }
  const TimeBasePtr time = dataset.empty() ? nullptr : dataset.channels().front()->time_base();
  const TimeDefects& d = meta.time_defects;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : d.events) {
    events.push_back({{"kind", std::string(to_string(e.kind))},
                      {"line", e.line},
                      {"row", e.row},
                      {"from_s", e.from_s},
                      {"to_s", e.to_s},
                      {"rows", e.rows},
                      {"action", e.action}});
  }
  const GpsQuality q = gps_quality(dataset);
  nlohmann::json gps = nullptr;
  if (q.known) {
    gps = {{"sats_min", q.sats_min}, {"sats_max", q.sats_max}, {"no_fix_samples", q.no_fix}};
    gps["dgps_share"] = q.dgps_share ? nlohmann::json(*q.dgps_share) : nlohmann::json(nullptr);
  }
  return {{"file", meta.source_path},
          {"format", meta.format},
          {"producer", meta.producer},
          {"channels", channels},
          {"samples", time ? time->size() : 0},
          {"rate_hz", time ? time->median_rate_hz() : 0.0},
          {"duration_s", time ? time->duration() : 0.0},
          {"utc_start_s", time && time->utc_start() ? nlohmann::json(*time->utc_start())
                                                    : nlohmann::json(nullptr)},
          {"time_defects",
           {{"duplicate_rows", d.duplicate_rows},
            {"repeated_times", d.repeated_times},
            {"backward_jumps", d.backward_jumps},
            {"gaps", d.gaps},
            {"dropped_rows", d.dropped_rows},
            {"gap_threshold_s", d.gap_threshold_s},
            {"events", events}}},
          {"gps", gps},
          {"warnings", meta.warnings}};
}

void print_text(const Dataset& dataset, std::ostream& out) {
  const FileMetadata& meta = dataset.metadata();
  const TimeBasePtr time = dataset.empty() ? nullptr : dataset.channels().front()->time_base();
  out << meta.source_path << "\n";
  out << fmt::format("  format {}, producer {}\n", meta.format, meta.producer);
  if (time) {
    out << fmt::format("  {} samples at {:.4g} Hz, {:.3f} s, UTC start {}\n", time->size(),
                       time->median_rate_hz(), time->duration(), utc_text(time->utc_start()));
  }
  const TimeDefects& d = meta.time_defects;
  out << fmt::format(
      "  time: {} duplicate rows, {} repeated times, {} backward jumps, {} gaps (> {:.3g} s), "
      "{} rows dropped\n",
      d.duplicate_rows, d.repeated_times, d.backward_jumps, d.gaps, d.gap_threshold_s,
      d.dropped_rows);
  constexpr std::size_t kShown = 20;
  for (std::size_t k = 0; k < d.events.size() && k < kShown; ++k) {
    const TimeDefect& e = d.events[k];
    out << fmt::format("    line {}: {} from {:.3f} s to {:.3f} s{}, {}\n", e.line,
                       to_string(e.kind), e.from_s, e.to_s,
                       e.rows > 1 ? fmt::format(" ({} rows)", e.rows) : "", e.action);
  }
  if (d.events.size() > kShown) {
    out << fmt::format("    ... {} more (--json lists them all)\n", d.events.size() - kShown);
  }
  const GpsQuality q = gps_quality(dataset);
  if (q.known) {
    out << fmt::format("  gps: {}..{} satellites, {} samples with fewer than 4{}\n", q.sats_min,
                       q.sats_max, q.no_fix,
                       q.dgps_share ? fmt::format(", DGPS {:.1f} %", *q.dgps_share * 100.0) : "");
  }
  std::size_t width = 4;
  for (const auto& c : dataset.channels()) width = std::max(width, c->name().size());
  out << fmt::format("  {} channels:\n", dataset.size());
  for (const auto& c : dataset.channels()) {
    const ChannelInfo& info = c->info();
    std::string note;
    if (attribute(info, "derived") == "standard") {
      note = fmt::format("derived from {}", attribute(info, "inputs"));
    } else if (!info.original_name.empty() && info.original_name != info.name) {
      note = fmt::format("file name '{}'", info.original_name);
    }
    out << fmt::format("    {:<{}}  {:<8}  {:<14}  {}\n", c->name(), width,
                       c->unit().empty() ? "-" : c->unit(), to_string(c->convention()), note);
  }
  for (const auto& w : meta.warnings) out << "  warning: " << w << "\n";
}

}  // namespace

Command info_command() {
  return {"info", "Describe logs: producer, channels, rate, time defects, GPS quality",
          [](CLI::App& app, Context& context) -> Action {
            auto files = std::make_shared<std::vector<std::string>>();
            auto json = std::make_shared<bool>(false);
            auto jobs = std::make_shared<unsigned>(0);
            app.add_option("FILE", *files, "Logs, folders or patterns to describe (.vbo, .csv)")
                ->required();
            app.add_flag("--json", *json, "Print one JSON object per file, in a JSON array");
            add_jobs_option(app, *jobs);
            return [files, json, jobs, &context]() {
              const auto inputs = expand_inputs(*files);
              std::vector<std::string> texts(inputs.size());
              std::vector<nlohmann::json> objects(inputs.size());
              const BatchErrors errors = run_batch(context, inputs, *jobs, [&](std::size_t i) {
                const Dataset dataset = read_input_log(context, inputs[i]);
                if (*json) {
                  objects[i] = to_json(dataset);
                } else {
                  std::ostringstream text;
                  print_text(dataset, text);
                  texts[i] = text.str();
                }
              });
              nlohmann::json all = nlohmann::json::array();
              for (std::size_t i = 0; i < inputs.size(); ++i) {
                if (errors[i]) continue;
                if (*json) {
                  all.push_back(std::move(objects[i]));
                } else {
                  context.out << texts[i];
                }
              }
              if (*json) context.out << all.dump(2) << '\n';
              print_batch_errors(context.err, inputs, errors);
              return batch_exit_code(errors, false);
            };
          }};
}

}  // namespace mathchan::cli
