#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/log_io.hpp"
#include "mathchan/simulator.hpp"
#include "support/simulation.hpp"
#include "support/test_paths.hpp"

using mathchan::test::make_temp_dir;

namespace {

/// Channels compared the way a user sees them: name, unit, convention and every sample.
void expect_same_channels(const mathchan::Dataset& expected, const mathchan::Dataset& got,
                          const std::string& what) {
  EXPECT_EQ(expected.names(), got.names()) << what;
  for (const auto& e : expected.channels()) {
    const auto g = got.find(e->name());
    if (!g) continue;
    EXPECT_EQ(g->unit(), e->unit()) << what << " " << e->name();
    EXPECT_EQ(g->convention(), e->convention()) << what << " " << e->name();
    EXPECT_EQ(g->info().original_name, e->info().original_name) << what << " " << e->name();
    ASSERT_EQ(g->size(), e->size()) << what << " " << e->name();
    for (std::size_t i = 0; i < e->size(); ++i) {
      ASSERT_EQ((*g)[i], (*e)[i]) << what << " " << e->name() << " sample " << i;
    }
  }
  const auto& te = *expected.channels().front()->time_base();
  const auto& tg = *got.channels().front()->time_base();
  ASSERT_EQ(te.size(), tg.size()) << what;
  for (std::size_t i = 0; i < te.size(); ++i) {
    ASSERT_NEAR(tg[i], te[i], 5e-4) << what << " time " << i;  // the file keeps milliseconds
  }
  ASSERT_TRUE(tg.utc_start().has_value()) << what;
  EXPECT_NEAR(*tg.utc_start(), *te.utc_start(), 5e-4) << what;
}

}  // namespace

TEST(SimulatedLog, EveryScenarioReadsBackAsTheSameChannels) {
  const std::string dir = make_temp_dir();
  for (const auto& s : mathchan::simulator_scenarios()) {
    for (const double rate : {10.0, 20.0, 100.0}) {
      const auto sim = mathchan::simulate(s.name, {{"rate", rate}, {"gps_dropouts", 1.0}});
      const std::string path = dir + "/" + s.name + ".vbo";
      mathchan::write_log(sim.log, path);
      const auto read = mathchan::read_log(path);
      EXPECT_EQ(read.metadata().producer, "vbox") << s.name;
      EXPECT_TRUE(read.metadata().warnings.empty())
          << s.name << ": " << read.metadata().warnings.front();
      EXPECT_NEAR(read.channels().front()->time_base()->median_rate_hz(), rate, 1e-6) << s.name;
      expect_same_channels(sim.log, read, s.name + " at " + std::to_string(rate) + " Hz");
    }
  }
}

TEST(SimulatedLog, TruthReadsBackFromCsv) {
  const std::string dir = make_temp_dir();
  const auto sim = mathchan::simulate("app_note", {{"rate", 10.0}});
  mathchan::write_log(sim.truth, dir + "/truth.csv");
  const auto read = mathchan::read_log(dir + "/truth.csv");
  for (const auto& e : sim.truth.channels()) {
    const auto g = read.find(e->name());
    ASSERT_TRUE(g) << e->name();
    EXPECT_EQ(g->unit(), e->unit()) << e->name();
    for (std::size_t i = 0; i < e->size(); ++i) {
      if (std::isnan((*e)[i])) {
        EXPECT_TRUE(std::isnan((*g)[i])) << e->name() << " " << i;
      } else {
        ASSERT_EQ((*g)[i], (*e)[i]) << e->name() << " " << i;
      }
    }
  }
}
