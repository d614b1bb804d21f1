#pragma once

#include "mathchan/channel.hpp"
#include "mathchan/export.hpp"
#include "mathchan/report.hpp"

namespace mathchan {

/// The VBOX Measure row of `channel` over from <= t <= to: first and last finite value, their
/// difference, maximum, minimum, average, sample standard deviation (0 for one sample), count of
/// finite samples and the seconds from the first to the last of them. NaN samples are skipped;
/// with no finite sample the numbers are NaN and count is 0.
[[nodiscard]] MATHCHAN_API MeasureRow measure_channel(const Channel& channel, double from,
                                                      double to);

}  // namespace mathchan
