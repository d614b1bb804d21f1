#include "io/time_policy.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

std::string_view to_string(TimeDefectKind kind) noexcept {
  switch (kind) {
    case TimeDefectKind::kDuplicateRow:
      return "duplicate row";
    case TimeDefectKind::kRepeatedTime:
      return "repeated time";
    case TimeDefectKind::kBackwardJump:
      return "backward jump";
    case TimeDefectKind::kGap:
      return "gap";
    case TimeDefectKind::kMidnightRollover:
      return "midnight roll-over";
  }
  return "gap";
}

}  // namespace mathchan

namespace mathchan::io {

namespace {

double median_step(std::span<const double> seconds) {
  std::vector<double> steps;
  steps.reserve(seconds.size());
  for (std::size_t i = 1; i < seconds.size(); ++i) {
    const double step = seconds[i] - seconds[i - 1];
    if (step > 0.0) steps.push_back(step);
  }
  if (steps.empty()) return 0.0;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

}  // namespace

void unwrap_midnight(std::vector<double>& seconds_of_day, TimeDefects& defects,
                     const std::function<std::size_t(std::size_t)>& line_of) {
  double offset = 0.0;
  double previous = 0.0;
  for (std::size_t i = 0; i < seconds_of_day.size(); ++i) {
    const double raw = seconds_of_day[i];
    if (i > 0 && raw + 43200.0 < previous) {
      offset += 86400.0;
      TimeDefect event;
      event.kind = TimeDefectKind::kMidnightRollover;
      event.row = i;
      event.line = line_of(i);
      event.from_s = previous;
      event.to_s = raw + 86400.0;
      event.action = "unwrapped";
      defects.events.push_back(event);
    }
    previous = raw;
    seconds_of_day[i] = raw + offset;
  }
}

TimeSelection select_rows(std::span<const double> seconds,
                          const std::function<bool(std::size_t, std::size_t)>& same_row,
                          const std::function<std::size_t(std::size_t)>& line_of,
                          const std::string& file, const ReadOptions& options) {
  TimeSelection out;
  TimeDefects& d = out.defects;
  d.gap_threshold_s =
      options.gap_threshold_s > 0.0 ? options.gap_threshold_s : 2.5 * median_step(seconds);
  const bool has_threshold = d.gap_threshold_s > 0.0;
  out.kept.reserve(seconds.size());
  out.segment_starts.push_back(0);
  if (seconds.empty()) return out;
  const double t0 = seconds[0];
  out.kept.push_back(0);
  std::size_t last = 0;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t open_jump = kNone;  // event of a backward jump whose rows are still being dropped
  for (std::size_t i = 1; i < seconds.size(); ++i) {
    const double t = seconds[i];
    const double previous = seconds[last];
    if (t > previous) {
      open_jump = kNone;
      if (has_threshold && t - previous > d.gap_threshold_s) {
        ++d.gaps;
        TimeDefect event{TimeDefectKind::kGap,
                         line_of(i),
                         i,
                         previous - t0,
                         t - t0,
                         1,
                         options.split_at_gaps ? "split" : "kept"};
        d.events.push_back(event);
        if (options.split_at_gaps) out.segment_starts.push_back(out.kept.size());
      }
      out.kept.push_back(i);
      last = i;
      continue;
    }
    if (t == previous && same_row(i, last)) {
      ++d.duplicate_rows;
      if (options.duplicate_rows == TimeDefectAction::kError) {
        throw FileError::Malformed(
            SourceLocation{file, line_of(i), 1},
            fmt::format("row repeats line {} exactly (time {:.6g} s)", line_of(last), t - t0),
            "one row per time; read with duplicate rows dropped (the default) to load it");
      }
      ++d.dropped_rows;
      d.events.push_back(TimeDefect{TimeDefectKind::kDuplicateRow, line_of(i), i, previous - t0,
                                    t - t0, 1, "dropped"});
      continue;
    }
    if (options.split_at_backward_jumps && t < previous) {
      ++d.backward_jumps;
      d.events.push_back(TimeDefect{TimeDefectKind::kBackwardJump, line_of(i), i, previous - t0,
                                    t - t0, 1, "split"});
      out.segment_starts.push_back(out.kept.size());
      out.kept.push_back(i);
      last = i;
      continue;
    }
    if (options.backward_time == TimeDefectAction::kError) {
      throw FileError::Malformed(
          SourceLocation{file, line_of(i), 1},
          fmt::format("time {:.6g} s is {} the time {:.6g} s of line {}", t - t0,
                      t == previous ? "equal to" : "before", previous - t0, line_of(last)),
          "increasing times; read with the default policy to drop such rows, or split the log");
    }
    ++d.dropped_rows;
    if (open_jump != kNone) {
      ++d.events[open_jump].rows;
      continue;
    }
    const bool repeated = t == previous;
    if (repeated) {
      ++d.repeated_times;
    } else {
      ++d.backward_jumps;
    }
    d.events.push_back(
        TimeDefect{repeated ? TimeDefectKind::kRepeatedTime : TimeDefectKind::kBackwardJump,
                   line_of(i), i, previous - t0, t - t0, 1, "dropped"});
    open_jump = d.events.size() - 1;
  }
  d.segments = out.segment_starts.size();
  return out;
}

}  // namespace mathchan::io
