#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/number_parser.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::io {

/// One column of a table as a reader understood it, before the time policy.
struct ColumnSpec {
  ChannelInfo info;  ///< name not yet unique nor checked
  NumberShape shape;
  std::string role;  ///< "sats", "time", "lat", "long", "speed", "" (see standard_channels)
};

/// A group of columns sharing one time column (a .vbo has one; a RaceChrono CSV one per source).
struct ColumnGroup {
  std::vector<std::size_t> columns;  ///< indices into Table::specs / Table::values
  std::vector<std::size_t> rows;     ///< file rows where the group has samples (empty = all)
};

/// Everything a reader hands to the common builder.
struct Table {
  FileMetadata metadata;
  std::vector<ColumnSpec> specs;
  std::vector<std::vector<double>> values;    ///< one per spec, one value per file row
  std::vector<double> seconds;                ///< time of every file row, seconds
  std::optional<double> utc_of_seconds_zero;  ///< UTC seconds of day when seconds == 0
  std::vector<ColumnGroup> groups;            ///< empty = one group of every column
  std::function<std::size_t(std::size_t)> line_of;
  std::string file;
  std::string lat_convention;  ///< "vbo-minutes" (West positive) or "degrees"
};

/// Makes the names valid and unique (warning for each change of a duplicate), applies the
/// producer profile and the options' overrides, runs the time policy, and builds one Dataset
/// per segment with the derived standard channels.
[[nodiscard]] std::vector<Dataset> build_datasets(Table table, const ReadOptions& options);

}  // namespace mathchan::io
