#include "mathchan/units.hpp"

#include <cctype>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStandardGravity = 9.80665;

Unit make(std::array<int, 6> exponents, double scale, double offset = 0.0) {
  return Unit{Dimension{exponents}, scale, offset};
}

struct Named {
  std::string_view name;
  Unit unit;
};

// Names as loggers write them. Order matters only for readability.
const std::vector<Named>& table() {
  static const std::vector<Named> units = {
      // length
      {"m", make({1, 0, 0, 0, 0, 0}, 1.0)},
      {"metres", make({1, 0, 0, 0, 0, 0}, 1.0)},
      {"meters", make({1, 0, 0, 0, 0, 0}, 1.0)},
      {"km", make({1, 0, 0, 0, 0, 0}, 1000.0)},
      {"cm", make({1, 0, 0, 0, 0, 0}, 0.01)},
      {"mm", make({1, 0, 0, 0, 0, 0}, 0.001)},
      {"ft", make({1, 0, 0, 0, 0, 0}, 0.3048)},
      {"mi", make({1, 0, 0, 0, 0, 0}, 1609.344)},
      {"miles", make({1, 0, 0, 0, 0, 0}, 1609.344)},
      // mass
      {"kg", make({0, 1, 0, 0, 0, 0}, 1.0)},
      {"g_mass", make({0, 1, 0, 0, 0, 0}, 0.001)},
      // time
      {"s", make({0, 0, 1, 0, 0, 0}, 1.0)},
      {"sec", make({0, 0, 1, 0, 0, 0}, 1.0)},
      {"ms", make({0, 0, 1, 0, 0, 0}, 0.001)},
      {"min", make({0, 0, 1, 0, 0, 0}, 60.0)},
      {"h", make({0, 0, 1, 0, 0, 0}, 3600.0)},
      {"hz", make({0, 0, -1, 0, 0, 0}, 1.0)},
      // speed
      {"km/h", make({1, 0, -1, 0, 0, 0}, 1.0 / 3.6)},
      {"kmh", make({1, 0, -1, 0, 0, 0}, 1.0 / 3.6)},
      {"kph", make({1, 0, -1, 0, 0, 0}, 1.0 / 3.6)},
      {"mph", make({1, 0, -1, 0, 0, 0}, 0.44704)},
      {"knots", make({1, 0, -1, 0, 0, 0}, 1852.0 / 3600.0)},
      {"knot", make({1, 0, -1, 0, 0, 0}, 1852.0 / 3600.0)},
      {"kn", make({1, 0, -1, 0, 0, 0}, 1852.0 / 3600.0)},
      {"kts", make({1, 0, -1, 0, 0, 0}, 1852.0 / 3600.0)},
      {"mps", make({1, 0, -1, 0, 0, 0}, 1.0)},
      // acceleration
      {"g", make({1, 0, -2, 0, 0, 0}, kStandardGravity)},
      // angle
      {"rad", make({0, 0, 0, 1, 0, 0}, 1.0)},
      {"deg", make({0, 0, 0, 1, 0, 0}, kDeg)},
      {"degrees", make({0, 0, 0, 1, 0, 0}, kDeg)},
      {"degree", make({0, 0, 0, 1, 0, 0}, kDeg)},
      {"\u00b0", make({0, 0, 0, 1, 0, 0}, kDeg)},
      {"\xb0", make({0, 0, 0, 1, 0, 0}, kDeg)},
      {"arcmin", make({0, 0, 0, 1, 0, 0}, kDeg / 60.0)},
      {"rev", make({0, 0, 0, 1, 0, 0}, 2.0 * std::numbers::pi)},
      {"rpm", make({0, 0, -1, 1, 0, 0}, 2.0 * std::numbers::pi / 60.0)},
      {"dps", make({0, 0, -1, 1, 0, 0}, kDeg)},
      // force, torque, pressure, power
      {"n", make({1, 1, -2, 0, 0, 0}, 1.0)},
      {"kn_force", make({1, 1, -2, 0, 0, 0}, 1000.0)},
      {"dan", make({1, 1, -2, 0, 0, 0}, 10.0)},
      {"nm", make({2, 1, -2, 0, 0, 0}, 1.0)},
      {"pa", make({-1, 1, -2, 0, 0, 0}, 1.0)},
      {"kpa", make({-1, 1, -2, 0, 0, 0}, 1000.0)},
      {"mbar", make({-1, 1, -2, 0, 0, 0}, 100.0)},
      {"bar", make({-1, 1, -2, 0, 0, 0}, 1.0e5)},
      {"psi", make({-1, 1, -2, 0, 0, 0}, 6894.757293168)},
      {"w", make({2, 1, -3, 0, 0, 0}, 1.0)},
      {"kw", make({2, 1, -3, 0, 0, 0}, 1000.0)},
      // electrical
      {"a", make({0, 0, 0, 0, 1, 0}, 1.0)},
      {"mA", make({0, 0, 0, 0, 1, 0}, 0.001)},
      {"v", make({2, 1, -3, 0, -1, 0}, 1.0)},
      {"volts", make({2, 1, -3, 0, -1, 0}, 1.0)},
      {"volt", make({2, 1, -3, 0, -1, 0}, 1.0)},
      {"mV", make({2, 1, -3, 0, -1, 0}, 0.001)},
      // temperature
      {"k", make({0, 0, 0, 0, 0, 1}, 1.0)},
      {"\u00b0c", make({0, 0, 0, 0, 0, 1}, 1.0, 273.15)},
      {"\xb0"
       "c",
       make({0, 0, 0, 0, 0, 1}, 1.0, 273.15)},
      {"degc", make({0, 0, 0, 0, 0, 1}, 1.0, 273.15)},
      {"deg c", make({0, 0, 0, 0, 0, 1}, 1.0, 273.15)},
      {"c", make({0, 0, 0, 0, 0, 1}, 1.0, 273.15)},
      {"\u00b0f", make({0, 0, 0, 0, 0, 1}, 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0)},
      // dimensionless
      {"%", make({0, 0, 0, 0, 0, 0}, 0.01)},
      {"-", make({0, 0, 0, 0, 0, 0}, 1.0)},
      {"1", make({0, 0, 0, 0, 0, 0}, 1.0)},
      {"ratio", make({0, 0, 0, 0, 0, 0}, 1.0)},
      {"count", make({0, 0, 0, 0, 0, 0}, 1.0)},
      {"(null)", make({0, 0, 0, 0, 0, 0}, 1.0)},
  };
  return units;
}

