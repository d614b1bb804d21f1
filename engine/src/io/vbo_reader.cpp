#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/format.h>

#include "io/readers.hpp"
#include "io/row_parser.hpp"
#include "io/text.hpp"
#include "io/time_policy.hpp"
#include "mathchan/error.hpp"
#include "mathchan/units.hpp"

namespace mathchan::io {

namespace {

struct StandardChannel {
  std::string_view pattern;  // whole lower-case [header] name
  std::string_view unit;
  std::string_view role;
};

// The channels VBOX writes no [channel units] line for (DOMAIN.md section 2).
constexpr StandardChannel kStandard[] = {
    {"satellites", "", "sats"},
    {"time", "", "time"},
    {"latitude", "arcmin", "lat"},
    {"longitude", "arcmin", "long"},
    {"velocity kmh|velocity km/h", "km/h", "speed"},
    {"velocity knots", "knots", "speed"},
    {"velocity mph", "mph", "speed"},
    {"heading", "deg", ""},
    {"height", "m", ""},
    {"vertical velocity kmh|vertical velocity km/h|vertical velocity", "km/h", ""},
    {"vertical velocity m/s", "m/s", ""},
    {"long accel g|lat accel g|long accel|lat accel", "g", ""},
    {"glonass_sats|gps_sats", "count", ""},
    {"imu kalman filter status|solution type", "", ""},
    {"event 1 time|event 2 time|trigger event time", "", ""},
    {"avifileindex|avisynctime", "", ""},
    {"yaw rate deg/s|yaw rate", "deg/s", ""},
    {"incremental time", "s", ""},
    {"long acc calc( g)?|lat acc calc( g)?", "g", ""},
    {"[xy] position( m| metres)?", "m", ""},
    {".*_raw", "", ""},
};

const StandardChannel* standard_channel(std::string_view long_name) {
  static const auto compiled = [] {
    std::vector<std::pair<const StandardChannel*, std::regex>> out;
    for (const auto& s : kStandard) out.emplace_back(&s, std::regex(std::string(s.pattern)));
    return out;
  }();
  std::string name = lower(trim(long_name));
  if (!name.empty() && name.front() == '_') {
    // the raw copies (_latitude, _velocity kmh, ...) are standard, with their base unit
    const StandardChannel* base = standard_channel(std::string_view(name).substr(1));
    static constexpr StandardChannel kRaw{"_", "", ""};
    return base != nullptr ? base : &kRaw;
  }
  for (const auto& [s, regex] : compiled) {
    if (std::regex_match(name, regex)) return s;
  }
  return nullptr;
}

std::string role_by_short_name(std::string_view name) {
  const std::string n = lower(trim(name));
  if (n == "sats" || n == "satellites") return "sats";
  if (n == "time") return "time";
  if (n == "lat" || n == "latitude") return "lat";
  if (n == "long" || n == "lng" || n == "lon" || n == "longitude") return "long";
  if (n == "velocity") return "speed";
  return {};
}

enum class Section { kPreamble, kHeader, kUnits, kComments, kColumnNames, kUnknown };

struct Header {
  std::vector<std::string> preamble;
  std::vector<std::string> long_names;
  std::vector<std::string> unit_lines;
  bool has_units = false;
  std::size_t units_line = 0;
  std::vector<std::string> comments;
  std::optional<std::vector<std::string>> column_names;
  std::size_t column_names_line = 0;
  std::vector<RawSection> unknown;
  std::size_t data_offset = 0;
  std::size_t data_line = 0;
  bool has_data = false;
  bool windows_1252 = false;
};

void drop_trailing_blanks(std::vector<std::string>& lines) {
  while (!lines.empty() && trim(lines.back()).empty()) lines.pop_back();
}

Header parse_header(std::string_view text, bool quoted_csv) {
  Header h;
  // The header decides the encoding; the data rows are ASCII numbers anyway.
  std::size_t data_at = text.size();
  {
    LineReader scan(text);
    Line line;
    while (scan.next(line)) {
      std::string_view first = trim(line.text);
      if (quoted_csv) {
        const auto fields = split_csv(line.text);
        first = fields.empty() ? std::string_view{} : trim(std::string_view(fields[0]));
        if (iequals(first, "[data]")) {
          data_at = scan.offset();
          break;
        }
        continue;
      }
      if (iequals(first, "[data]")) {
        data_at = scan.offset();
        break;
      }
    }
  }
  h.windows_1252 = !is_utf8(text.substr(0, data_at));
  LineReader reader(text);
  Line line;
  Section section = Section::kPreamble;
  while (reader.next(line)) {
    std::vector<std::string> fields;
    if (quoted_csv) {
      fields = split_csv(line.text);
      while (fields.size() > 1 && fields.back().empty()) fields.pop_back();
    } else {
      fields.emplace_back(line.text);
    }
    if (h.windows_1252) {
      for (auto& f : fields) f = windows_1252_to_utf8(f);
    }
    const std::string first(
        trim(fields.empty() ? std::string_view{} : std::string_view(fields[0])));
    if (first.size() >= 2 && first.front() == '[' && first.back() == ']' && fields.size() <= 1) {
      const std::string name = first.substr(1, first.size() - 2);
      const std::string key = lower(trim(name));
      if (key == "data") {
        h.has_data = true;
        h.data_offset = reader.offset();
        h.data_line = line.number + 1;
        break;
      }
      if (key == "header") {
        section = Section::kHeader;
      } else if (key == "channel units") {
        section = Section::kUnits;
        h.has_units = true;
        h.units_line = line.number;
      } else if (key == "comments") {
        section = Section::kComments;
      } else if (key == "column names") {
        section = Section::kColumnNames;
        h.column_names.emplace();
        h.column_names_line = line.number + 1;
      } else {
        section = Section::kUnknown;
        h.unknown.push_back(RawSection{name, {}});
      }
      continue;
    }
    std::string joined;
    for (std::size_t i = 0; i < fields.size(); ++i) joined += (i ? "," : "") + fields[i];
    switch (section) {
      case Section::kPreamble:
        if (!trim(joined).empty()) h.preamble.emplace_back(trim(joined));
        break;
      case Section::kHeader:
        if (!trim(joined).empty()) h.long_names.emplace_back(trim(joined));
        break;
      case Section::kUnits:
        h.unit_lines.emplace_back(trim(joined));
        break;
      case Section::kComments:
        h.comments.push_back(joined);
        break;
      case Section::kColumnNames:
        if (trim(joined).empty()) break;
        if (quoted_csv) {
          for (const auto& f : fields) {
            if (!trim(f).empty()) h.column_names->emplace_back(trim(f));
          }
        } else {
          for (const auto token : split_blanks(joined)) h.column_names->emplace_back(token);
        }
        break;
      case Section::kUnknown:
        h.unknown.back().lines.push_back(joined);
        break;
    }
  }
  drop_trailing_blanks(h.comments);
  for (auto& s : h.unknown) drop_trailing_blanks(s.lines);
  return h;
}

// The fields of the first data row, as texts, with the row's length in bytes.
std::vector<std::string> first_row_fields(std::string_view data, bool quoted_csv,
                                          std::size_t& line_offset, std::size_t& length) {
  LineReader reader(data);
  Line line;
  line_offset = 0;
  length = 0;
  while (reader.next(line)) {
    if (trim(line.text).empty()) {
      ++line_offset;
      continue;
    }
    std::vector<std::string> out;
    length = line.text.size();
    if (quoted_csv) {
      out = split_csv(line.text);
      while (!out.empty() && trim(out.back()).empty()) out.pop_back();
    } else {
      for (const auto token : split_blanks(line.text)) out.emplace_back(token);
    }
    return out;
  }
  return {};
}

bool looks_like_time(std::string_view text) {
  double seconds = 0.0;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto dot = text.find('.');
  return dot == 6 && parse_time_of_day(text, seconds);
}

bool number_of(std::string_view text, double& value) {
  NumberShape shape;
  const char* end = text.data() + text.size();
  const char* r = parse_number(text.data(), end, value, shape);
  return r == end;
}

bool looks_like_sats(std::string_view text) {
  double v = 0.0;
  return text.find('.') == std::string_view::npos && number_of(text, v) && v >= 0 && v <= 255;
}

bool looks_like_angle_minutes(std::string_view text, double limit) {
  double v = 0.0;
  return text.find('.') != std::string_view::npos && number_of(text, v) && std::abs(v) <= limit;
}

bool shape_fits(std::string_view role, std::string_view text) {
  if (role == "time") return looks_like_time(text);
  if (role == "sats") return looks_like_sats(text);
  if (role == "lat") return looks_like_angle_minutes(text, 90.0 * 60.0);
  if (role == "long") return looks_like_angle_minutes(text, 180.0 * 60.0);
  return true;
}

// Rows are fixed-width: a last row without a line break whose fields are shorter than in the
// row before was cut off.
void check_not_truncated(std::string_view text, std::size_t data_offset, bool quoted_csv,
                         const std::string& path, std::size_t last_line) {
  if (text.empty() || text.back() == '\n' || text.back() == '\r') return;
  std::vector<std::string_view> lines;
  std::size_t end = text.size();
  while (lines.size() < 2 && end > data_offset) {
    std::size_t start = end;
    while (start > data_offset && text[start - 1] != '\n' && text[start - 1] != '\r') --start;
    const std::string_view line = text.substr(start, end - start);
    if (!trim(line).empty()) lines.push_back(line);
    end = start;
    while (end > data_offset && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  }
  if (lines.size() < 2) return;
  auto fields = [quoted_csv](std::string_view line) {
    std::vector<std::string> out;
    if (quoted_csv) {
      out = split_csv(line);
    } else {
      for (const auto t : split_blanks(line)) out.emplace_back(t);
    }
    return out;
  };
  const auto last = fields(lines[0]);
  const auto before = fields(lines[1]);
  std::size_t column = 1;
  for (std::size_t i = 0; i < last.size() && i < before.size(); ++i) {
    column = static_cast<std::size_t>(lines[0].find(last[i], column - 1)) + 1;
    if (last[i].size() < before[i].size()) {
      throw FileError::Malformed(
          SourceLocation{path, last_line, column},
          fmt::format("the last row ends without a line break and its field '{}' is shorter "
                      "than '{}' in the row before; the file looks truncated",
                      excerpt(last[i]), excerpt(before[i])),
          "complete rows; copy the log again or cut the last row off");
    }
  }
}

}  // namespace

std::string normalise_unit(std::string_view raw, bool& known) {
  std::string text(trim(raw));
  const std::string key = lower(text);
  known = true;
  if (text.empty() || key == "(null)" || key == "null" || key == "none") return {};
  // spellings seen in real logs that are not units as such
  if (key.rfind("\u00b0_(degree", 0) == 0 || key == "\u00b0 (degrees)" || key == "degrees") {
    return "deg";
  }
  if (key == "sats") return "count";
  if (key == "unix time") return "s";
  known = parse_unit(text).has_value();
  return text;
}

void require_text(std::string_view text, const std::string& path) {
  const std::string_view head = text.substr(0, 4096);
  std::size_t line = 1;
  std::size_t column = 1;
  for (const char ch : head) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      ++line;
      column = 1;
      continue;
    }
    if ((c < 0x20 && c != '\t' && c != '\r' && c != '\f') || c == 0x7F) {
      throw FileError::Malformed(SourceLocation{path, line, column},
                                 fmt::format("byte 0x{:02x} is not text; this is not a log", c),
                                 "a text log (.vbo or .csv)");
    }
    ++column;
  }
}

