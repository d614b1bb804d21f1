#include "io/row_parser.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <thread>

#include <fmt/format.h>

#include "huge_pages.hpp"
#include "io/text.hpp"
#include "mathchan/error.hpp"

namespace mathchan::io {

std::size_t ParsedRows::line_of(std::size_t row) const noexcept {
  std::size_t blanks = 0;
  for (const auto& [at, count] : blank_runs) {
    if (at > row) break;
    blanks = count;
  }
  return first_line + row + blanks;
}

bool parse_time_of_day(std::string_view text, double& nanoseconds) noexcept {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  if (whole.empty() || whole.size() > 6) return false;
  for (const char c : whole) {
    if (c < '0' || c > '9') return false;
  }
  unsigned value = 0;
  for (const char c : whole) value = value * 10 + static_cast<unsigned>(c - '0');
  const unsigned ss = value % 100;
  const unsigned mm = (value / 100) % 100;
  const unsigned hh = value / 10000;
  if (ss >= 60 || mm >= 60 || hh >= 24) return false;
  std::uint64_t fraction_ns = 0;
  if (dot != std::string_view::npos) {
    const std::string_view digits = text.substr(dot + 1);
    if (digits.size() > 9) return false;
    std::uint64_t f = 0;
    for (const char c : digits) {
      if (c < '0' || c > '9') return false;
      f = f * 10 + static_cast<unsigned>(c - '0');
    }
    for (std::size_t k = digits.size(); k < 9; ++k) f *= 10;
    fraction_ns = f;
  }
  // an exact integer in a double (< 2^53)
  nanoseconds = static_cast<double>(static_cast<std::uint64_t>(hh * 3600 + mm * 60 + ss) *
                                        std::uint64_t{1000000000} +
                                    fraction_ns);
  return true;
}

namespace {

struct Chunk {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t lines = 0;      // upper bound of rows
  std::size_t first_row = 0;  // where its rows go
  std::size_t first_line = 0;
  std::size_t rows = 0;                                         // rows actually written
  std::vector<std::pair<std::size_t, std::size_t>> blank_runs;  // (local row, blanks so far)
  std::vector<NumberShape> shapes;
  std::exception_ptr error;
  std::size_t error_line = 0;
};

[[noreturn]] void throw_at(const RowLayout& layout, std::size_t line, std::size_t column,
                           const std::string& what, const std::string& expected) {
  throw FileError::Malformed(SourceLocation{layout.file, line, column}, what, expected);
}

std::string field_name(const RowLayout& layout, std::size_t c) {
  return c < layout.names.size() ? layout.names[c] : fmt::format("column {}", c + 1);
}

[[noreturn]] void bad_number(const RowLayout& layout, std::size_t line, const char* line_start,
                             const char* p, const char* e, std::size_t c) {
  const char* q = p;
  while (q < e && *q != ' ' && *q != '\t' && *q != ',') ++q;
  const std::string_view text(p, static_cast<std::size_t>(q - p));
  const std::string lowered = lower(text);
  const bool special =
      lowered.find("nan") != std::string::npos || lowered.find("inf") != std::string::npos ||
      (!text.empty() && text.find_first_not_of("+-.0123456789eE") == std::string_view::npos &&
       text.find_first_of("0123456789") != std::string_view::npos);
  throw_at(layout, line, static_cast<std::size_t>(p - line_start) + 1,
           fmt::format("'{}' in column '{}' is {}", excerpt(text), field_name(layout, c),
                       special ? "not a finite number" : "not a number"),
           "a finite number such as +012.345 or -1.5E-02");
}

[[noreturn]] void wrong_count(const RowLayout& layout, std::size_t line, const char* line_start,
                              const char* p, std::size_t got, bool too_many) {
  throw_at(layout, line, static_cast<std::size_t>(p - line_start) + 1,
           too_many ? fmt::format("row has more than {} fields", layout.names.size())
                    : fmt::format("row ends after {} of {} fields", got, layout.names.size()),
           fmt::format("{} fields per row as in the column names{}", layout.names.size(),
                       too_many ? "" : " (is the file truncated?)"));
}

inline bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }

// '\n' bytes in `text`, eight bytes at a time: per byte 1 where it is '\n' (an exact zero-byte
// test of text ^ '\n'), summed bytewise for up to 255 words, then across the bytes
// (in 16-bit lanes, so the total of up to 8 x 255 fits).
std::size_t count_newlines(std::string_view text) noexcept {
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
  constexpr std::uint64_t kLow7 = 0x7F7F7F7F7F7F7F7FULL;
  const char* p = text.data();
  const char* const end = p + text.size();
  std::size_t count = 0;
  while (end - p >= 8) {
    std::uint64_t sums = 0;
    for (int k = 0; k < 255 && end - p >= 8; ++k, p += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, p, 8);
      const std::uint64_t x = word ^ 0x0A0A0A0A0A0A0A0AULL;  // '\n' in every byte
      const std::uint64_t high = ((x & kLow7) + kLow7) | x;  // high bit 0 only in zero bytes
      sums += (~high >> 7) & kOnes;
    }
    const std::uint64_t pairs =
        (sums & 0x00FF00FF00FF00FFULL) + ((sums >> 8) & 0x00FF00FF00FF00FFULL);
    count += static_cast<std::size_t>((pairs * 0x0001000100010001ULL) >> 48);
  }
  for (; p < end; ++p) count += *p == '\n' ? 1U : 0U;
  return count;
}

