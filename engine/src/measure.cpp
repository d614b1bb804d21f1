#include "mathchan/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mathchan {

MeasureRow measure_channel(const Channel& channel, double from, double to) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  MeasureRow row;
  row.channel = channel.name();
  row.unit = channel.unit();
  row.start = row.end = row.difference = row.maximum = row.minimum = kNaN;
  row.average = row.sigma = kNaN;
  const TimeBase& time = *channel.time_base();
  double sum = 0.0;
  double first_time = 0.0;
  double last_time = 0.0;
  const std::size_t begin = time.lower_index(from);
  for (std::size_t i = begin; i < channel.size() && time[i] <= to; ++i) {
    const double v = channel[i];
    if (std::isnan(v)) continue;
    if (row.count == 0) {
      row.start = row.maximum = row.minimum = v;
      first_time = time[i];
    }
    row.end = v;
    last_time = time[i];
    row.maximum = std::max(row.maximum, v);
    row.minimum = std::min(row.minimum, v);
    sum += v;
    ++row.count;
  }
  if (row.count == 0) return row;
  row.difference = row.end - row.start;
  row.average = sum / static_cast<double>(row.count);
  double squares = 0.0;
  for (std::size_t i = begin; i < channel.size() && time[i] <= to; ++i) {
    if (!std::isnan(channel[i])) squares += (channel[i] - row.average) * (channel[i] - row.average);
  }
  row.sigma = row.count > 1 ? std::sqrt(squares / static_cast<double>(row.count - 1)) : 0.0;
  row.duration = last_time - first_time;
  return row;
}

}  // namespace mathchan
