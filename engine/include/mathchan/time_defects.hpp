#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/export.hpp"

namespace mathchan {

/// What a reader found wrong (or noteworthy) in a log's time column.
enum class TimeDefectKind {
  kDuplicateRow,      ///< a row identical in every field to the row before it
  kRepeatedTime,      ///< a row with the same time as the row before but other values
  kBackwardJump,      ///< a row whose time is before the row before it
  kGap,               ///< a step longer than the gap threshold
  kMidnightRollover,  ///< the time of day wrapped from about 24 h to about 0 h (handled)
};

/// "duplicate row", "repeated time", "backward jump", "gap", "midnight roll-over".
[[nodiscard]] MATHCHAN_API std::string_view to_string(TimeDefectKind kind) noexcept;

/// One event of the time column, with where it happened.
struct TimeDefect {
  TimeDefectKind kind = TimeDefectKind::kGap;
  std::size_t line = 0;  ///< 1-based line of the (first) row concerned in the file
  std::size_t row = 0;   ///< 0-based index of that row among the file's data rows
  double from_s = 0.0;   ///< time of the last kept row before it, seconds from the first sample
  double to_s = 0.0;     ///< time of the row itself, seconds from the first sample
  std::size_t rows = 1;  ///< rows the event covers (e.g. rows dropped after a backward jump)
  std::string action;    ///< what the reader did: "dropped", "kept", "split", "unwrapped"
};

/// The time-defect report of one log (see docs/log-formats.md for the policy).
struct TimeDefects {
  std::size_t duplicate_rows = 0;  ///< exact duplicate rows (dropped by default)
  std::size_t repeated_times = 0;  ///< rows repeating the previous time with other values
  std::size_t backward_jumps = 0;  ///< backward jumps (events, not rows)
  std::size_t gaps = 0;            ///< steps longer than gap_threshold_s
  std::size_t dropped_rows = 0;    ///< rows not in the time base, for any reason
  std::size_t segments = 1;        ///< segments the log was split into
  double gap_threshold_s = 0.0;    ///< the threshold used for gaps
  std::vector<TimeDefect> events;  ///< every event, in file order

  /// True when nothing was found (roll-overs do not count).
  [[nodiscard]] bool clean() const noexcept {
    return duplicate_rows == 0 && repeated_times == 0 && backward_jumps == 0 && gaps == 0;
  }
};

}  // namespace mathchan
