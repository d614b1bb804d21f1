#include "read_options.hpp"

#include <fmt/format.h>

#include "mathchan/channel.hpp"
#include "mathchan/error.hpp"

namespace mathchan::cli {

namespace {

std::pair<std::string, std::string> assignment(const std::string& text, const char* option,
                                               const char* example) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw UsageError(fmt::format("{} '{}' is not CHANNEL=VALUE; write e.g. {} {}", option, text,
                                 option, example));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

void add_read_options(CLI::App& app, ReadSettings& settings) {
  app.add_option("--producer", settings.producer,
                 "Read logs with this producer profile: vbox, racebox, racechrono, aim, harrys, "
                 "generic (default: detected from the file)")
      ->type_name("NAME");
  app.add_option("--convention", settings.conventions,
                 "Sign convention of a channel, overriding the producer profile: none, iso8855, "
                 "compass, clockwise, right-positive (repeatable)")
      ->type_name("CHANNEL=CONVENTION");
  app.add_option("--unit", settings.units,
                 "Unit of a channel, overriding the file and the profile (repeatable)")
      ->type_name("CHANNEL=UNIT");
  app.add_option("--time-column", settings.time_column,
                 "CSV: the column that holds the time (default: detected)")
      ->type_name("NAME");
}

ReadOptions read_options_from(const ReadSettings& settings) {
  ReadOptions options;
  options.producer = settings.producer;
  options.time_column = settings.time_column;
  for (const auto& text : settings.conventions) {
    auto [channel, value] = assignment(text, "--convention", "Steering_Angle=iso8855");
    try {
      options.conventions[channel] = sign_convention_from_string(value);
    } catch (const UsageError& e) {
      throw UsageError(fmt::format("--convention '{}': {}", text, e.what()));
    }
  }
  for (const auto& text : settings.units) {
    auto [channel, value] = assignment(text, "--unit", "Temp=degC");
    options.units[channel] = value;
  }
  return options;
}

}  // namespace mathchan::cli
