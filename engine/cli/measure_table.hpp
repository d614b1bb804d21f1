#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mathchan/channel.hpp"
#include "mathchan/registry.hpp"
#include "mathchan/report.hpp"

namespace mathchan::cli {

/// The Measure row of each channel over [from, to] seconds, and only where `mask` is true when
/// it is not null, computed by the registry's window statistics operator (the one
/// implementation, shared with Lua and channel files).
[[nodiscard]] std::vector<MeasureRow> measure_channels(const Registry& registry,
                                                       const std::vector<ChannelPtr>& channels,
                                                       double from, double to,
                                                       const ChannelPtr& mask = nullptr);

/// True when the registry has the window statistics operator measure_channels calls.
[[nodiscard]] bool has_window_statistics(const Registry& registry);

/// The aligned table: one row per channel, columns start..duration, numbers right-aligned.
[[nodiscard]] std::string measure_text(const std::vector<MeasureRow>& rows);
/// CSV with a header row; `file` fills a leading column when not empty.
[[nodiscard]] std::string measure_csv(const std::vector<MeasureRow>& rows, const std::string& file,
                                      bool header);
[[nodiscard]] nlohmann::json measure_json(const std::vector<MeasureRow>& rows);

/// A number as the tables print it: up to 7 significant digits, "-" for NaN.
[[nodiscard]] std::string format_number(double value);

}  // namespace mathchan::cli
