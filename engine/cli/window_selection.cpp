#include "window_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "measure_table.hpp"

namespace mathchan::cli {

namespace {

constexpr const char* kSteadyOperator = "steady_state";

// The longest run of samples where `mask` is 1, as [first time, last time].
std::optional<std::pair<double, double>> longest_run(const Channel& mask) {
  const auto& t = *mask.time_base();
  std::optional<std::pair<double, double>> best;
  std::size_t i = 0;
  while (i < mask.size()) {
    while (i < mask.size() && mask[i] != 1.0) ++i;
    std::size_t j = i;
    while (j < mask.size() && mask[j] == 1.0) ++j;
    if (j > i && (!best || t[j - 1] - t[i] > best->second - best->first)) {
      best = std::make_pair(t[i], t[j - 1]);
    }
    i = j;
  }
  return best;
}

std::string format_tolerance(const std::vector<double>& tolerance) {
  std::string text;
  for (double t : tolerance) text += (text.empty() ? "" : ",") + format_number(t);
  return "+-" + text;
}

}  // namespace

void add_window_options(CLI::App& app, WindowOptions& o) {
  app.add_option("--from", o.from, "Start of the window, seconds of the log")->type_name("T");
  app.add_option("--to", o.to, "End of the window, seconds of the log")->type_name("T");
  app.add_option("--where", o.where,
                 "Use only the samples where this condition holds, e.g. 'velocity > 20'")
      ->type_name("CONDITION");
  app.add_flag("--steady", o.steady,
               "Use the longest steady-state window of the --steady-on channels");
  app.add_option("--steady-on", o.steady_on, "Channels that must be steady (default: velocity)")
      ->delimiter(',')
      ->type_name("A,B,...");
  app.add_option("--tolerance", o.tolerance,
                 "Steady: half-width of the band each channel stays in, in its unit; one value "
                 "for all or one per channel")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--min-duration", o.min_duration, "Steady: shortest window, seconds")
      ->capture_default_str();
}

std::vector<ChannelPtr> selected_channels(LogSession& session,
                                          const std::vector<std::string>& names) {
  std::vector<ChannelPtr> channels;
  if (names.empty()) {
    for (const auto& c : session.dataset().channels()) channels.push_back(c);
    return channels;
  }
  for (const auto& name : names) channels.push_back(session.channel(name));
  return channels;
}

SelectedWindow select_window(const Registry& registry, LogSession& session,
                             const std::vector<ChannelPtr>& channels,
                             const WindowOptions& options) {
  if (options.steady && !options.where.empty()) {
    throw UsageError("choose one of --where and --steady");
  }
  SelectedWindow w;
  w.kind = "log";
  double first = std::numeric_limits<double>::infinity();
  double last = -std::numeric_limits<double>::infinity();
  for (const auto& c : channels) {
    if (c->size() == 0) continue;
    first = std::min(first, c->time_base()->front());
    last = std::max(last, c->time_base()->back());
  }
  if (!(first <= last)) throw UsageError(fmt::format("log '{}' has no samples", session.path()));
  w.from = first;
  w.to = last;
  if (options.from || options.to) {
    w.kind = "time";
    if (options.from) w.from = *options.from;
    if (options.to) w.to = *options.to;
    if (!(w.from < w.to)) {
      throw UsageError(
          fmt::format("--from {} is not before --to {}; give a window that starts "
                      "before it ends",
                      format_number(w.from), format_number(w.to)));
    }
  }
  if (!options.where.empty()) {
    w.kind = "where";
    w.detail = options.where;
    w.mask = session.condition(options.where);
  }
  if (options.steady) {
    std::vector<ChannelPtr> steady;
    if (options.steady_on.empty()) {
      steady.push_back(session.channel("velocity"));
    } else {
      for (const auto& name : options.steady_on) steady.push_back(session.channel(name));
    }
    if (steady.size() > 4) {
      throw UsageError("--steady-on takes at most four channels");
    }
    if (options.tolerance.size() != 1 && options.tolerance.size() != steady.size()) {
      throw UsageError(
          fmt::format("--tolerance has {} values for {} --steady-on channels; give "
                      "one for all or one per channel",
                      options.tolerance.size(), steady.size()));
    }
    std::map<std::string, ParamValue, std::less<>> params{{"duration", options.min_duration}};
    for (std::size_t i = 0; i < steady.size(); ++i) {
      const double tolerance =
          options.tolerance.size() == 1 ? options.tolerance[0] : options.tolerance[i];
      params[fmt::format("tolerance_{}", static_cast<char>('a' + i))] = tolerance;
    }
    steady.resize(4);
    const auto result = registry.call(kSteadyOperator, steady, params);
    if (result.channels.empty()) {
      throw OperatorError(fmt::format("operator '{}' returned no window mask", kSteadyOperator));
    }
    const auto run = longest_run(*result.channels.front());
    std::string names;
    for (const auto& c : steady)
      if (c) names += (names.empty() ? "" : ", ") + c->name();
    if (!run) {
      throw UsageError(fmt::format(
          "no steady window in '{}': {} never stayed within {} for {} s; raise --tolerance or "
          "lower --min-duration",
          session.path(), names, format_tolerance(options.tolerance),
          format_number(options.min_duration)));
    }
    w.kind = "steady";
    w.detail = names;
    w.from = std::max(w.from, run->first);
    w.to = std::min(w.to, run->second);
  }
  return w;
}

nlohmann::json window_json(const SelectedWindow& w) {
  nlohmann::json j{{"kind", w.kind}, {"from", w.from}, {"to", w.to}};
  if (!w.detail.empty()) j["detail"] = w.detail;
  return j;
}

std::string describe_window(const SelectedWindow& w) {
  std::string text = fmt::format("window {} s to {} s ({} s)", format_number(w.from),
                                 format_number(w.to), format_number(w.to - w.from));
  if (w.kind == "where") text += fmt::format(" where {}", w.detail);
  if (w.kind == "steady") text += fmt::format(", steady {}", w.detail);
  if (w.kind == "log") text += ", the whole log";
  return text;
}

}  // namespace mathchan::cli
