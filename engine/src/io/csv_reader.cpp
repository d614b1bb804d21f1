#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "io/readers.hpp"
#include "io/text.hpp"
#include "mathchan/error.hpp"

namespace mathchan::io {

namespace {

struct CsvLine {
  std::string text;  // UTF-8
  std::size_t number = 0;
};

bool all_empty(const std::vector<std::string>& fields) {
  return std::all_of(fields.begin(), fields.end(),
                     [](const std::string& f) { return trim(f).empty(); });
}

bool is_number(std::string_view text) {
  text = trim(text);
  if (text.empty()) return false;
  double v = 0.0;
  NumberShape shape;
  return parse_number(text.data(), text.data() + text.size(), v, shape) ==
         text.data() + text.size();
}

// A data row: every field empty or a number, at least one number.
bool is_numeric_row(const std::vector<std::string>& fields) {
  bool any = false;
  for (const auto& f : fields) {
    if (trim(f).empty()) continue;
    if (!is_number(f)) return false;
    any = true;
  }
  return any;
}

char detect_delimiter(const std::vector<CsvLine>& lines) {
  char best = ',';
  std::size_t best_fields = 0;
  for (const char d : {',', ';', '\t', '|'}) {
    std::map<std::size_t, std::size_t> counts;
    std::size_t seen = 0;
    for (auto it = lines.rbegin(); it != lines.rend() && seen < 20; ++it) {
      if (trim(it->text).empty()) continue;
      ++counts[split_csv(it->text, d).size()];
      ++seen;
    }
    if (counts.empty()) continue;
    const auto mode = std::max_element(counts.begin(), counts.end(),
                                       [](auto& a, auto& b) { return a.second < b.second; });
    if (mode->first > best_fields && mode->first > 1) {
      best = d;
      best_fields = mode->first;
    }
  }
  return best;
}

std::string source_label(std::string_view raw) {
  std::string_view s = trim(raw);
  const auto colon = s.find(':');
  if (colon != std::string_view::npos) s = trim(s.substr(colon + 1));
  return to_identifier(s);
}

std::string role_of(const std::string& name) {
  const std::string n = lower(trim(name));
  if (n == "lat" || n == "latitude" || n == "gps latitude") return "lat";
  if (n == "lon" || n == "long" || n == "lng" || n == "longitude" || n == "gps longitude") {
    return "long";
  }
  if (n == "speed" || n == "velocity" || n == "gps speed") return "speed";
  if (n == "sats" || n == "satellites" || n == "gps nsat") return "sats";
  return {};
}

}  // namespace

Table read_csv_table(const MappedFile& file, const std::string& path, const ReadOptions& options) {
  const std::string_view raw = file.text();
  if (raw.empty()) {
    throw FileError::Malformed(SourceLocation{path, 0, 0}, "the file is empty",
                               "a CSV log with a header row and rows of numbers");
  }
  require_text(raw, path);
  const bool cp1252 = !is_utf8(raw.substr(0, std::min<std::size_t>(raw.size(), 1 << 16)));
  std::vector<CsvLine> lines;
  {
    LineReader reader(raw);
    Line line;
    while (reader.next(line)) {
      lines.push_back(
          CsvLine{cp1252 ? windows_1252_to_utf8(line.text) : std::string(line.text), line.number});
    }
  }
  const char delimiter = detect_delimiter(lines);
  // The data start: the first row of numbers as wide as most rows of the file.
  std::map<std::size_t, std::size_t> widths;
  for (const auto& line : lines) {
    if (!trim(line.text).empty()) ++widths[split_csv(line.text, delimiter).size()];
  }
  const std::size_t modal =
      widths.empty() ? 0 : std::max_element(widths.begin(), widths.end(), [](auto& a, auto& b) {
                             return a.second < b.second;
                           })->first;
  std::size_t data = lines.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto fields = split_csv(lines[i].text, delimiter);
    if (fields.size() != modal || all_empty(fields) || !is_numeric_row(fields)) continue;
    data = i;
    n = fields.size();
    break;
  }
  if (data == lines.size()) {
    throw FileError::Malformed(SourceLocation{path, lines.empty() ? 0 : lines.back().number, 0},
                               "no rows of numbers found",
                               "a header row followed by rows of numbers separated by commas");
  }
  // Header rows: up to three non-empty, non-numeric rows right above the data (blank rows
  // between them and the data are skipped): names, then units, then sources.
  std::size_t i = data;
  while (i > 0 && all_empty(split_csv(lines[i - 1].text, delimiter))) --i;
  std::vector<std::size_t> header_rows;
  while (i > 0 && header_rows.size() < 3) {
    const auto fields = split_csv(lines[i - 1].text, delimiter);
    if (all_empty(fields) || is_numeric_row(fields) || fields.size() < n) break;
    header_rows.push_back(i - 1);
    --i;
  }
  std::reverse(header_rows.begin(), header_rows.end());
  const std::size_t metadata_end = i;
  Table table;
  table.file = path;
  FileMetadata& meta = table.metadata;
  meta.source_path = path;
  meta.format = "csv";
  meta.attributes["encoding"] = cp1252 ? "windows-1252" : "utf-8";
  for (std::size_t k = 0; k < metadata_end; ++k) {
    if (trim(lines[k].text).empty()) continue;
    meta.header_lines.push_back(lines[k].text);
    auto fields = split_csv(lines[k].text, delimiter);
    while (!fields.empty() && trim(fields.back()).empty()) fields.pop_back();
    if (fields.size() >= 2) {
      std::string value;
      for (std::size_t f = 1; f < fields.size(); ++f) value += (f > 1 ? "," : "") + fields[f];
      meta.attributes["csv." + lower(trim(fields[0]))] = value;
    }
  }
  std::vector<std::string> names(n);
  std::vector<std::string> units(n);
  std::vector<std::string> sources(n);
  const auto row = [&](std::size_t k) {
    auto fields = split_csv(lines[header_rows[k]].text, delimiter);
    fields.resize(n);
    return fields;
  };
  if (!header_rows.empty()) names = row(0);
  if (header_rows.size() >= 2) units = row(1);
  const std::size_t units_line = header_rows.size() >= 2 ? lines[header_rows[1]].number : 0;
  if (header_rows.size() >= 3) sources = row(2);
  for (std::size_t c = 0; c < n; ++c) {
    if (trim(names[c]).empty()) names[c] = fmt::format("column_{}", c + 1);
  }
  if (header_rows.empty()) {
    meta.warnings.push_back(
        fmt::format("{}: no header row; the columns are called column_1 ... column_{}", path, n));
  }
  meta.producer = options.producer;

