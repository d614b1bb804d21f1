#pragma once

#include <cstdint>
#include <string_view>

namespace mathchan::sim {

/// Gaussian pseudo-random numbers that are the same on every platform for the same seed and
/// stream name (splitmix64 and Box-Muller; std::normal_distribution differs between libraries).
class NormalSource {
 public:
  /// `stream` separates the sensors, so switching one sensor off leaves the others' noise alone.
  NormalSource(std::uint64_t seed, std::string_view stream);

  /// Standard normal sample times `sigma` (0 when sigma is 0, without consuming a number).
  [[nodiscard]] double normal(double sigma);
  /// Uniform in [0, 1).
  [[nodiscard]] double uniform();

 private:
  std::uint64_t next();
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace mathchan::sim