// Parses one chunk; `columns` already sized for every row of every chunk.
void parse_chunk(std::string_view text, Chunk& chunk, const RowLayout& layout,
                 std::vector<std::vector<double>>& columns, std::vector<double>& time_of_day,
                 const MappedFile& file) {
  const std::size_t n = layout.names.size();
  chunk.shapes.assign(n, NumberShape{});
  std::vector<double*> out(n);
  for (std::size_t c = 0; c < n; ++c) out[c] = columns[c].data() + chunk.first_row;
  double* tod = time_of_day.empty() ? nullptr : time_of_day.data() + chunk.first_row;
  const char* base = text.data();
  const char* p = base + chunk.begin;
  const char* const stop = base + chunk.end;
  std::size_t row = 0;
  std::size_t line = chunk.first_line;
  std::size_t blanks = 0;
  std::size_t released = chunk.begin;
  constexpr std::size_t kReleaseStep = std::size_t{2} << 20;
  while (p < stop) {
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(stop - p)));
    const char* next = nl == nullptr ? stop : nl + 1;
    const char* e = nl == nullptr ? stop : nl;
    if (e > p && e[-1] == '\r') --e;
    const char* const line_start = p;
    const char* q = p;
    while (q < e && (is_blank(*q) || *q == '\r')) ++q;
    if (q == e) {
      ++blanks;
      chunk.blank_runs.emplace_back(row, blanks);
      p = next;
      ++line;
      continue;
    }
    for (std::size_t c = 0; c < n; ++c) {
      if (layout.separator == Separator::kBlanks) {
        while (q < e && is_blank(*q)) ++q;
        if (q == e) wrong_count(layout, line, line_start, q, c, false);
        NumberShape shape;
        double v = 0.0;
        const char* r = parse_number(q, e, v, shape);
        if (r == nullptr || (r < e && !is_blank(*r))) bad_number(layout, line, line_start, q, e, c);
        if (shape.decimals > chunk.shapes[c].decimals) chunk.shapes[c].decimals = shape.decimals;
        chunk.shapes[c].exponent = chunk.shapes[c].exponent || shape.exponent;
        out[c][row] = v;
        if (c == layout.time_column && tod != nullptr) {
          if (!parse_time_of_day(std::string_view(q, static_cast<std::size_t>(r - q)), tod[row])) {
            throw_at(layout, line, static_cast<std::size_t>(q - line_start) + 1,
                     fmt::format("'{}' in column '{}' is not a time of day",
                                 excerpt(std::string_view(q, static_cast<std::size_t>(r - q))),
                                 field_name(layout, c)),
                     "UTC time as HHMMSS.SS (hours < 24, minutes and seconds < 60)");
          }
        }
        q = r;
      } else {
        while (q < e && is_blank(*q)) ++q;
        if (q == e) wrong_count(layout, line, line_start, q, c, false);
        const bool quoted = *q == '"';
        if (quoted) ++q;
        NumberShape shape;
        double v = 0.0;
        const char* r = parse_number(q, e, v, shape);
        if (r == nullptr) bad_number(layout, line, line_start, q, e, c);
        const char* after = r;
        if (quoted) {
          if (after < e && *after == '"') {
            ++after;
          } else {
            bad_number(layout, line, line_start, q, e, c);
          }
        }
        while (after < e && is_blank(*after)) ++after;
        if (after < e && *after != ',') bad_number(layout, line, line_start, q, e, c);
        if (shape.decimals > chunk.shapes[c].decimals) chunk.shapes[c].decimals = shape.decimals;
        chunk.shapes[c].exponent = chunk.shapes[c].exponent || shape.exponent;
        out[c][row] = v;
        if (c == layout.time_column && tod != nullptr &&
            !parse_time_of_day(std::string_view(q, static_cast<std::size_t>(r - q)), tod[row])) {
          throw_at(layout, line, static_cast<std::size_t>(q - line_start) + 1,
                   fmt::format("'{}' in column '{}' is not a time of day",
                               excerpt(std::string_view(q, static_cast<std::size_t>(r - q))),
                               field_name(layout, c)),
                   "UTC time as HHMMSS.SS (hours < 24, minutes and seconds < 60)");
        }
        q = after;
        if (q < e) ++q;  // the comma
        if (c + 1 == n) {
          while (q < e && (is_blank(*q) || *q == ',' || *q == '"')) ++q;
        }
      }
    }
    while (q < e && (is_blank(*q) || *q == '\r')) ++q;
    if (q < e) wrong_count(layout, line, line_start, q, n, true);
    ++row;
    ++line;
    p = next;
    const auto done = static_cast<std::size_t>(p - base);
    if (done - released >= kReleaseStep) {
      file.release(released, done);
      released = done;
    }
  }
  chunk.rows = row;
}

}  // namespace

