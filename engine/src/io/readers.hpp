#pragma once

#include <string>

#include "io/log_builder.hpp"
#include "io/mapped_file.hpp"

namespace mathchan::io {

/// A .vbo (or the VBOX Tools CSV with the same sections when `quoted_csv`) as a Table.
[[nodiscard]] Table read_vbo_table(const MappedFile& file, const std::string& path,
                                   const ReadOptions& options, bool quoted_csv);

/// A CSV (AiM RaceStudio 3, RaceChrono v3, or generic) as a Table.
[[nodiscard]] Table read_csv_table(const MappedFile& file, const std::string& path,
                                   const ReadOptions& options);

/// Writers behind write_log.
void write_vbo(const Dataset& dataset, std::ostream& out, const WriteOptions& options);
void write_csv(const Dataset& dataset, std::ostream& out, const WriteOptions& options);

/// The unit as mathchan spells it for a unit text a log wrote ("" for "(null)"), and whether
/// mathchan knows it.
[[nodiscard]] std::string normalise_unit(std::string_view text, bool& known);

/// Throws FileError when the first bytes hold NUL or other control bytes (not a text log).
void require_text(std::string_view text, const std::string& path);

}  // namespace mathchan::io

namespace mathchan::io {

/// True for the channels VBOX writes no [channel units] line for, by their [header] name.
[[nodiscard]] bool is_standard_vbo_channel(std::string_view long_name);

}  // namespace mathchan::io
