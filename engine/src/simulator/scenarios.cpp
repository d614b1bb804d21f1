#include <string>
#include <vector>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "mathchan/simulator.hpp"
#include "simulator/scenario_support.hpp"

namespace mathchan {

namespace {

std::vector<sim::ScenarioEntry> scenario_table() {
  // --list order: circles, the two seed documents, UN R79, ISO 4138, ISO 7401.
  std::vector<sim::ScenarioEntry> table = sim::car_scenarios();
  table.insert(table.begin() + 3, sim::trailer_scenario());
  return table;
}

std::vector<std::string> scenario_names(const std::vector<sim::ScenarioEntry>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.push_back(entry.info.name);
  return names;
}

}  // namespace

std::vector<ScenarioInfo> simulator_scenarios() {
  std::vector<ScenarioInfo> out;
  for (auto& entry : scenario_table()) out.push_back(std::move(entry.info));
  return out;
}

SimulationResult simulate(std::string_view scenario,
                          const std::map<std::string, ParamValue, std::less<>>& params) {
  const std::vector<sim::ScenarioEntry> table = scenario_table();
  for (const auto& entry : table) {
    if (entry.info.name == scenario) {
      const sim::ScenarioParams p(entry.info.name, entry.info.params, params);
      return entry.run(p);
    }
  }
  throw UsageError(fmt::format("unknown scenario '{}'{}; 'mathchan simulate --list' shows them",
                               scenario,
                               did_you_mean(nearest_names(scenario, scenario_names(table)))));
}

}  // namespace mathchan
