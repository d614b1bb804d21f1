#pragma once

#include <string>
#include <vector>

namespace mathchan::test {

/// Writes a simulated steady-circle log (the simulator's VBOX output) to `path` and returns it;
/// `speed_kmh` and `seed` vary the run.
std::string write_steady_circle_log(const std::string& path, double speed_kmh, double seed,
                                    double duration_s = 20.0);

/// A small test script: checks that the mean velocity after `circle_start` stays at or below
/// `max_speed` (a parameter, km/h) and reports it as value "mean_speed".
std::string write_speed_script(const std::string& path);

}  // namespace mathchan::test
