#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"
#include "mathchan/registry.hpp"

namespace mathchan {

/// A simulator scenario and the parameters it takes (with units and defaults).
struct ScenarioInfo {
  std::string name;
  std::string summary;  ///< one line starting with a verb
  std::vector<ParamSpec> params;
};

/// What one simulation run produces.
struct SimulationResult {
  Dataset log;    ///< what the logger recorded: VBOX channel names, units and sign conventions,
                  ///< exactly as read_log would return them after write_log
  Dataset truth;  ///< exact kinematics at the log's sample times (see docs/simulator.md)
  std::map<std::string, ScalarValue> summary;  ///< e.g. R5, R25 for the UN R79 scenario
};

/// Every scenario the simulator knows, in the order `mathchan simulate --list` shows them.
[[nodiscard]] MATHCHAN_API std::vector<ScenarioInfo> simulator_scenarios();

/// Runs a scenario. Unknown scenario or parameter names throw UsageError with the nearest names;
/// the same parameters (including `seed`) always give the same result.
[[nodiscard]] MATHCHAN_API SimulationResult simulate(
    std::string_view scenario, const std::map<std::string, ParamValue, std::less<>>& params = {});

}  // namespace mathchan
