#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "mathchan/channel.hpp"

// The one place where the vehicle operators turn what a logger wrote into ISO 8855 (x forward,
// y left, z up; yaw angle, yaw rate, course and sideslip positive anticlockwise seen from above;
// lateral quantities positive to the left).
namespace mathchan::vehicle {

/// The factor (+1 or −1) that turns a yaw-plane quantity written in `convention` into ISO 8855.
/// kIso8855 gives +1, and so does kNone: a channel without a stated convention is taken to be
/// ISO already. kCompass (degrees clockwise from North: the ISO course is ν = −ξ plus a
/// constant, and only differences of it are used), kClockwisePositive and kRightPositive give −1.
[[nodiscard]] double iso_sign(SignConvention convention) noexcept;

/// A channel's samples times a factor, read in place (no copy): sample i is values[i] * factor,
/// the same number the copying functions below store. Keeps a view: the channel must outlive it.
class ScaledSamples {
 public:
  /// `size` samples that are all 0 (an optional input that is absent).
  explicit ScaledSamples(std::size_t size) : size_(size) {}
  ScaledSamples(std::span<const double> values, double factor)
      : values_(values), size_(values.size()), factor_(factor) {}

  [[nodiscard]] double operator[](std::size_t i) const noexcept {
    return values_.empty() ? 0.0 : values_[i] * factor_;
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::vector<double> to_vector() const;

 private:
  std::span<const double> values_;
  std::size_t size_ = 0;
  double factor_ = 0.0;
};

/// The channel's samples in ISO 8855 signs, times `scale` (e.g. π/180 for degrees to radians).
/// NaN stays NaN.
[[nodiscard]] ScaledSamples iso_samples(const Channel& channel, double scale = 1.0);

/// The channel's samples times `scale`, for quantities without a direction (speed, distance).
[[nodiscard]] ScaledSamples scaled_samples(const Channel& channel, double scale = 1.0);

/// iso_samples() and scaled_samples() as new arrays, for code that changes them.
[[nodiscard]] std::vector<double> iso_values(const Channel& channel, double scale = 1.0);
[[nodiscard]] std::vector<double> scaled_values(const Channel& channel, double scale = 1.0);

/// The paragraph every vehicle operator adds to its reference text.
inline constexpr const char* kConventionNote =
    "Angles, rates and lateral quantities are converted once, on input, from the sign convention "
    "in the channel's metadata into ISO 8855 (anticlockwise / left positive): `compass` headings, "
    "`clockwise` yaw rates (VBOX `YawRate`, AiM `GPS Gyro`) and `right-positive` lateral values "
    "(RaceBox/AiM lateral acceleration) change sign; `iso8855` channels and channels without a "
    "convention (`none`) are used as they are.";

}  // namespace mathchan::vehicle