// Names whose case carries meaning: never matched case-insensitively.
bool case_sensitive(std::string_view name) {
  return name == "g" || name == "ms" || name == "mS" || name == "Ms" || name == "mA" ||
         name == "MA" || name == "mV" || name == "MV" || name == "mbar";
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<Unit> lookup(std::string_view name) {
  for (const auto& entry : table()) {
    if (entry.name == name) return entry.unit;
  }
  if (case_sensitive(name)) return std::nullopt;
  const std::string folded = lower(name);
  for (const auto& entry : table()) {
    if (entry.name == folded) return entry.unit;
  }
  return std::nullopt;
}

Unit power(const Unit& unit, int n) {
  Unit out;
  out.scale = std::pow(unit.scale, n);
  for (std::size_t i = 0; i < 6; ++i) out.dimension.exponents[i] = unit.dimension.exponents[i] * n;
  return out;
}

Unit multiply(const Unit& a, const Unit& b) {
  Unit out;
  out.scale = a.scale * b.scale;
  for (std::size_t i = 0; i < 6; ++i) {
    out.dimension.exponents[i] = a.dimension.exponents[i] + b.dimension.exponents[i];
  }
  return out;
}

std::string normalise(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    // UTF-8 superscripts and the middle dot / multiplication signs
    if (text.substr(i, 2) == "\u00b2") {
      out += "^2";
      ++i;
    } else if (text.substr(i, 2) == "\u00b3") {
      out += "^3";
      ++i;
    } else if (text.substr(i, 2) == "\u00b7" || text.substr(i, 2) == "\u00d7") {
      out += '*';
      ++i;
    } else if (static_cast<unsigned char>(text[i]) == 0xb2) {  // Windows-1252 ²
      out += "^2";
    } else {
      out += text[i];
    }
  }
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  std::size_t start = 0;
  while (start < out.size() && std::isspace(static_cast<unsigned char>(out[start]))) ++start;
  return out.substr(start);
}

