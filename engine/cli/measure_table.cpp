#include "measure_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan::cli {

namespace {

constexpr const char* kWindowStatistics = "window_stats";

double value_of(const OperatorResult& result, const char* name) {
  const auto it = result.values.find(name);
  if (it == result.values.end()) {
    throw OperatorError(
        fmt::format("operator '{}' returned no '{}'; the window statistics "
                    "operator and mathchan do not match",
                    kWindowStatistics, name));
  }
  return it->second.value;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

}  // namespace

bool has_window_statistics(const Registry& registry) {
  return registry.contains(kWindowStatistics);
}

std::vector<MeasureRow> measure_channels(const Registry& registry,
                                         const std::vector<ChannelPtr>& channels, double from,
                                         double to, const ChannelPtr& mask) {
  std::vector<MeasureRow> rows;
  for (const auto& channel : channels) {
    const auto result =
        registry.call(kWindowStatistics, {channel, mask}, {{"start", from}, {"end", to}});
    MeasureRow row;
    row.channel = channel->name();
    row.unit = channel->unit();
    row.start = value_of(result, "start");
    row.end = value_of(result, "end");
    row.difference = value_of(result, "difference");
    row.maximum = value_of(result, "max");
    row.minimum = value_of(result, "min");
    row.average = value_of(result, "average");
    row.sigma = value_of(result, "std");
    row.count = static_cast<std::size_t>(std::max(0.0, value_of(result, "count")));
    row.duration = value_of(result, "duration");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_number(double value) {
  if (!std::isfinite(value)) return "-";
  const double a = std::abs(value);
  if (a != 0.0 && (a >= 1e7 || a < 1e-4)) return fmt::format("{:.4e}", value);
  std::string text = fmt::format("{:.7g}", value);
  return text;
}

std::string measure_text(const std::vector<MeasureRow>& rows) {
  const std::vector<std::string> header{"channel",    "unit",  "start",       "end",
                                        "difference", "max",   "min",         "average",
                                        "sigma",      "count", "duration [s]"};
  std::vector<std::vector<std::string>> cells{header};
  for (const auto& r : rows) {
    cells.push_back({r.channel, r.unit, format_number(r.start), format_number(r.end),
                     format_number(r.difference), format_number(r.maximum),
                     format_number(r.minimum), format_number(r.average), format_number(r.sigma),
                     std::to_string(r.count), format_number(r.duration)});
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& line : cells)
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  std::string out;
  for (const auto& line : cells) {
    std::string text;
    for (std::size_t c = 0; c < line.size(); ++c) {
      const std::string pad(widths[c] - line[c].size(), ' ');
      if (c > 0) text += "  ";
      text += c < 2 ? line[c] + pad : pad + line[c];
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text + '\n';
  }
  return out;
}

std::string measure_csv(const std::vector<MeasureRow>& rows, const std::string& file, bool header) {
  std::string out;
  if (header) {
    out += file.empty() ? "" : "file,";
    out += "channel,unit,start,end,difference,max,min,average,sigma,count,duration_s\n";
  }
  for (const auto& r : rows) {
    if (!file.empty()) out += csv_field(file) + ',';
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(r.channel),
                       csv_field(r.unit), csv_number(r.start), csv_number(r.end),
                       csv_number(r.difference), csv_number(r.maximum), csv_number(r.minimum),
                       csv_number(r.average), csv_number(r.sigma), r.count, csv_number(r.duration));
  }
  return out;
}

nlohmann::json measure_json(const std::vector<MeasureRow>& rows) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) {
    out.push_back({{"channel", r.channel},
                   {"unit", r.unit},
                   {"start", number(r.start)},
                   {"end", number(r.end)},
                   {"difference", number(r.difference)},
                   {"max", number(r.maximum)},
                   {"min", number(r.minimum)},
                   {"average", number(r.average)},
                   {"sigma", number(r.sigma)},
                   {"count", r.count},
                   {"duration", number(r.duration)}});
  }
  return out;
}

}  // namespace mathchan::cli
