#include "io/producer_profile.hpp"

#include <regex>

#include <fmt/format.h>

#include "io/text.hpp"
#include "mathchan/error.hpp"

namespace mathchan::io {

namespace {

struct Rule {
  std::string_view producer;
  std::string_view pattern;  // whole-name, case-insensitive, on the file's own names
  std::string_view unit;
  SignConvention convention;
};

constexpr SignConvention kNone = SignConvention::kNone;
constexpr SignConvention kIso = SignConvention::kIso8855;
constexpr SignConvention kCompass = SignConvention::kCompass;
constexpr SignConvention kClockwise = SignConvention::kClockwisePositive;
constexpr SignConvention kRight = SignConvention::kRightPositive;

// Measured on real files (DOMAIN.md section 3); the first matching rule wins.
constexpr Rule kRules[] = {
    {"vbox", "heading|true_head|_heading|true heading", "deg", kCompass},
    {"vbox", "yawrate|yaw_rate|yaw rate( deg/s)?", "deg/s", kClockwise},
    {"vbox", "(yawrate|yaw_rate|yaw rate)[0-9]+|alat[0-9]+|latacc[0-9]+|ay[0-9]+", "", kIso},
    {"vbox", "y_accel|latacc|lat accel( g)?|lat acc calc( g)?|_latacc", "g", kIso},
    {"vbox", "slip_angle|slip angle", "deg", kIso},
    {"vbox", "v_q|vel_q|velocity_q", "km/h", kIso},
    {"vbox", "x_accel|z_accel|longacc|long accel( g)?|long acc calc( g)?", "g", kNone},
    {"vbox", "pitchrate|rollrate|pitch_rate|roll_rate", "deg/s", kNone},
    {"racebox", "heading", "deg", kCompass},
    {"racebox", "latacc", "g", kRight},
    {"racebox", "longacc|vertacc", "g", kNone},
    {"racebox", "[xyz][-_]rotation[-_]gyroscope", "deg/s", kNone},
    {"racechrono", "heading|bearing", "deg", kCompass},
    {"racechrono", "latacc|latacc[-_]calc|lat accel g|lateral_acc", "g", kIso},
    {"racechrono", "longacc|longacc[-_]calc|long accel g|longitudinal_acc|combined_acc([-_]calc)?",
     "g", kNone},
    {"racechrono", "[xyz]_rate_of_rotation[-_]gyro", "deg/s", kNone},
    {"aim", "gps heading", "deg", kCompass},
    {"aim", "gps latacc", "g", kRight},
    {"aim", "gps lonacc|gps g sum", "g", kNone},
    {"aim", "gps gyro", "deg/s", kClockwise},
    {"harrys", "heading|course|bearing", "deg", kCompass},
    {"harrys", "latacc|lat acc|lateral acceleration|lat_acc", "g", kRight},
    {"harrys", "longacc|lon acc|long acc|lon_acc", "g", kNone},
};

const std::vector<std::pair<const Rule*, std::regex>>& compiled() {
  static const auto rules = [] {
    std::vector<std::pair<const Rule*, std::regex>> out;
    for (const auto& rule : kRules) {
      out.emplace_back(
          &rule, std::regex(std::string(rule.pattern), std::regex::icase | std::regex::ECMAScript));
    }
    return out;
  }();
  return rules;
}

}  // namespace

const std::vector<std::string>& known_producers() {
  static const std::vector<std::string> names{"vbox", "racebox", "racechrono",
                                              "aim",  "harrys",  "generic"};
  return names;
}

std::string detect_producer(const FileMetadata& metadata, std::string_view format) {
  std::string all;
  for (const auto& line : metadata.header_lines) all += line + "\n";
  for (const auto& line : metadata.comments) all += line + "\n";
  for (const auto& [key, value] : metadata.attributes) all += key + " " + value + "\n";
  if (icontains(all, "racebox")) return "racebox";
  if (icontains(all, "racechrono")) return "racechrono";
  if (icontains(all, "harry")) return "harrys";
  if (icontains(all, "aim csv") || icontains(all, "racestudio")) return "aim";
  if (format.starts_with("vbo") || icontains(all, "racelogic") || icontains(all, "vbox"))
    return "vbox";
  return "generic";
}

void apply_profile(std::string_view producer, std::vector<ColumnSpec>& specs) {
  for (auto& spec : specs) {
    const std::string own(trim(spec.info.original_name));
    const auto long_name = spec.info.attributes.find("long_name");
    for (const auto& [rule, regex] : compiled()) {
      if (rule->producer != producer) continue;
      const bool match = std::regex_match(own, regex) || std::regex_match(spec.info.name, regex) ||
                         (long_name != spec.info.attributes.end() &&
                          std::regex_match(std::string(trim(long_name->second)), regex));
      if (!match) continue;
      spec.info.convention = rule->convention;
      if (spec.info.unit.empty() && !rule->unit.empty()) spec.info.unit = rule->unit;
      spec.info.attributes["profile"] = fmt::format("{}: {}", producer, rule->pattern);
      break;
    }
  }
}

}  // namespace mathchan::io
