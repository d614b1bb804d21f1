#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/log_builder.hpp"

namespace mathchan::io {

/// "vbox", "racebox", "racechrono", "aim", "harrys" or "generic", from what the file says
/// about itself (first lines, comments, metadata block).
[[nodiscard]] std::string detect_producer(const FileMetadata& metadata, std::string_view format);

/// Sets the sign convention of every directional channel the profile knows, and its unit when
/// the file gave none (docs/log-formats.md lists the rules).
void apply_profile(std::string_view producer, std::vector<ColumnSpec>& specs);

/// The producers with a profile.
[[nodiscard]] const std::vector<std::string>& known_producers();

}  // namespace mathchan::io
