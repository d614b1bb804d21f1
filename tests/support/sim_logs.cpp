#include "support/sim_logs.hpp"

#include <fstream>

#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"

namespace mathchan::test {

std::string write_steady_circle_log(const std::string& path, double speed_kmh, double seed,
                                    double duration_s) {
  const auto result = mathchan::simulate(
      "steady_circle", {{"speed", speed_kmh}, {"seed", seed}, {"duration", duration_s}});
  mathchan::write_log(result.log, path);
  return path;
}

std::string write_speed_script(const std::string& path) {
  std::ofstream(path) << R"(-- Mean speed on the circle must not exceed max_speed.
local p = mathchan.params{
  {name = "max_speed", default = 40, unit = "km/h", description = "speed limit"},
}
local log = mathchan.open(1)
local v = log:channel("velocity")
local mean = v:mean()
mathchan.value("mean_speed", mean, "km/h")
mathchan.check{name = "mean speed", value = mean, limit = p.max_speed, unit = "km/h",
               compare = "<=", clause = "test 1"}
)";
  return path;
}

}  // namespace mathchan::test
