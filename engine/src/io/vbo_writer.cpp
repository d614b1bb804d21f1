#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <functional>
#include <iterator>
#include <ostream>
#include <span>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "io/number_writer.hpp"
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
ValueFormat value_format(const ChannelInfo& info) {
  const std::string decimals = attribute(info, "decimals");
  if (decimals.empty()) return {};
  const int d = std::stoi(decimals);
  if (attribute(info, "exponent") == "1") return {ValueStyle::kExponent, d};
  if (attribute(info, "role") == "time") return {ValueStyle::kTime, d};
  return {ValueStyle::kFixed, d};
}

/// Writes rows [0, rows) made by `format_row(row, text)` in order; large outputs are formatted
/// in blocks on two threads while the blocks before are written.
void write_rows(std::ostream& out, std::size_t rows,
                const std::function<void(std::size_t, std::string&)>& format_row) {
  constexpr std::size_t kBlock = 2048;
  const unsigned threads =
      rows < 4 * kBlock ? 1U : std::min(2U, std::max(1U, std::thread::hardware_concurrency()));
  auto format_block = [&](std::size_t begin, std::string& text) {
    text.clear();
    const std::size_t end = std::min(rows, begin + kBlock);
    for (std::size_t r = begin; r < end; ++r) format_row(r, text);
  };
  if (threads == 1) {
    std::string text;
    for (std::size_t begin = 0; begin < rows; begin += kBlock) {
      format_block(begin, text);
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
    }
    return;
  }
  // Round k formats `threads` blocks while round k - 1 is written.
  std::vector<std::string> ready(threads);
  std::vector<std::string> next(threads);
  std::size_t begin = 0;
  std::size_t pending = 0;  // blocks in `ready`
  while (begin < rows || pending > 0) {
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(threads);
    std::size_t formed = 0;
    for (unsigned k = 0; k < threads && begin < rows; ++k, begin += kBlock, ++formed) {
      pool.emplace_back([&, k, begin] {
        try {
          format_block(begin, next[k]);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      });
    }
    for (std::size_t k = 0; k < pending; ++k) {
      out.write(ready[k].data(), static_cast<std::streamsize>(ready[k].size()));
    }
    for (auto& t : pool) t.join();
    for (auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    std::swap(ready, next);
    pending = formed;
  }
}

/// The channels a writer puts in a file: everything but the reader's derived standard
/// channels, all on one time base. Throws OutputError otherwise.
// Each channel's number format, worked out once, and its values.
std::pair<std::vector<ValueFormat>, std::vector<std::span<const double>>> columns_to_write(
    const std::vector<ChannelPtr>& channels) {
  std::vector<ValueFormat> formats;
  std::vector<std::span<const double>> values;
  for (const auto& c : channels) {
    formats.push_back(value_format(c->info()));
    values.push_back(c->values());
  }
  return {std::move(formats), std::move(values)};
}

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
  const auto columns = columns_to_write(channels);
  const auto& formats = columns.first;
  const auto& values = columns.second;
  write_rows(out, time->size(), [&](std::size_t r, std::string& row) {
    const std::size_t start = row.size();
    if (!has_time) {
      double tod = std::fmod(utc + (*time)[r], 86400.0);
      const auto whole = static_cast<long>(std::floor(tod + 5e-4));
      const double frac = std::max(0.0, tod - static_cast<double>(whole));
      fmt::format_to(std::back_inserter(row), "{:02}{:02}{:02}.{:03}", whole / 3600,
                     (whole / 60) % 60, whole % 60, std::min(999L, std::lround(frac * 1000.0)));
    }
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (row.size() != start) row += ' ';
      append_value(row, formats[c], values[c][r]);
    }
    row += "\r\n";
  });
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
  const auto columns = columns_to_write(channels);
  const auto& formats = columns.first;
  const auto& values = columns.second;
  write_rows(out, time->size(), [&](std::size_t r, std::string& row) {
    append_value(row, ValueFormat{}, (*time)[r]);
    for (std::size_t c = 0; c < values.size(); ++c) {
      row += sep;
      const double v = values[c][r];
      if (std::isfinite(v)) append_value(row, formats[c], v);
    }
    row += '\n';
  });
}

}  // namespace mathchan::io
