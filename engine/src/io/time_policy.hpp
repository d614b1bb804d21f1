#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "mathchan/log_io.hpp"
#include "mathchan/time_defects.hpp"

namespace mathchan::io {

/// Rows of one time base after the time-defect policy.
struct TimeSelection {
  std::vector<std::size_t> kept;            ///< file rows kept, in file order
  std::vector<std::size_t> segment_starts;  ///< indices into `kept` where a segment starts
  TimeDefects defects;
};

/// Applies the policy of docs/log-formats.md to `seconds` (one per file row, already unwrapped
/// across midnight). `same_row(a, b)` tells whether two rows are equal in every field;
/// `line_of(row)` gives the file line for messages and reports. Throws FileError when the
/// options say so.
[[nodiscard]] TimeSelection select_rows(
    std::span<const double> seconds, const std::function<bool(std::size_t, std::size_t)>& same_row,
    const std::function<std::size_t(std::size_t)>& line_of, const std::string& file,
    const ReadOptions& options);

/// Adds 86400 s after every drop of more than 12 h (a time of day wrapping at midnight) and
/// records each roll-over in `defects`.
void unwrap_midnight(std::vector<double>& seconds_of_day, TimeDefects& defects,
                     const std::function<std::size_t(std::size_t)>& line_of);

}  // namespace mathchan::io
