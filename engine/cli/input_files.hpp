#pragma once

#include <string>
#include <vector>

namespace mathchan::cli {

/// The log files named on a command line, in order and each once: a file is itself; a folder
/// stands for the *.vbo and *.csv files directly in it (sorted by name); a pattern with * ? or
/// [ is expanded (sorted). Throws UsageError naming the argument when a file does not exist, a
/// folder holds no log or a pattern matches nothing.
[[nodiscard]] std::vector<std::string> expand_inputs(const std::vector<std::string>& arguments);

/// True when the name ends in .vbo or .csv (any case).
[[nodiscard]] bool is_log_file_name(const std::string& name);

/// True when `argument` stands for several logs: a folder, or a pattern (with * ? or [) that
/// is not itself the name of a file.
[[nodiscard]] bool names_several(const std::string& argument);

}  // namespace mathchan::cli
