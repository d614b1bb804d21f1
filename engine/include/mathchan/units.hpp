#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "mathchan/export.hpp"

namespace mathchan {

/// Exponents of the base dimensions: length, mass, time, angle, current, temperature, amount of
/// "ratio" is dimensionless. Angle is kept as its own dimension so that deg/s converts to rad/s
/// but never silently to Hz.
struct Dimension {
  std::array<int, 6> exponents{};  ///< m, kg, s, rad, A, K
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

/// A unit parsed from the text a log or channel file wrote: value_si = value * scale + offset.
struct Unit {
  Dimension dimension;
  double scale = 1.0;
  double offset = 0.0;  ///< only temperatures in °C / °F have one
};

/// Parses a unit text: a known name ("km/h", "kmh", "deg/s", "°/s", "g", "m/s²", "Nm", "%", ...)
/// or products/quotients/powers of known names ("m/s^2", "N*m", "1/m", "kg m^2").
/// Windows-1252 and UTF-8 spellings of ° and ² are both understood; matching ignores case only
/// where that is unambiguous ("KM/H" yes, "mS" no). Returns nullopt for an unknown unit.
/// An empty text is the dimensionless unit.
[[nodiscard]] MATHCHAN_API std::optional<Unit> parse_unit(std::string_view text);

/// value_in_to = value_in_from * scale + offset.
struct UnitConversion {
  double scale = 1.0;
  double offset = 0.0;
  [[nodiscard]] double apply(double value) const noexcept { return value * scale + offset; }
  [[nodiscard]] bool is_identity() const noexcept { return scale == 1.0 && offset == 0.0; }
};

/// The conversion from unit text `from` to unit text `to`. Throws OperatorError naming both
/// units when either is unknown or their dimensions differ.
[[nodiscard]] MATHCHAN_API UnitConversion unit_conversion(std::string_view from,
                                                          std::string_view to);

/// True when both texts parse and have the same dimension.
[[nodiscard]] MATHCHAN_API bool units_compatible(std::string_view a, std::string_view b);

/// "m·s^-2"-style description of a dimension, for messages ("length/time").
[[nodiscard]] MATHCHAN_API std::string describe(const Dimension& dimension);

}  // namespace mathchan
