#pragma once

#include <string>

#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"

namespace mathchan {

/// How a reader treats defects of the time column.
struct ReadOptions {
  std::string producer;  ///< force a producer profile ("vbox", "racebox", ...); "" = detect
};

/// How a writer formats its output.
struct WriteOptions {};

/// Reads a log; the format comes from the content and extension (.vbo, .csv).
/// Throws FileError with file:line:column on malformed input.
[[nodiscard]] MATHCHAN_API Dataset read_log(const std::string& path,
                                            const ReadOptions& options = {});

/// Writes a log atomically; the format comes from the extension (.vbo, .csv).
/// Throws OutputError; never overwrites `dataset.metadata().source_path`.
MATHCHAN_API void write_log(const Dataset& dataset, const std::string& path,
                            const WriteOptions& options = {});

}  // namespace mathchan
