#include <cmath>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "support/test_paths.hpp"

using mathchan::Dataset;
using mathchan::read_log;
using mathchan::SignConvention;
using ::testing::HasSubstr;

namespace {

std::string fixture(const std::string& name) {
  return mathchan::test::source_dir() + "/tests/fixtures/logs/" + name;
}

std::string message_of(const std::string& path) {
  try {
    (void)read_log(path);
  } catch (const mathchan::Error& e) {
    return e.what();
  }
  return "no error";
}

// Comma-separated fields of every line, read independently of the reader under test.
std::vector<std::vector<std::string>> raw_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace

TEST(CsvReader, AimRaceStudioExport) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const std::string path = *shared + "/data/csv/doves_aim_racestudio3_kart.csv";
  const auto raw = raw_csv(path);
  // 14 metadata lines, blank, names (15), units (16), blank (17), data from line 18
  ASSERT_EQ(raw[14][0], "Time");
  const std::size_t rows = raw.size() - 17;
  const Dataset d = read_log(path);
  EXPECT_EQ(d.metadata().producer, "aim");
  EXPECT_EQ(d.size(), 18u + 4u);
  EXPECT_EQ(d.names()[1], "GPS_Speed");
  EXPECT_EQ(d.at("GPS_Speed")->info().original_name, "GPS Speed");
  EXPECT_EQ(d.at("GPS_Speed")->unit(), "km/h");
  const auto& time = d.channels().front()->time_base();
  ASSERT_EQ(time->size(), rows);
  EXPECT_NEAR(time->median_rate_hz(), 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(time->back(), std::stod(raw.back()[0]) - std::stod(raw[17][0]));
  EXPECT_FALSE(time->utc_start().has_value());
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], std::stod(raw[17][12]), 1e-12);
  EXPECT_NEAR(d.at("longitude_deg")->values()[0], std::stod(raw[17][13]), 1e-12);
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], 45.52, 0.05);
  EXPECT_NEAR(d.at("speed_mps")->values()[0], std::stod(raw[17][1]) / 3.6, 1e-12);
  EXPECT_EQ(d.at("GPS_Gyro")->convention(), SignConvention::kClockwisePositive);
  EXPECT_EQ(d.at("GPS_Gyro")->unit(), "deg/s");
  EXPECT_EQ(d.at("GPS_LatAcc")->convention(), SignConvention::kRightPositive);
  EXPECT_EQ(d.at("GPS_Heading")->convention(), SignConvention::kCompass);
  EXPECT_EQ(d.metadata().attributes.at("csv.sample rate"), "20");
  EXPECT_EQ(d.metadata().attributes.at("csv.session"), "F.Corta Var6");
}

TEST(CsvReader, RaceChronoV3WithSourcesAndDuplicates) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const std::string path = *shared + "/data/csv/killme2008_racechrono_v3_tianma_lap9.csv";
  const auto raw = raw_csv(path);
  ASSERT_EQ(raw[9][0], "timestamp");
  std::size_t duplicates = 0;
  for (std::size_t i = 13; i < raw.size(); ++i) duplicates += raw[i] == raw[i - 1] ? 1u : 0u;
  const std::size_t rows = raw.size() - 12 - duplicates;
  const Dataset d = read_log(path);
  EXPECT_EQ(d.metadata().producer, "racechrono");
  EXPECT_EQ(d.size(), 26u + 4u);
  EXPECT_TRUE(d.contains("speed_gps"));
  EXPECT_TRUE(d.contains("speed_calc"));
  EXPECT_TRUE(d.contains("speed_obd"));
  EXPECT_EQ(d.at("speed_obd")->info().original_name, "speed");
  EXPECT_EQ(d.at("speed_obd")->info().attributes.at("source"), "200: obd");
  EXPECT_TRUE(d.contains("device_update_rate_calc"));
  const auto& time = d.channels().front()->time_base();
  ASSERT_EQ(time->size(), rows);
  EXPECT_EQ(d.metadata().time_defects.duplicate_rows, duplicates);
  const double t0 = std::stod(raw[12][0]);
  EXPECT_NEAR(time->back(), std::stod(raw.back()[0]) - t0, 1e-6);
  ASSERT_TRUE(time->utc_start().has_value());
  EXPECT_NEAR(*time->utc_start(), std::fmod(t0, 86400.0), 1e-6);
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], std::stod(raw[12][11]), 1e-12);
  EXPECT_NEAR(d.at("longitude_deg")->values()[0], std::stod(raw[12][12]), 1e-12);
  EXPECT_NEAR(d.at("speed_mps")->values()[0], std::stod(raw[12][14]), 1e-12);
  EXPECT_EQ(d.at("bearing")->convention(), SignConvention::kCompass);
  EXPECT_EQ(d.at("lateral_acc")->convention(), SignConvention::kIso8855);
  EXPECT_EQ(d.metadata().attributes.at("utc_date"), "2025-12-31");
  for (const auto& c : d.channels()) EXPECT_TRUE(c->aligned_with(*d.channels().front()));
}

TEST(CsvReader, InterleavedSourcesGetOneTimeBaseEach) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/interleaved.csv";
  {
    std::ofstream out(path);
    out << "Format,3\n\ntimestamp,speed,speed\nunix time,m/s,m/s\n,100: gps,200: obd\n"
           "1000.00,10.0,\n1000.02,,11.0\n1000.04,10.5,\n1000.06,,11.5\n1000.08,11.0,\n";
  }
  const Dataset d = read_log(path);
  ASSERT_TRUE(d.contains("speed_gps"));
  ASSERT_TRUE(d.contains("speed_obd"));
  EXPECT_FALSE(d.at("speed_gps")->aligned_with(*d.at("speed_obd")));
  EXPECT_EQ(d.at("speed_gps")->size(), 3u);
  EXPECT_EQ(d.at("speed_obd")->size(), 2u);
  EXPECT_NEAR((*d.at("speed_obd")->time_base())[0], 0.02, 1e-9);
  EXPECT_DOUBLE_EQ(d.at("speed_obd")->values()[1], 11.5);
  EXPECT_EQ(d.at("timestamp")->size(), 5u);
}

TEST(CsvReader, GenericSemicolonCsvWithUnitsQuotesAndMissingValues) {
  const Dataset d = read_log(fixture("generic_semicolon.csv"));
  EXPECT_EQ(d.metadata().producer, "generic");
  EXPECT_EQ(d.names()[0], "Elapsed_Time");
  EXPECT_EQ(d.at("Speed_GPS")->unit(), "km/h");
  EXPECT_DOUBLE_EQ(d.at("Speed_GPS")->values()[1], 37.5);
  EXPECT_TRUE(std::isnan(d.at("Yaw_rate")->values()[1])) << "an empty field is a missing sample";
  EXPECT_NEAR((*d.channels().front()->time_base())[2], 0.2, 1e-12);
}

TEST(CsvReaderBadInput, RaggedRow) {
  const std::string path = fixture("ragged.csv");
  EXPECT_EQ(message_of(path),
            path + ":3:9: row has 3 fields; expected 2 fields as in the header row");
}

TEST(CsvReaderBadInput, NonNumericField) {
  const std::string path = fixture("non_numeric.csv");
  EXPECT_EQ(message_of(path), path +
                                  ":3:5: 'fast' in column 'speed' is not a number; expected a "
                                  "finite number, or an empty field for a missing sample");
}
