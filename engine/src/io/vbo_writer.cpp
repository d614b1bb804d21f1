#include <chrono>
#include <cmath>
#include <ctime>
#include <ostream>

#include <fmt/format.h>

#include "io/readers.hpp"
#include "io/text.hpp"
#include "mathchan/error.hpp"

namespace mathchan::io {

namespace {

std::string attribute(const ChannelInfo& info, const std::string& key) {
  const auto it = info.attributes.find(key);
  return it == info.attributes.end() ? std::string() : it->second;
}

/// How one channel's numbers are written: its file precision when it came from a file, the
/// shortest text that reads back to the same double otherwise.
std::string format_value(const ChannelInfo& info, double value) {
  const std::string decimals = attribute(info, "decimals");
  if (decimals.empty()) return fmt::format("{}", value);
  const int d = std::stoi(decimals);
  if (attribute(info, "exponent") == "1") return fmt::format("{:+.{}E}", value, d);
  if (attribute(info, "role") == "time") return fmt::format("{:0{}.{}f}", value, 7 + d, d);
  return fmt::format("{:.{}f}", value, d);
}

/// The channels a writer puts in a file: everything but the reader's derived standard
/// channels, all on one time base. Throws OutputError otherwise.
std::vector<ChannelPtr> channels_to_write(const Dataset& dataset, std::string_view format) {
  std::vector<ChannelPtr> out;
  for (const auto& channel : dataset.channels()) {
    if (attribute(channel->info(), "derived") == "standard") continue;
    if (!out.empty() && !channel->aligned_with(*out.front())) {
      throw OutputError(fmt::format(
          "cannot write channels '{}' and '{}' into one {} file: they have different time bases; "
          "resample them onto one time base first",
          out.front()->name(), channel->name(), format));
    }
    out.push_back(channel);
  }
  if (out.empty()) {
    throw OutputError(fmt::format("the dataset has no channels to write as {}", format));
  }
  return out;
}

}  // namespace

void write_vbo(const Dataset& dataset, std::ostream& out, const WriteOptions& options) {
  const auto channels = channels_to_write(dataset, ".vbo");
  for (const auto& channel : channels) {
    for (std::size_t i = 0; i < channel->size(); ++i) {
      if (!std::isfinite((*channel)[i])) {
        throw OutputError(fmt::format(
            "channel '{}' has a missing or infinite sample at t = {} s; a .vbo cannot hold it: "
            "fill the gaps or write a .csv",
            channel->name(), (*channel->time_base())[i]));
      }
    }
  }
  const auto text = [&](std::string_view s) {
    return options.vbo_windows_1252 ? utf8_to_windows_1252(s) : std::string(s);
  };
  const TimeBasePtr& time = channels.front()->time_base();
  bool has_time = false;
  for (const auto& c : channels) has_time = has_time || attribute(c->info(), "role") == "time";
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  out << fmt::format("File created on {:02}/{:02}/{:04} @ {:02}:{:02}:{:02}\r\n\r\n", local.tm_mday,
                     local.tm_mon + 1, local.tm_year + 1900, local.tm_hour, local.tm_min,
                     local.tm_sec);
  std::vector<std::string> long_names;
  std::vector<std::string> short_names;
  if (!has_time) {
    long_names.emplace_back("time");
    short_names.emplace_back("time");
  }
  for (const auto& c : channels) {
    std::string long_name = attribute(c->info(), "long_name");
    if (long_name.empty()) long_name = c->name();
    long_names.push_back(long_name);
    short_names.push_back(c->name());
  }
  out << "[header]\r\n";
  for (const auto& name : long_names) out << text(name) << "\r\n";
  out << "\r\n[channel units]\r\n";
  std::size_t index = has_time ? 0 : 1;
  for (const auto& c : channels) {
    if (!is_standard_vbo_channel(long_names[index])) out << text(c->unit()) << "\r\n";
    ++index;
  }
  out << "\r\n[comments]\r\n";
  for (const auto& line : dataset.metadata().comments) out << text(line) << "\r\n";
  if (dataset.metadata().comments.empty()) out << "Written by mathchan\r\n";
  out << "\r\n";
  for (const auto& section : dataset.metadata().unknown_sections) {
    out << '[' << text(section.name) << "]\r\n";
    for (const auto& line : section.lines) out << text(line) << "\r\n";
    out << "\r\n";
  }
  out << "[column names]\r\n";
  for (std::size_t i = 0; i < short_names.size(); ++i) out << (i ? " " : "") << short_names[i];
  out << "\r\n\r\n[data]\r\n";
  const double utc = time->utc_start().value_or(0.0);
  std::string row;
  for (std::size_t r = 0; r < time->size(); ++r) {
    row.clear();
    if (!has_time) {
      double tod = std::fmod(utc + (*time)[r], 86400.0);
      const auto whole = static_cast<long>(std::floor(tod + 5e-4));
      const double frac = std::max(0.0, tod - static_cast<double>(whole));
      row += fmt::format("{:02}{:02}{:02}.{:03}", whole / 3600, (whole / 60) % 60, whole % 60,
                         std::min(999L, std::lround(frac * 1000.0)));
    }
    for (const auto& c : channels) {
      if (!row.empty()) row += ' ';
      row += format_value(c->info(), (*c)[r]);
    }
    row += "\r\n";
    out << row;
  }
}

void write_csv(const Dataset& dataset, std::ostream& out, const WriteOptions& options) {
  const auto channels = channels_to_write(dataset, ".csv");
  const char sep = options.csv_delimiter;
  auto quote = [sep](const std::string& s) {
    if (s.find(sep) == std::string::npos && s.find('"') == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  out << "time_s";
  for (const auto& c : channels) out << sep << quote(c->name());
  out << "\n";
  if (options.csv_unit_row) {
    out << "s";
    for (const auto& c : channels) out << sep << quote(c->unit());
    out << "\n";
  }
  const TimeBasePtr& time = channels.front()->time_base();
  std::string row;
  for (std::size_t r = 0; r < time->size(); ++r) {
    row = fmt::format("{}", (*time)[r]);
    for (const auto& c : channels) {
      row += sep;
      const double v = (*c)[r];
      if (std::isfinite(v)) row += format_value(c->info(), v);
    }
    row += '\n';
    out << row;
  }
}

}  // namespace mathchan::io
