#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"

namespace mathchan {

/// One row of the VBOX Measure table: statistics of one channel over a time window, from its
/// finite samples inside [from, to].
struct MeasureRow {
  std::string channel;
  std::string unit;
  double start = 0.0;       ///< first finite value in the window
  double end = 0.0;         ///< last finite value in the window
  double difference = 0.0;  ///< end - start
  double maximum = 0.0;
  double minimum = 0.0;
  double average = 0.0;
  double sigma = 0.0;  ///< standard deviation
  std::size_t count = 0;
  double duration = 0.0;  ///< seconds from the first to the last finite sample
};

/// One check a test script made, with its verdict.
struct ReportCheck {
  std::string name;
  bool passed = false;
  std::string value;   ///< measured value with unit, as text
  std::string limit;   ///< the limit it was compared with, as text
  std::string detail;  ///< free text
};

/// A file a result depends on, identified by its content.
struct ProvenanceEntry {
  std::string role;  ///< "log", "script", "channels"
  std::string path;
  std::string sha256;
};

/// What the report shows about one log.
struct ReportLog {
  std::string name;                        ///< heading, usually the file name
  const Dataset* dataset = nullptr;        ///< not owned; must outlive render_report_html
  std::vector<std::string> plot_channels;  ///< channels to embed and plot; empty = all
  double window_from = 0.0;                ///< the initial Measure window, seconds
  double window_to = 0.0;
  std::vector<MeasureRow> measure;  ///< the engine's Measure table for that window
  std::vector<ReportCheck> checks;
  std::string verdict;  ///< "PASS", "FAIL" or "" when no script ran
};

/// Everything one report file holds.
struct ReportContent {
  std::string title;
  std::vector<ReportLog> logs;
  std::vector<ProvenanceEntry> provenance;
};

/// Lower-case hex SHA-256 of `bytes`.
[[nodiscard]] MATHCHAN_API std::string sha256_hex(std::string_view bytes);
/// Lower-case hex SHA-256 of a file's content; throws FileError when it cannot be read.
[[nodiscard]] MATHCHAN_API std::string sha256_of_file(const std::string& path);

/// One self-contained HTML page (charting library, styles, script and data inlined; no network
/// access when opened): file metadata, GPS quality, plots per unit that zoom and pan with linked
/// cursors, the Measure table for the selected window (recomputed in the page), the checks with
/// PASS/FAIL, and provenance with the mathchan version. Throws UsageError when a log has no
/// dataset or names a channel the dataset lacks (with the nearest names).
[[nodiscard]] MATHCHAN_API std::string render_report_html(const ReportContent& content);

/// Writes render_report_html(content) atomically to `path`; never overwrites an input named in
/// the provenance. Throws OutputError.
MATHCHAN_API void write_report(const ReportContent& content, const std::string& path);

}  // namespace mathchan
