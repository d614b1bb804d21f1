#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "io/mapped_file.hpp"
#include "io/number_parser.hpp"

namespace mathchan::io {

/// How the fields of a data row are separated.
enum class Separator {
  kBlanks,        ///< one or more spaces or tabs (.vbo)
  kQuotedCommas,  ///< commas, fields optionally in double quotes, trailing comma allowed
};

/// What the data rows are expected to look like.
struct RowLayout {
  std::string file;                                        ///< for messages
  std::vector<std::string> names;                          ///< one per field, for messages
  std::size_t time_column = static_cast<std::size_t>(-1);  ///< HHMMSS.SS column, if any
  Separator separator = Separator::kBlanks;
  unsigned threads = 0;  ///< 0 = up to 2
};

/// The numbers of the data rows, column by column.
struct ParsedRows {
  std::vector<std::vector<double>> columns;
  std::vector<double> time_of_day;  ///< nanoseconds of day of the time column (empty without one)
  std::vector<NumberShape> shapes;  ///< per column: most decimals seen, exponent seen
  std::size_t first_line = 0;       ///< file line of the first byte of the block
  /// (row, blank lines skipped before it), ascending; maps rows back to file lines.
  std::vector<std::pair<std::size_t, std::size_t>> blank_runs;

  [[nodiscard]] std::size_t rows() const noexcept {
    return columns.empty() ? 0 : columns.front().size();
  }
  /// 1-based file line of data row `row`.
  [[nodiscard]] std::size_t line_of(std::size_t row) const noexcept;
};

/// Parses the rows of text[begin, end) (the block after [data]); blank lines are skipped.
/// `first_line` is the file line at `begin`. Releases the parsed pages of `file` as it goes.
/// Throws FileError at file:line:column for a field that is not a finite number, a row with
/// too few or too many fields, and a time that is not HHMMSS.SS.
[[nodiscard]] ParsedRows parse_rows(const MappedFile& file, std::size_t begin, std::size_t end,
                                    std::size_t first_line, const RowLayout& layout);

/// Nanoseconds of day (an exact integer) of a HHMMSS.SS[S] text, split by digit position;
/// false when malformed.
[[nodiscard]] bool parse_time_of_day(std::string_view text, double& nanoseconds) noexcept;

}  // namespace mathchan::io
