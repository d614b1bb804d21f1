#include "mathchan/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <openssl/evp.h>
#include <nlohmann/json.hpp>

#include "mathchan/atomic_file.hpp"
#include "mathchan/error.hpp"
#include "mathchan/version.hpp"
#include "report_assets.hpp"

namespace mathchan {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string utc_text(double seconds_of_day) {
  const double wrapped = std::fmod(std::fmod(seconds_of_day, 86400.0) + 86400.0, 86400.0);
  const auto whole = static_cast<long>(std::floor(wrapped));
  return fmt::format("{:02d}:{:02d}:{:05.2f} UTC", whole / 3600, (whole / 60) % 60,
                     wrapped - static_cast<double>(whole - whole % 60));
}

// The channel carrying a role ("sats", "lat", ...) or named `name`, or null.
ChannelPtr channel_for(const Dataset& dataset, std::string_view name, std::string_view role) {
  if (auto c = dataset.find(name)) return c;
  for (const auto& c : dataset.channels()) {
    const auto it = c->info().attributes.find("role");
    if (it != c->info().attributes.end() && it->second == role) return c;
  }
  return nullptr;
}

json metadata_rows(const Dataset& dataset, const TimeBase* time) {
  const FileMetadata& m = dataset.metadata();
  json rows = json::array();
  auto row = [&](std::string key, std::string value) {
    if (!value.empty()) rows.push_back(json::array({std::move(key), std::move(value)}));
  };
  row("file", m.source_path);
  row("format", m.format);
  row("producer", m.producer);
  for (const auto& line : m.header_lines) row("header", line);
  row("channels", std::to_string(dataset.size()));
  if (time != nullptr) {
    row("samples", std::to_string(time->size()));
    row("rate", fmt::format("{:.4g} Hz", time->median_rate_hz()));
    row("duration", fmt::format("{:.3f} s", time->duration()));
    if (time->utc_start()) row("start", utc_text(*time->utc_start() + time->front()));
  }
  for (const auto& [key, value] : m.attributes) row(key, value);
  for (const auto& line : m.comments) {
    const auto colon = line.find(':');
    if (colon != std::string::npos && colon > 0 && colon + 1 < line.size()) {
      auto trim = [](std::string s) {
        const auto b = s.find_first_not_of(" \t");
        const auto e = s.find_last_not_of(" \t\r");
        return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
      };
      row(trim(line.substr(0, colon)), trim(line.substr(colon + 1)));
    }
  }
  return rows;
}

json gps_quality_rows(const Dataset& dataset, const TimeBase* time) {
  json rows = json::array();
  auto row = [&](std::string key, std::string value) {
    rows.push_back(json::array({std::move(key), std::move(value)}));
  };
  if (time != nullptr && time->size() >= 2) {
    const double dt = 1.0 / std::max(time->median_rate_hz(), 1e-12);
    std::size_t gaps = 0;
    double longest = 0.0;
    for (std::size_t i = 1; i < time->size(); ++i) {
      const double step = (*time)[i] - (*time)[i - 1];
      if (step > 2.5 * dt) {
        ++gaps;
        longest = std::max(longest, step);
      }
    }
    row("time gaps (> 2.5 samples)",
        gaps == 0 ? std::string("none") : fmt::format("{} (longest {:.3f} s)", gaps, longest));
  }
  ChannelPtr count = dataset.find("sats_count");
  bool masked = false;
  if (!count) {
    count = channel_for(dataset, "sats", "sats");
    masked = true;
  }
  if (count) {
    std::vector<double> sats;
    std::size_t no_fix = 0;
    std::size_t runs = 0;
    bool in_run = false;
    for (double v : count->values()) {
      if (!std::isfinite(v)) continue;
      const double n = masked ? static_cast<double>(static_cast<unsigned>(v) & 0x1Fu) : v;
      sats.push_back(n);
      const bool lost = n < 4.0;
      if (lost) ++no_fix;
      if (lost && !in_run) ++runs;
      in_run = lost;
    }
    if (!sats.empty()) {
      std::vector<double> sorted = sats;
      std::sort(sorted.begin(), sorted.end());
      row("satellites (min / median / max)", fmt::format("{:g} / {:g} / {:g}", sorted.front(),
                                                         sorted[sorted.size() / 2], sorted.back()));
      row("samples without a 3D fix (< 4 satellites)",
          fmt::format("{} of {} ({:.2f} %)", no_fix, sats.size(),
                      100.0 * static_cast<double>(no_fix) / static_cast<double>(sats.size())));
      row("dropouts", std::to_string(runs));
    }
  } else {
    row("satellites", "no satellite channel in this log");
  }
  if (const auto dgps = dataset.find("dgps")) {
    std::size_t on = 0;
    std::size_t n = 0;
    for (double v : dgps->values()) {
      if (!std::isfinite(v)) continue;
      ++n;
      if (v > 0.5) ++on;
    }
    if (n > 0) {
      row("differential fix", fmt::format("{:.1f} % of samples", 100.0 * static_cast<double>(on) /
                                                                     static_cast<double>(n)));
    }
  }
  row("reader warnings", std::to_string(dataset.metadata().warnings.size()));
  return rows;
}

json measure_json(const std::vector<MeasureRow>& rows) {
  json out = json::array();
  for (const auto& r : rows) {
    out.push_back({{"channel", r.channel},
                   {"unit", r.unit},
                   {"start", number_or_null(r.start)},
                   {"end", number_or_null(r.end)},
                   {"difference", number_or_null(r.difference)},
                   {"maximum", number_or_null(r.maximum)},
                   {"minimum", number_or_null(r.minimum)},
                   {"average", number_or_null(r.average)},
                   {"sigma", number_or_null(r.sigma)},
                   {"count", r.count},
                   {"duration", number_or_null(r.duration)}});
  }
  return out;
}

json log_json(const ReportLog& log) {
  if (log.dataset == nullptr) {
    throw UsageError(fmt::format("report section '{}' has no log data", log.name));
  }
  const Dataset& dataset = *log.dataset;
  std::vector<ChannelPtr> channels;
  if (log.plot_channels.empty()) {
    channels = dataset.channels();
  } else {
    for (const auto& name : log.plot_channels) channels.push_back(dataset.at(name));
  }
  std::vector<const TimeBase*> bases;
  json times = json::array();
  json series = json::array();
  for (const auto& c : channels) {
    const TimeBase* base = c->time_base().get();
    auto it = std::find(bases.begin(), bases.end(), base);
    if (it == bases.end()) {
      bases.push_back(base);
      json t = json::array();
      for (double s : base->seconds()) t.push_back(s);
      times.push_back(std::move(t));
      it = std::prev(bases.end());
    }
    json values = json::array();
    for (double v : c->values()) values.push_back(number_or_null(v));
    series.push_back({{"name", c->name()},
                      {"unit", c->unit()},
                      {"time", static_cast<std::size_t>(it - bases.begin())},
                      {"values", std::move(values)}});
  }
  const TimeBase* main_time =
      dataset.empty() ? nullptr : dataset.channels().front()->time_base().get();
  json checks = json::array();
  for (const auto& c : log.checks) {
    checks.push_back({{"name", c.name},
                      {"passed", c.passed},
                      {"value", c.value},
                      {"limit", c.limit},
                      {"detail", c.detail}});
  }
  json warnings = dataset.metadata().warnings;
  return {{"name", log.name},
          {"metadata", metadata_rows(dataset, main_time)},
          {"gps", gps_quality_rows(dataset, main_time)},
          {"warnings", std::move(warnings)},
          {"checks", std::move(checks)},
          {"verdict", log.verdict},
          {"window", json::array({log.window_from, log.window_to})},
          {"measure", measure_json(log.measure)},
          {"times", std::move(times)},
          {"channels", std::move(series)}};
}

// Text safe inside <script> and <style> elements: no "</" can close them early.
std::string inline_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

// A script or style inlined as it is; it must not contain "</" (checked, as that would end
// its element early).
std::string_view inline_asset(std::string_view name, std::string_view text) {
  if (text.find("</") != std::string_view::npos) {
    throw Error(fmt::format("the report asset '{}' contains \"</\" and cannot be inlined", name));
  }
  return text;
}

std::string html_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1) {
    throw Error("cannot compute a sha-256 digest");
  }
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError::CannotOpen(path, "cannot read it to compute its sha-256");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return sha256_hex(bytes.str());
}

