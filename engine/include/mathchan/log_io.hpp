#pragma once

#include <map>
#include <string>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"

namespace mathchan {

/// What a reader does with a row whose time is not after the last kept row's time.
enum class TimeDefectAction {
  kDrop,   ///< leave the row out of the time base and report it (TimeDefects)
  kError,  ///< throw FileError pointing at the row
};

/// How a reader interprets a log. The defaults follow docs/log-formats.md.
struct ReadOptions {
  /// Force a producer profile ("vbox", "racebox", "racechrono", "aim", "harrys", "generic");
  /// "" detects it from the file.
  std::string producer;
  /// Rows identical in every field to the row before.
  TimeDefectAction duplicate_rows = TimeDefectAction::kDrop;
  /// Rows repeating the previous time with other values, and backward jumps (the rows up to
  /// the first one after the last kept time). Never reordered.
  TimeDefectAction backward_time = TimeDefectAction::kDrop;
  /// Steps longer than this are reported as gaps; <= 0 means 2.5 x the median step.
  double gap_threshold_s = 0.0;
  /// read_log_segments only: start a new segment at every gap.
  bool split_at_gaps = false;
  /// read_log_segments only: start a new segment at every backward jump instead of dropping.
  bool split_at_backward_jumps = false;
  /// Per-channel overrides of the producer profile, by channel name (after mapping) or by
  /// the file's own name.
  std::map<std::string, SignConvention> conventions;
  std::map<std::string, std::string> units;
  /// CSV: the column holding the time ("" = detect: a column named like time/timestamp).
  std::string time_column;
  /// Threads used to parse the data rows; 0 = up to 2 (the hardware concurrency).
  unsigned threads = 0;
};

/// How a writer formats its output.
struct WriteOptions {
  /// CSV: write a second header row with the units.
  bool csv_unit_row = true;
  /// CSV: field separator.
  char csv_delimiter = ',';
  /// .vbo: write the header texts in Windows-1252 (what VBOX Tools expects) instead of UTF-8.
  bool vbo_windows_1252 = true;
  /// Files that must never be overwritten besides the dataset's own source.
  std::vector<std::string> inputs;
};

/// Reads a log; the format comes from the content and extension (.vbo, .csv). Channel names
/// are valid expression identifiers (the file's own name is kept in original_name), units and
/// sign conventions come from the producer profile, the time base is seconds from the first
/// kept sample (UTC start in TimeBase::utc_start), and time defects are handled by the policy
/// in `options` and reported in metadata().time_defects. Throws FileError with
/// file:line:column on malformed input.
[[nodiscard]] MATHCHAN_API Dataset read_log(const std::string& path,
                                            const ReadOptions& options = {});

/// Like read_log, but split at gaps and/or backward jumps when the options ask for it. Every
/// segment keeps the file's time reference (t = 0 at the file's first kept sample).
[[nodiscard]] MATHCHAN_API std::vector<Dataset> read_log_segments(const std::string& path,
                                                                  const ReadOptions& options = {});

/// Writes a log atomically; the format comes from the extension (.vbo, .csv). Channels the
/// reader derived (attribute "derived" = "standard") are not written: reading the file back
/// derives them again. Throws OutputError; never overwrites `dataset.metadata().source_path`
/// or any of `options.inputs`.
MATHCHAN_API void write_log(const Dataset& dataset, const std::string& path,
                            const WriteOptions& options = {});

/// Maps a name to a valid expression identifier [A-Za-z_][A-Za-z0-9_]*: runs of other
/// characters become one '_', a leading digit gets a '_' before it, an empty name becomes
/// "channel".
[[nodiscard]] MATHCHAN_API std::string to_identifier(std::string_view name);

}  // namespace mathchan