Table read_vbo_table(const MappedFile& file, const std::string& path, const ReadOptions& options,
                     bool quoted_csv) {
  const std::string_view text = file.text();
  if (text.empty()) {
    throw FileError::Malformed(SourceLocation{path, 0, 0}, "the file is empty",
                               "a .vbo log with [header], [column names] and [data] sections");
  }
  require_text(text, path);
  Header h = parse_header(text, quoted_csv);
  if (!h.has_data) {
    std::size_t lines = 0;
    LineReader counter(text);
    Line line;
    while (counter.next(line)) lines = line.number;
    throw FileError::Malformed(SourceLocation{path, lines, 0},
                               "no [data] section (is the file truncated?)",
                               "a [data] line followed by the sample rows");
  }
  Table table;
  table.file = path;
  FileMetadata& meta = table.metadata;
  meta.source_path = path;
  meta.format = quoted_csv ? "vbo-csv" : "vbo";
  meta.header_lines = h.preamble;
  meta.comments = h.comments;
  meta.unknown_sections = h.unknown;
  meta.attributes["encoding"] = h.windows_1252 ? "windows-1252" : "utf-8";
  for (const auto& line : h.comments) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key(trim(std::string_view(line).substr(0, colon)));
    const std::string value(trim(std::string_view(line).substr(colon + 1)));
    if (!key.empty() && !value.empty()) meta.attributes["comment." + lower(key)] = value;
  }

  std::size_t skipped = 0;
  std::size_t first_length = 0;
  const std::vector<std::string> first =
      first_row_fields(text.substr(h.data_offset), quoted_csv, skipped, first_length);
  if (first.empty()) {
    throw FileError::Malformed(SourceLocation{path, h.data_line, 0},
                               "[data] has no rows (is the file truncated?)",
                               "at least one row of numbers after [data]");
  }
  const std::size_t n = first.size();
  // A first row shorter than both name lists is cut short, not a file with fewer columns.
  if (h.column_names && h.column_names->size() > n && h.long_names.size() > n) {
    const std::size_t expected = std::min(h.column_names->size(), h.long_names.size());
    throw FileError::Malformed(
        SourceLocation{path, h.data_line + skipped, first_length + 1},
        fmt::format("row ends after {} of {} fields", n, expected),
        fmt::format("{} fields per row as in the column names (is the file truncated?)", expected));
  }

  // Names: [column names] when it matches the rows, else [header], else generic names.
  std::vector<std::string> short_names;
  if (h.column_names && h.column_names->size() == n) {
    short_names = *h.column_names;
  } else {
    if (h.column_names) {
      meta.warnings.push_back(fmt::format(
          "{}:{}: [column names] has {} names for {} columns (a name with a space?); using the "
          "[header] names",
          path, h.column_names_line, h.column_names->size(), n));
    } else {
      meta.warnings.push_back(
          fmt::format("{}: no [column names] section; using the [header] names", path));
    }
    if (h.long_names.size() == n) {
      short_names = h.long_names;
    } else {
      meta.warnings.push_back(fmt::format(
          "{}: [header] has {} names for {} columns; unnamed columns are called column_N", path,
          h.long_names.size(), n));
      for (std::size_t i = 0; i < n; ++i) {
        short_names.push_back(i < h.long_names.size() ? h.long_names[i]
                                                      : fmt::format("column_{}", i + 1));
      }
    }
  }
  std::vector<std::string> long_names = h.long_names.size() == n ? h.long_names : short_names;

  // Roles by name, checked against the values of the first row.
  std::vector<std::string> roles(n);
  for (std::size_t i = 0; i < n; ++i) {
    roles[i] = role_by_short_name(short_names[i]);
    if (roles[i].empty()) {
      if (const auto* s = standard_channel(long_names[i]); s != nullptr) roles[i] = s->role;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (roles[i].empty() || roles[i] == "speed") continue;
    if (!shape_fits(roles[i], first[i])) {
      meta.warnings.push_back(fmt::format(
          "{}:{}: column '{}' is named like {} but holds '{}'; not used as {}", path,
          h.data_line + skipped, short_names[i], roles[i], excerpt(first[i]), roles[i]));
      roles[i].clear();
    }
  }
  auto find_role = [&](std::string_view role) {
    return static_cast<std::size_t>(std::find(roles.begin(), roles.end(), role) - roles.begin());
  };
  std::size_t time_col = find_role("time");
  if (time_col == n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (roles[i].empty() && looks_like_time(first[i])) {
        time_col = i;
        roles[i] = "time";
        meta.warnings.push_back(fmt::format(
            "{}: column '{}' holds the time of day (found by its values)", path, short_names[i]));
        break;
      }
    }
  }
  if (time_col == n) {
    throw FileError::Malformed(SourceLocation{path, h.data_line + skipped, 1},
                               "no column holds the time", "a 'time' column with HHMMSS.SS values");
  }
  if (find_role("lat") == n && find_role("long") == n && time_col + 2 < n &&
      roles[time_col + 1].empty() && roles[time_col + 2].empty() &&
      shape_fits("lat", first[time_col + 1]) && shape_fits("long", first[time_col + 2])) {
    roles[time_col + 1] = "lat";
    roles[time_col + 2] = "long";
    meta.warnings.push_back(
        fmt::format("{}: columns '{}' and '{}' after the time are taken as latitude and longitude",
                    path, short_names[time_col + 1], short_names[time_col + 2]));
  }

  // Units: standard channels by name, the others from [channel units] in order.
  std::vector<ColumnSpec> specs(n);
  std::vector<std::size_t> nonstandard;
  for (std::size_t i = 0; i < n; ++i) {
    ColumnSpec& spec = specs[i];
    spec.info.name = short_names[i];
    spec.info.original_name = short_names[i];
    spec.info.attributes["long_name"] = long_names[i];
    spec.role = roles[i];
    if (!roles[i].empty()) spec.info.attributes["role"] = roles[i];
    if (const auto* s = standard_channel(long_names[i]); s != nullptr) {
      spec.info.unit = std::string(s->unit);
      spec.info.attributes["standard"] = "1";
    } else {
      nonstandard.push_back(i);
    }
  }
  if (h.has_units) {
    std::vector<std::string> lines = h.unit_lines;
    while (lines.size() > nonstandard.size() && trim(lines.back()).empty()) lines.pop_back();
    if (lines.size() < nonstandard.size() && h.unit_lines.size() >= nonstandard.size()) {
      lines.assign(h.unit_lines.begin(),
                   h.unit_lines.begin() + static_cast<std::ptrdiff_t>(nonstandard.size()));
    }
    if (lines.size() == nonstandard.size()) {
      for (std::size_t k = 0; k < lines.size(); ++k) {
        bool known = true;
        specs[nonstandard[k]].info.unit = normalise_unit(lines[k], known);
        if (!known) {
          meta.warnings.push_back(fmt::format("{}:{}: unit '{}' of channel '{}' is not known", path,
                                              h.units_line + 1 + k, lines[k],
                                              short_names[nonstandard[k]]));
        }
      }
    } else {
      meta.warnings.push_back(fmt::format(
          "{}:{}: [channel units] has {} lines for {} non-standard channels; units left empty",
          path, h.units_line, lines.size(), nonstandard.size()));
    }
  }
  // A unit at the end of the [header] name ("velocity-calc kmh", "latacc-calc g").
  for (auto& spec : specs) {
    if (!spec.info.unit.empty()) continue;
    const auto tokens = split_blanks(spec.info.attributes["long_name"]);
    if (tokens.size() < 2) continue;
    const std::string last = lower(tokens.back());
    for (const char* u : {"kmh", "km/h", "g", "m/s", "knots", "mph", "deg", "deg/s", "m", "s"}) {
      if (last == u) {
        bool known = true;
        spec.info.unit = normalise_unit(tokens.back(), known);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (roles[i] == "lat" || roles[i] == "long") {
      if (specs[i].info.unit.empty()) specs[i].info.unit = "arcmin";
    }
  }

  RowLayout layout;
  layout.file = path;
  layout.names = short_names;
  layout.time_column = time_col;
  layout.separator = quoted_csv ? Separator::kQuotedCommas : Separator::kBlanks;
  layout.threads = options.threads;
  ParsedRows rows = parse_rows(file, h.data_offset, text.size(), h.data_line, layout);
  for (std::size_t i = 0; i < n; ++i) specs[i].shape = rows.shapes[i];
  check_not_truncated(text, h.data_offset, quoted_csv, path,
                      rows.rows() > 0 ? rows.line_of(rows.rows() - 1) : 0);

  table.specs = std::move(specs);
  table.values = std::move(rows.columns);
  // Seconds from the first row, from exact integers: 0.2 s stays the double nearest 0.2.
  table.seconds = std::move(rows.time_of_day);
  const double first_ns = table.seconds.empty() ? 0.0 : table.seconds.front();
  for (double& t : table.seconds) t = (t - first_ns) / 1e9;
  table.utc_of_seconds_zero = first_ns / 1e9;
  auto line_map = std::make_shared<std::vector<std::pair<std::size_t, std::size_t>>>(
      std::move(rows.blank_runs));
  const std::size_t first_line = rows.first_line;
  table.line_of = [line_map, first_line](std::size_t row) {
    std::size_t blanks = 0;
    const auto it =
        std::upper_bound(line_map->begin(), line_map->end(), row,
                         [](std::size_t r, const std::pair<std::size_t, std::size_t>& run) {
                           return r < run.first;
                         });
    if (it != line_map->begin()) blanks = std::prev(it)->second;
    return first_line + row + blanks;
  };
  unwrap_midnight(table.seconds, table.metadata.time_defects, table.line_of);
  return table;
}

}  // namespace mathchan::io

namespace mathchan::io {

bool is_standard_vbo_channel(std::string_view long_name) {
  return standard_channel(long_name) != nullptr;
}

}  // namespace mathchan::io