ParsedRows parse_rows(const MappedFile& file, std::size_t begin, std::size_t end,
                      std::size_t first_line, const RowLayout& layout) {
  const std::string_view text = file.text();
  const std::size_t n = layout.names.size();
  unsigned threads = layout.threads == 0
                         ? std::min(2u, std::max(1u, std::thread::hardware_concurrency()))
                         : layout.threads;
  if (end - begin < (std::size_t{1} << 20)) threads = 1;
  std::vector<Chunk> chunks(threads);
  std::size_t at = begin;
  for (unsigned k = 0; k < threads; ++k) {
    chunks[k].begin = at;
    std::size_t cut = k + 1 == threads ? end : begin + (end - begin) * (k + 1) / threads;
    if (cut < end) {
      const void* nl = std::memchr(text.data() + cut, '\n', end - cut);
      cut = nl == nullptr
                ? end
                : static_cast<std::size_t>(static_cast<const char*>(nl) - text.data()) + 1;
    }
    cut = std::max(cut, at);
    chunks[k].end = cut;
    at = cut;
  }
  // Line counts first, so every chunk knows where its rows go before parsing.
  std::vector<std::size_t> counts(threads, 0);
  // Windows of the mapping are released as soon as they are counted, so the text is never
  // resident in full next to the values.
  auto count_lines = [text, &file](std::size_t from, std::size_t to, std::size_t& count) {
    constexpr std::size_t kWindow = std::size_t{2} << 20;
    std::size_t newlines = 0;
    for (std::size_t window = from; window < to; window += kWindow) {
      const std::string_view part = text.substr(window, std::min(kWindow, to - window));
      newlines += count_newlines(part);
      file.release(window, window + part.size());
    }
    count = newlines + (to > from && text[to - 1] != '\n' ? 1 : 0);
  };
  {
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < threads; ++k) {
      pool.emplace_back(count_lines, chunks[k].begin, chunks[k].end, std::ref(counts[k]));
    }
    count_lines(chunks[0].begin, chunks[0].end, counts[0]);
    for (auto& t : pool) t.join();
  }
  for (unsigned k = 0; k < threads; ++k) chunks[k].lines = counts[k];
  std::size_t total = 0;
  std::size_t line = first_line;
  for (auto& chunk : chunks) {
    chunk.first_row = total;
    chunk.first_line = line;
    total += chunk.lines;
    line += chunk.lines;
  }
  ParsedRows result;
  result.first_line = first_line;
  result.columns.resize(n);
  // The columns' first touch (page faults, zeroing) is a good part of the load: spread it.
  {
    std::vector<std::exception_ptr> errors(threads);
    auto allocate = [&](unsigned k) {
      try {
        for (std::size_t c = k; c < n; c += threads) {
          result.columns[c].reserve(total);
          advise_huge_pages(result.columns[c]);
          result.columns[c].resize(total);
        }
        if (k == 0 && layout.time_column < n) result.time_of_day.resize(total);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < threads; ++k) pool.emplace_back(allocate, k);
    allocate(0);
    for (auto& t : pool) t.join();
    for (const auto& error : errors) {
      if (error) std::rethrow_exception(error);
    }
  }
  auto work = [&](Chunk& chunk) {
    try {
      parse_chunk(text, chunk, layout, result.columns, result.time_of_day, file);
    } catch (...) {
      chunk.error = std::current_exception();
    }
  };
  if (threads > 1) {
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work, std::ref(chunks[k]));
    work(chunks[0]);
    for (auto& t : pool) t.join();
  } else {
    work(chunks[0]);
  }
  for (const auto& chunk : chunks) {
    if (chunk.error) std::rethrow_exception(chunk.error);
  }
  // Close the holes left by blank lines, and merge what the chunks learnt.
  result.shapes.assign(n, NumberShape{});
  std::size_t rows = 0;
  std::size_t blanks = 0;
  for (const auto& chunk : chunks) {
    if (chunk.first_row != rows) {
      for (auto& column : result.columns) {
        std::copy(column.begin() + static_cast<std::ptrdiff_t>(chunk.first_row),
                  column.begin() + static_cast<std::ptrdiff_t>(chunk.first_row + chunk.rows),
                  column.begin() + static_cast<std::ptrdiff_t>(rows));
      }
      if (!result.time_of_day.empty()) {
        auto& t = result.time_of_day;
        std::copy(t.begin() + static_cast<std::ptrdiff_t>(chunk.first_row),
                  t.begin() + static_cast<std::ptrdiff_t>(chunk.first_row + chunk.rows),
                  t.begin() + static_cast<std::ptrdiff_t>(rows));
      }
    }
    for (const auto& [local, count] : chunk.blank_runs) {
      result.blank_runs.emplace_back(rows + local, blanks + count);
    }
    if (!chunk.blank_runs.empty()) blanks += chunk.blank_runs.back().second;
    for (std::size_t c = 0; c < n; ++c) {
      result.shapes[c].decimals = std::max(result.shapes[c].decimals, chunk.shapes[c].decimals);
      result.shapes[c].exponent = result.shapes[c].exponent || chunk.shapes[c].exponent;
    }
    rows += chunk.rows;
  }
  for (auto& column : result.columns) {
    column.resize(rows);
    column.shrink_to_fit();
  }
  if (!result.time_of_day.empty()) result.time_of_day.resize(rows);
  return result;
}

}  // namespace mathchan::io