std::string render_report_html(const ReportContent& content) {
  json logs = json::array();
  for (const auto& log : content.logs) logs.push_back(log_json(log));
  json provenance = json::array();
  for (const auto& p : content.provenance) {
    provenance.push_back({{"role", p.role}, {"path", p.path}, {"sha256", p.sha256}});
  }
  const json data = {{"title", content.title},
                     {"version", std::string(version())},
                     {"provenance", std::move(provenance)},
                     {"logs", std::move(logs)}};
  std::string payload = data.dump(-1, ' ', false, json::error_handler_t::replace);

  std::string html;
  html.reserve(payload.size() + 200000);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"mathchan " + std::string(version()) + "\">\n";
  html += "<title>" + html_escape(content.title) + "</title>\n";
  html += "<style>\n" + std::string(inline_asset("uplot_css", report_assets::uplot_css())) +
          "\n</style>\n";
  html += "<style>\n" + std::string(inline_asset("report_css", report_assets::report_css())) +
          "\n</style>\n";
  html +=
      "</head>\n<body>\n<main id=\"report\"><noscript>This report needs JavaScript to draw "
      "its plots.</noscript></main>\n";
  html += "<script type=\"application/json\" id=\"mathchan-data\">" + inline_safe(payload) +
          "</script>\n";
  html += "<script>\n" + std::string(inline_asset("uplot_js", report_assets::uplot_js())) +
          "\n</script>\n";
  html += "<script>\n" + std::string(inline_asset("report_js", report_assets::report_js())) +
          "\n</script>\n";
  html += "</body>\n</html>\n";
  return html;
}

void write_report(const ReportContent& content, const std::string& path) {
  std::vector<std::string> inputs;
  for (const auto& p : content.provenance) inputs.push_back(p.path);
  const std::string html = render_report_html(content);
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(html.data(), static_cast<long>(html.size())); },
      inputs);
}

}  // namespace mathchan
