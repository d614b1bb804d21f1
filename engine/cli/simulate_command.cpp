#include <charconv>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"

namespace mathchan::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::vector<std::string> sets;
  std::string output;
  std::string truth;
  bool json = false;
  bool list = false;
};

nlohmann::json to_json(const ParamValue& value) {
  if (const auto* number = std::get_if<double>(&value)) return *number;
  return std::get<std::string>(value);
}

/// "key=value": the value is a number when all of it parses as one, a text otherwise.
std::map<std::string, ParamValue, std::less<>> parse_sets(const std::vector<std::string>& sets) {
  std::map<std::string, ParamValue, std::less<>> params;
  for (const auto& set : sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(fmt::format(
          "--set '{}' is not of the form name=value; e.g. --set radius=30 --set direction=right",
          set));
    }
    const std::string name = set.substr(0, eq);
    const std::string text = set.substr(eq + 1);
    if (params.contains(name)) {
      throw UsageError(fmt::format("--set gives parameter '{}' twice; give it once", name));
    }
    double number = 0.0;
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (!text.empty() && *first == '+') ++first;
    const auto [end, error] = std::from_chars(first, last, number);
    if (!text.empty() && error == std::errc() && end == last) {
      params[name] = number;
    } else {
      params[name] = text;
    }
  }
  return params;
}

void print_list(const std::vector<ScenarioInfo>& scenarios, std::ostream& out) {
  for (const auto& s : scenarios) {
    out << s.name << "  " << s.summary << '\n';
    std::size_t width = 0;
    for (const auto& p : s.params) width = std::max(width, p.name.size());
    for (const auto& p : s.params) {
      std::string value = to_string(p.default_value);
      if (!p.unit.empty()) value += " " + p.unit;
      out << fmt::format("    {:<{}}  {:<14}  {}\n", p.name, width, value, p.description);
    }
    out << '\n';
  }
}

nlohmann::json list_json(const std::vector<ScenarioInfo>& scenarios) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : scenarios) {
    nlohmann::json params = nlohmann::json::array();
    for (const auto& p : s.params) {
      params.push_back({{"name", p.name},
                        {"unit", p.unit},
                        {"default", to_json(p.default_value)},
                        {"description", p.description}});
    }
    list.push_back({{"name", s.name}, {"summary", s.summary}, {"parameters", params}});
  }
  return list;
}

int run_simulate(const SimulateOptions& o, Context& context) {
  std::vector<ScenarioInfo> scenarios = simulator_scenarios();
  if (o.list) {
    if (!o.scenario.empty()) {
      std::vector<ScenarioInfo> one;
      for (auto& s : scenarios) {
        if (s.name == o.scenario) one.push_back(s);
      }
      if (one.empty()) {
        std::vector<std::string> names;
        for (const auto& s : scenarios) names.push_back(s.name);
        throw UsageError(
            fmt::format("unknown scenario '{}'{}; 'mathchan simulate --list' shows "
                        "them",
                        o.scenario, did_you_mean(nearest_names(o.scenario, names))));
      }
      scenarios = std::move(one);
    }
    if (o.json) {
      context.out << list_json(scenarios).dump(2) << '\n';
    } else {
      print_list(scenarios, context.out);
    }
    return static_cast<int>(ExitCode::kOk);
  }
  if (o.scenario.empty()) {
    throw UsageError(
        "simulate needs a scenario, e.g. 'mathchan simulate steady_circle -o run.vbo'; "
        "'mathchan simulate --list' shows them");
  }
  if (o.output.empty()) {
    throw UsageError(fmt::format(
        "simulate needs an output log: add -o LOG.vbo (e.g. 'mathchan simulate {} -o run.vbo')",
        o.scenario));
  }
  if (!o.truth.empty() && o.truth == o.output) {
    throw UsageError(fmt::format(
        "the log and the truth would both be written to '{}'; give --truth another file",
        o.output));
  }
  const Stopwatch watch;
  const SimulationResult result = simulate(o.scenario, parse_sets(o.sets));
  note(context, fmt::format("simulated '{}' in {:.3f} s: {}", o.scenario, watch.seconds(),
                            describe_log(result.log)));
  const auto& first = result.log.channels().front();
  const std::size_t samples = first->size();
  const double rate = first->time_base()->median_rate_hz();
  write_output(
      context, o.output,
      fmt::format("log, {}, {} at {:g} Hz over {:g} s", count_text(result.log.size(), "channel"),
                  count_text(samples, "sample"), rate, first->time_base()->duration()),
      [&] { write_log(result.log, o.output); });
  if (!o.truth.empty()) {
    write_output(context, o.truth, "truth, " + count_text(result.truth.size(), "channel"),
                 [&] { write_log(result.truth, o.truth); });
  }
  if (o.json) {
    nlohmann::json summary = nlohmann::json::object();
    for (const auto& [name, value] : result.summary) {
      summary[name] = {{"value", value.value}, {"unit", value.unit}};
    }
    nlohmann::json channels = nlohmann::json::array();
    for (const auto& c : result.log.channels()) channels.push_back(c->name());
    nlohmann::json out{{"scenario", o.scenario},
                       {"log", o.output},
                       {"samples", samples},
                       {"rate_hz", rate},
                       {"duration_s", first->time_base()->duration()},
                       {"channels", channels},
                       {"summary", summary}};
    out["truth"] = o.truth.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.truth);
    context.out << out.dump(2) << '\n';
    return static_cast<int>(ExitCode::kOk);
  }
  std::size_t width = 0;
  for (const auto& [name, value] : result.summary) width = std::max(width, name.size());
  for (const auto& [name, value] : result.summary) {
    context.out << fmt::format("{:<{}}  {:.6g}{}{}\n", name, width, value.value,
                               value.unit.empty() ? "" : " ", value.unit);
  }
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

Command simulate_command() {
  return {
      "simulate", "Simulate a test run: a VBOX log with noise plus its exact ground truth",
      [](CLI::App& app, Context& context) -> Action {
        auto o = std::make_shared<SimulateOptions>();
        app.add_option("scenario", o->scenario, "Scenario to run ('--list' shows them)")
            ->type_name("SCENARIO");
        app.add_option("--set", o->sets, "Set a scenario parameter (repeatable)")
            ->type_name("NAME=VALUE");
        app.add_option("-o,--output", o->output, "Log to write (.vbo or .csv)")->type_name("LOG");
        app.add_option("--truth", o->truth, "Also write the exact kinematics (.csv)")
            ->type_name("TRUTH");
        app.add_flag("--list", o->list,
                     "List the scenarios and their parameters (or one scenario's)");
        app.add_flag("--json", o->json, "Print the result or the list as JSON");
        return [o, &context]() { return run_simulate(*o, context); };
      }};
}

}  // namespace mathchan::cli
