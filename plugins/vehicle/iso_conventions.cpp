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

std::vector<double> ScaledSamples::to_vector() const {
  std::vector<double> out(size_);
  for (std::size_t i = 0; i < size_; ++i) out[i] = (*this)[i];
  return out;
}

ScaledSamples iso_samples(const Channel& channel, double scale) {
  return {channel.values(), scale * iso_sign(channel.convention())};
}

ScaledSamples scaled_samples(const Channel& channel, double scale) {
  return {channel.values(), scale};
}

std::vector<double> iso_values(const Channel& channel, double scale) {
  return iso_samples(channel, scale).to_vector();
}

std::vector<double> scaled_values(const Channel& channel, double scale) {
  return scaled_samples(channel, scale).to_vector();
}

}  // namespace mathchan::vehicle