// factor := name ['^' integer]
std::optional<Unit> parse_factor(std::string_view factor) {
  int exponent = 1;
  if (const auto caret = factor.find('^'); caret != std::string_view::npos) {
    const std::string digits(factor.substr(caret + 1));
    if (digits.empty()) return std::nullopt;
    std::size_t used = 0;
    try {
      exponent = std::stoi(digits, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != digits.size()) return std::nullopt;
    factor = factor.substr(0, caret);
  } else if (factor.size() > 1 && (factor.back() == '2' || factor.back() == '3') &&
             std::isalpha(static_cast<unsigned char>(factor[factor.size() - 2]))) {
    // "m/s2" as some loggers write it
    exponent = factor.back() - '0';
    factor = factor.substr(0, factor.size() - 1);
  }
  if (factor == "1") return power(Unit{}, exponent);
  auto unit = lookup(factor);
  if (!unit || unit->offset != 0.0) return exponent == 1 ? unit : std::nullopt;
  return power(*unit, exponent);
}

}  // namespace

std::optional<Unit> parse_unit(std::string_view raw) {
  const std::string text = normalise(raw);
  if (text.empty()) return Unit{};
  if (auto whole = lookup(text)) return whole;
  // product/quotient of factors separated by '*', ' ', or '/'
  Unit result;
  bool divide = false;
  std::size_t i = 0;
  bool any = false;
  while (i <= text.size()) {
    std::size_t j = i;
    while (j < text.size() && text[j] != '*' && text[j] != '/' && text[j] != ' ') ++j;
    const std::string_view factor(text.data() + i, j - i);
    if (!factor.empty()) {
      const auto unit = parse_factor(factor);
      if (!unit || unit->offset != 0.0) return std::nullopt;
      result = multiply(result, divide ? power(*unit, -1) : *unit);
      any = true;
    } else if (j < text.size() && text[j] != ' ') {
      if (!any && text[j] == '/') {
        // "/s" means 1/s
      } else if (i != j || text[j] == '*') {
        return std::nullopt;
      }
    }
    if (j >= text.size()) break;
    if (text[j] == '/') divide = true;
    i = j + 1;
  }
  if (!any) return std::nullopt;
  return result;
}

UnitConversion unit_conversion(std::string_view from, std::string_view to) {
  const auto a = parse_unit(from);
  const auto b = parse_unit(to);
  if (!a || !b) {
    throw OperatorError(
        fmt::format("unknown unit '{}'; write it as a known unit such as m, s, "
                    "km/h, m/s, deg, rad, deg/s, g, m/s^2",
                    !a ? from : to));
  }
  if (!(a->dimension == b->dimension)) {
    throw OperatorError(fmt::format("cannot convert '{}' ({}) to '{}' ({})", from,
                                    describe(a->dimension), to, describe(b->dimension)));
  }
  // si = v*sa + oa ; out = (si - ob)/sb
  return UnitConversion{a->scale / b->scale, (a->offset - b->offset) / b->scale};
}

bool units_compatible(std::string_view a, std::string_view b) {
  const auto ua = parse_unit(a);
  const auto ub = parse_unit(b);
  return ua && ub && ua->dimension == ub->dimension;
}

std::string describe(const Dimension& dimension) {
  static constexpr std::array<std::string_view, 6> kNames{"length", "mass",    "time",
                                                          "angle",  "current", "temperature"};
  std::string up;
  std::string down;
  for (std::size_t i = 0; i < 6; ++i) {
    const int e = dimension.exponents[i];
    if (e == 0) continue;
    std::string& side = e > 0 ? up : down;
    if (!side.empty()) side += "·";
    side += kNames[i];
    if (std::abs(e) > 1) side += fmt::format("^{}", std::abs(e));
  }
  if (up.empty() && down.empty()) return "dimensionless";
  if (down.empty()) return up;
  return fmt::format("{}/{}", up.empty() ? "1" : up, down);
}

}  // namespace mathchan