  // Choose the time column.
  std::size_t time_col = n;
  if (!options.time_column.empty()) {
    for (std::size_t c = 0; c < n; ++c) {
      if (names[c] == options.time_column || to_identifier(names[c]) == options.time_column) {
        time_col = c;
      }
    }
    if (time_col == n) {
      throw UsageError(fmt::format("'{}' has no column '{}' to use as time{}", path,
                                   options.time_column,
                                   did_you_mean(nearest_names(options.time_column, names))));
    }
  } else {
    for (const char* wanted :
         {"time", "timestamp", "time_s", "time (s)", "t", "elapsed_time", "elapsed time"}) {
      for (std::size_t c = 0; c < n && time_col == n; ++c) {
        if (lower(trim(names[c])) == wanted) time_col = c;
      }
    }
    if (time_col == n) {
      time_col = 0;
      meta.warnings.push_back(fmt::format(
          "{}: no column named like time; using the first column '{}' as time", path, names[0]));
    }
  }

  // Parse the rows.
  std::vector<std::vector<double>> values(n);
  std::vector<NumberShape> shapes(n);
  std::vector<std::size_t> line_numbers;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = data; k < lines.size(); ++k) {
    const std::string& text = lines[k].text;
    if (trim(text).empty()) continue;
    auto fields = split_csv(text, delimiter);
    if (all_empty(fields)) continue;
    while (fields.size() > n && trim(fields.back()).empty()) fields.pop_back();
    auto column_of = [&](std::size_t f) {
      std::size_t pos = 0;
      for (std::size_t s = 0; s < f; ++s) {
        pos = text.find(delimiter, pos);
        if (pos == std::string::npos) return text.size() + 1;
        ++pos;
      }
      return pos + 1;
    };
    if (fields.size() != n) {
      throw FileError::Malformed(
          SourceLocation{path, lines[k].number, column_of(std::min(fields.size(), n))},
          fmt::format("row has {} fields", fields.size()),
          fmt::format("{} fields as in the header row{}", n,
                      fields.size() < n ? " (is the file truncated?)" : ""));
    }
    for (std::size_t c = 0; c < n; ++c) {
      const std::string_view f = trim(fields[c]);
      double v = nan;
      if (!f.empty()) {
        NumberShape shape;
        if (parse_number(f.data(), f.data() + f.size(), v, shape) != f.data() + f.size()) {
          const std::string low = lower(f);
          const bool special =
              low.find("nan") != std::string::npos || low.find("inf") != std::string::npos;
          throw FileError::Malformed(SourceLocation{path, lines[k].number, column_of(c)},
                                     fmt::format("'{}' in column '{}' is {}", excerpt(f), names[c],
                                                 special ? "not a finite number" : "not a number"),
                                     "a finite number, or an empty field for a missing sample");
        }
        shapes[c].decimals = std::max(shapes[c].decimals, shape.decimals);
        shapes[c].exponent = shapes[c].exponent || shape.exponent;
      } else if (c == time_col) {
        throw FileError::Malformed(SourceLocation{path, lines[k].number, column_of(c)},
                                   fmt::format("the time column '{}' is empty", names[c]),
                                   "a time on every row");
      }
      values[c].push_back(v);
    }
    line_numbers.push_back(lines[k].number);
  }
  lines.clear();
  lines.shrink_to_fit();

  // Time in seconds.
  const std::string time_unit = lower(trim(units[time_col]));
  table.seconds = values[time_col];
  double scale = 1.0;
  if (time_unit == "ms") scale = 1e-3;
  if (time_unit == "us" || time_unit == "\u00b5s") scale = 1e-6;
  const bool unix_time =
      time_unit == "unix time" || (!table.seconds.empty() && table.seconds.front() > 1e8);
  for (auto& t : table.seconds) t *= scale;
  if (unix_time) {
    table.utc_of_seconds_zero = 0.0;
    // A date only for a time gmtime can convert (the year 1970 up to 9999).
    constexpr double kYear10000 = 253402300800.0;
    if (!table.seconds.empty() && table.seconds.front() >= 0.0 &&
        table.seconds.front() < kYear10000) {
      const auto day = static_cast<std::time_t>(std::floor(table.seconds.front()));
      std::tm utc{};
      ::gmtime_r(&day, &utc);
      meta.attributes["utc_date"] =
          fmt::format("{:04}-{:02}-{:02}", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday);
    }
  }
  auto numbers = std::make_shared<std::vector<std::size_t>>(std::move(line_numbers));
  table.line_of = [numbers](std::size_t r) { return r < numbers->size() ? (*numbers)[r] : 0; };

  // Columns, with names told apart by source when repeated.
  std::map<std::string, std::size_t> name_count;
  for (const auto& name : names) ++name_count[to_identifier(name)];
  std::set<std::string> unknown_units;
  std::set<std::string> roles_taken;
  table.specs.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    ColumnSpec& spec = table.specs[c];
    spec.info.original_name = std::string(trim(names[c]));
    spec.info.name = spec.info.original_name;
    const std::string source = source_label(sources[c]);
    if (!trim(sources[c]).empty()) spec.info.attributes["source"] = std::string(trim(sources[c]));
    if (name_count[to_identifier(names[c])] > 1 && !source.empty() && source != "channel") {
      spec.info.name = to_identifier(names[c]) + "_" + source;
    }
    bool known = true;
    spec.info.unit = normalise_unit(units[c], known);
    if (!known && unknown_units.insert(spec.info.unit).second) {
      meta.warnings.push_back(fmt::format("{}:{}: unit '{}' (column '{}') is not known", path,
                                          units_line, spec.info.unit, names[c]));
    }
    spec.shape = shapes[c];
    if (c == time_col) {
      spec.info.attributes["role"] = "time_s";
    } else {
      const std::string role = role_of(names[c]);
      if (!role.empty() && roles_taken.insert(role).second) {
        spec.role = role;
        spec.info.attributes["role"] = role;
      }
    }
  }
  // One time base per source when the sources sample at different rows.
  if (header_rows.size() >= 3) {
    std::map<std::string, std::vector<std::size_t>> by_source;
    for (std::size_t c = 0; c < n; ++c) {
      by_source[c == time_col ? std::string() : std::string(trim(sources[c]))].push_back(c);
    }
    std::map<std::vector<std::size_t>, std::size_t> by_rows;
    const std::size_t rows = table.seconds.size();
    for (const auto& [source, columns] : by_source) {
      std::vector<std::size_t> present;
      for (std::size_t r = 0; r < rows; ++r) {
        bool any = false;
        for (const auto c : columns) any = any || !std::isnan(values[c][r]);
        if (any) present.push_back(r);
      }
      if (present.size() == rows) present.clear();
      const auto [it, inserted] = by_rows.emplace(present, table.groups.size());
      if (inserted) table.groups.push_back(ColumnGroup{{}, present});
      auto& group = table.groups[it->second];
      group.columns.insert(group.columns.end(), columns.begin(), columns.end());
    }
    for (auto& group : table.groups) std::sort(group.columns.begin(), group.columns.end());
    if (table.groups.size() == 1) table.groups.clear();
  }
  table.values = std::move(values);
  // A row of a group is a repeated row only by the columns of that group.
  return table;
}

}  // namespace mathchan::io
