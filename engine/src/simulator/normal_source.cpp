#include "simulator/normal_source.hpp"

#include <cmath>
#include <numbers>

namespace mathchan::sim {

namespace {

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

}  // namespace

NormalSource::NormalSource(std::uint64_t seed, std::string_view stream)
    : state_(seed * 0x9E3779B97F4A7C15ULL ^ fnv1a(stream)) {}

std::uint64_t NormalSource::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

double NormalSource::uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }

double NormalSource::normal(double sigma) {
  if (sigma == 0.0) return 0.0;
  if (has_spare_) {
    has_spare_ = false;
    return sigma * spare_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return sigma * radius * std::cos(angle);
}

}  // namespace mathchan::sim
