#include "vehicle/iso_conventions.hpp"

namespace mathchan::vehicle {

double iso_sign(SignConvention convention) noexcept {
  switch (convention) {
    case SignConvention::kCompass:
    case SignConvention::kClockwisePositive:
    case SignConvention::kRightPositive:
      return -1.0;
    case SignConvention::kIso8855:
    case SignConvention::kNone:
      break;
  }
  return 1.0;
}

std::vector<double> iso_values(const Channel& channel, double scale) {
  return scaled_values(channel, scale * iso_sign(channel.convention()));
}

std::vector<double> scaled_values(const Channel& channel, double scale) {
  std::vector<double> out(channel.values().begin(), channel.values().end());
  for (double& v : out) v *= scale;
  return out;
}

}  // namespace mathchan::vehicle
