#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/raw_log.hpp"
#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/units.hpp"
#include "support/test_paths.hpp"

using mathchan::Dataset;
using mathchan::FileError;
using mathchan::read_log;
using mathchan::ReadOptions;
using mathchan::SignConvention;
using mathchan::TimeDefectKind;
using mathchan::test::read_raw_vbo;
using mathchan::test::time_of_day;
using ::testing::HasSubstr;

namespace {

std::string fixture(const std::string& name) {
  return mathchan::test::source_dir() + "/tests/fixtures/logs/" + name;
}

std::string message_of(const std::string& path, const ReadOptions& options = {}) {
  try {
    (void)read_log(path, options);
  } catch (const mathchan::Error& e) {
    return e.what();
  }
  return "no error";
}

struct RealVbo {
  std::string file;
  std::string producer;
  std::size_t columns;
  std::size_t derived;
  std::size_t dropped_duplicates;
  double rate_hz;
  double lat_deg;  // known location of the venue, to 0.05 degree
  double lon_deg;
};

// Facts from shared/data/MANIFEST.md and the venues named in the files.
const RealVbo kRealVbo[] = {
    {"lumbrer_VB3i_IMU_CAN_Example_File.VBO", "vbox", 49, 6, 0, 100.0, 52.36, -1.66},
    {"tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo", "vbox", 33, 6, 1, 25.0, 43.80, -87.99},
    {"doves_racebox-lignano.vbo", "racebox", 13, 4, 0, 25.0, 45.73, 13.07},
    {"doves_racechrono-modena.vbo", "racechrono", 27, 4, 0, 10.0, 44.83, 11.22},
};

void PrintTo(const RealVbo& fact, std::ostream* os) { *os << fact.file; }

class RealVboFile : public ::testing::TestWithParam<RealVbo> {};

std::size_t index_of(const std::vector<std::string>& names,
                     std::initializer_list<const char*> any) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (const char* n : any) {
      if (names[i] == n) return i;
    }
  }
  return names.size();
}

}  // namespace

TEST_P(RealVboFile, LoadsWithTheFactsOfTheRawText) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const RealVbo& fact = GetParam();
  const std::string path = *shared + "/data/vbo/" + fact.file;
  const auto raw = read_raw_vbo(path);
  const Dataset d = read_log(path);
  EXPECT_EQ(d.metadata().producer, fact.producer);
  ASSERT_EQ(raw.names.size(), fact.columns);
  EXPECT_EQ(d.size(), fact.columns + fact.derived);
  for (std::size_t i = 0; i < fact.columns; ++i) {
    // the file's own names, mapped to identifiers, in file order
    EXPECT_EQ(d.channels()[i]->info().original_name, raw.names[i]);
    std::string expected = raw.names[i];
    for (char& c : expected) c = c == '-' ? '_' : c;
    if (d.channels()[i]->name() != expected) {
      EXPECT_EQ(d.channels()[i]->name(), expected + "_2") << "only repeated names change";
    }
  }
  const std::size_t rows = raw.rows.size() - fact.dropped_duplicates;
  const auto& time = d.channels().front()->time_base();
  ASSERT_EQ(time->size(), rows);
  EXPECT_EQ(d.metadata().time_defects.duplicate_rows, fact.dropped_duplicates);
  EXPECT_NEAR(time->median_rate_hz(), fact.rate_hz, 1e-6);
  const std::size_t tc = index_of(raw.names, {"time"});
  EXPECT_DOUBLE_EQ(time->front(), 0.0);
  EXPECT_NEAR(time->back(), time_of_day(raw.rows.back()[tc]) - time_of_day(raw.rows.front()[tc]),
              1e-9);
  ASSERT_TRUE(time->utc_start().has_value());
  EXPECT_NEAR(*time->utc_start(), time_of_day(raw.rows.front()[tc]), 1e-9);
  // start position in degrees, from the raw minutes (longitude positive West in the file)
  const std::size_t lat = index_of(raw.names, {"lat"});
  const std::size_t lon = index_of(raw.names, {"long", "lng"});
  const double lat0 = std::stod(raw.rows.front()[lat]) / 60.0;
  const double lon0 = -std::stod(raw.rows.front()[lon]) / 60.0;
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], lat0, 1e-7);
  EXPECT_NEAR(d.at("longitude_deg")->values()[0], lon0, 1e-7);
  EXPECT_NEAR(lat0, fact.lat_deg, 0.05);
  EXPECT_NEAR(lon0, fact.lon_deg, 0.05);
  EXPECT_EQ(d.at("latitude_deg")->unit(), "deg");
  // known values: velocity of the last row, and its m/s twin
  const std::size_t v = index_of(raw.names, {"velocity"});
  const double last_kmh = std::stod(raw.rows.back()[v]);
  EXPECT_DOUBLE_EQ(d.at("velocity")->values().back(), last_kmh);
  EXPECT_EQ(d.at("velocity")->unit(), "km/h");
  EXPECT_NEAR(d.at("speed_mps")->values().back(), last_kmh / 3.6, 1e-12);
  EXPECT_EQ(d.at("heading")->convention(), SignConvention::kCompass);
  EXPECT_EQ(d.at("heading")->unit(), "deg");
  for (const auto& c : d.channels()) {
    EXPECT_TRUE(c->aligned_with(*d.channels().front())) << c->name();
    EXPECT_TRUE(c->unit().empty() || mathchan::parse_unit(c->unit()).has_value())
        << c->name() << " has unit '" << c->unit() << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealVboFile, ::testing::ValuesIn(kRealVbo),
                         [](const auto& param_info) {
                           std::string name =
                               param_info.param.file.substr(0, param_info.param.file.find('.'));
                           std::string out;
                           for (const char c : name) {
                             if (std::isalnum(static_cast<unsigned char>(c))) out += c;
                           }
                           return out;
                         });

TEST(VboReader, VboxUnitsAndConventionsOfTheImuFile) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const Dataset d = read_log(*shared + "/data/vbo/lumbrer_VB3i_IMU_CAN_Example_File.VBO");
  EXPECT_EQ(d.at("YawRate")->convention(), SignConvention::kClockwisePositive);
  EXPECT_TRUE(mathchan::units_compatible(d.at("YawRate")->unit(), "deg/s"));
  EXPECT_NEAR(mathchan::unit_conversion(d.at("YawRate")->unit(), "deg/s").scale, 1.0, 1e-15);
  EXPECT_EQ(d.at("Y_Accel")->convention(), SignConvention::kIso8855);
  EXPECT_EQ(d.at("Latacc")->convention(), SignConvention::kIso8855);
  EXPECT_EQ(d.at("Temp")->unit(), "\u00b0C");
  EXPECT_EQ(d.at("VB3i_AD1")->unit(), "volts");
  EXPECT_EQ(d.at("SteeringWh")->unit(), "deg");
  EXPECT_EQ(d.at("BrakePress")->unit(), "Bar");
  EXPECT_EQ(d.at("vert_vel")->unit(), "m/s");
  EXPECT_EQ(d.at("vert_vel")->info().original_name, "vert-vel");
  EXPECT_TRUE(d.contains("SteeringWh_2"));
  EXPECT_THAT(d.metadata().warnings,
              ::testing::Contains(HasSubstr("column 49 'SteeringWh' repeats the name of column "
                                            "44; it is called 'SteeringWh_2'")));
  EXPECT_EQ(d.metadata().attributes.at("encoding"), "windows-1252");
  ASSERT_EQ(d.metadata().unknown_sections.size(), 1u);
  EXPECT_EQ(d.metadata().unknown_sections[0].name, "module Information");
  EXPECT_EQ(d.metadata().unknown_sections[0].lines.size(), 23u);
  // sats 14 without flags
  EXPECT_DOUBLE_EQ(d.at("sats_count")->values()[0], 14.0);
  EXPECT_DOUBLE_EQ(d.at("dgps")->values()[0], 0.0);
}

TEST(VboReader, RaceBoxLateralAccelerationIsRightPositive) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const Dataset d = read_log(*shared + "/data/vbo/doves_racebox-lignano.vbo");
  EXPECT_EQ(d.at("LatAcc")->convention(), SignConvention::kRightPositive);
  EXPECT_EQ(d.at("LatAcc")->unit(), "g");
  EXPECT_EQ(d.channels().back()->name(), "sats_count");
  EXPECT_EQ(d.at("lng")->unit(), "arcmin");
  EXPECT_FALSE(d.contains("dgps")) << "RaceBox writes a plain satellite count";
}

TEST(VboReader, VideoVboxDuplicateRowIsDroppedAndReported) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const Dataset d = read_log(*shared + "/data/vbo/tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo");
  const auto& defects = d.metadata().time_defects;
  ASSERT_EQ(defects.events.size(), 1u);
  EXPECT_EQ(defects.events[0].kind, TimeDefectKind::kDuplicateRow);
  EXPECT_EQ(defects.events[0].line, 90u);
  EXPECT_EQ(defects.events[0].action, "dropped");
  EXPECT_NEAR(defects.events[0].to_s, 0.08, 1e-9);
  ASSERT_EQ(d.metadata().unknown_sections.size(), 2u);
  EXPECT_EQ(d.metadata().unknown_sections[0].name, "AVI");
  EXPECT_EQ(d.metadata().unknown_sections[1].name, "laptiming");
  EXPECT_THAT(d.metadata().unknown_sections[1].lines[0], HasSubstr("\u00ac Start / Finish"));
  EXPECT_EQ(d.at("ComboAcc")->unit(), "G");
  EXPECT_EQ(d.at("TC_Slip")->unit(), "") << "(null) means no unit";
  EXPECT_EQ(d.at("Ambient_Temperature")->unit(), "\u00b0C");
}

TEST(VboReader, QuirksOfWindows1252AndFixedWidthNumbers) {
  const Dataset d = read_log(fixture("vbox_quirks.vbo"));
  EXPECT_EQ(d.metadata().attributes.at("encoding"), "windows-1252");
  EXPECT_EQ(d.at("YawRate")->unit(), "\u00b0/s");
  EXPECT_EQ(d.at("Temp")->unit(), "\u00b0C");
  EXPECT_EQ(d.at("Steer")->unit(), "deg");
  EXPECT_EQ(d.at("Steer")->info().attributes.at("long_name"), "Steering angle");
  EXPECT_DOUBLE_EQ(d.at("YawRate")->values()[0], -1.269374e-4);
  EXPECT_DOUBLE_EQ(d.at("YawRate")->values()[1], 15.0);
  EXPECT_DOUBLE_EQ(d.at("Steer")->values()[1], 12.5);
  EXPECT_TRUE(std::signbit(d.at("Steer")->values()[0]));
  EXPECT_DOUBLE_EQ(d.at("lat")->values()[0], 3141.68909263);
  EXPECT_EQ(d.channels().front()->time_base()->size(), 3u);
  EXPECT_NEAR((*d.channels().front()->time_base())[2], 0.2, 1e-12);
  // sats 078 = 14 + brake trigger; 206 = 14 + brake + DGPS
  EXPECT_EQ(
      std::vector<double>(d.at("sats_count")->values().begin(), d.at("sats_count")->values().end()),
      (std::vector<double>{14, 14, 14}));
  EXPECT_EQ(std::vector<double>(d.at("brake_trigger")->values().begin(),
                                d.at("brake_trigger")->values().end()),
            (std::vector<double>{0, 1, 1}));
  EXPECT_EQ(std::vector<double>(d.at("dgps")->values().begin(), d.at("dgps")->values().end()),
            (std::vector<double>{0, 0, 1}));
  ASSERT_EQ(d.metadata().unknown_sections.size(), 2u);
  EXPECT_EQ(d.metadata().unknown_sections[1].name, "laptiming");
  EXPECT_THAT(d.metadata().unknown_sections[1].lines[0], HasSubstr("\u00ac Start / Finish"));
  EXPECT_EQ(d.metadata().comments[1], "Log Rate (Hz) : 10.00");
}

TEST(VboReader, ASatellitesFieldThatIsNoWholeCountGivesNoCount) {
  const std::string path = mathchan::test::make_temp_dir() + "/sats.vbo";
  {
    std::ofstream out(path, std::ios::binary);
    out << "[header]\r\nsatellites\r\ntime\r\n\r\n[column names]\r\nsats time\r\n\r\n"
           "[data]\r\n"
           "078 100000.00\r\n"
           "+1.4E+27 100000.10\r\n"
           "-001 100000.20\r\n"
           "007.5 100000.30\r\n"
           "206 100000.40\r\n";
  }
  const Dataset d = read_log(path);
  const auto count = d.at("sats_count")->values();
  const auto brake = d.at("brake_trigger")->values();
  ASSERT_EQ(count.size(), 5u);
  EXPECT_EQ(count[0], 14.0);
  EXPECT_EQ(brake[0], 1.0);
  for (std::size_t i = 1; i <= 3; ++i) {
    EXPECT_TRUE(std::isnan(count[i])) << i;
    EXPECT_TRUE(std::isnan(brake[i])) << i;
  }
  EXPECT_EQ(count[4], 14.0);
  EXPECT_EQ(d.at("dgps")->values()[4], 1.0);
}

TEST(VboReader, MissingColumnNamesFallBackToHeaderWithMixedLineEnds) {
  const Dataset d = read_log(fixture("utf8_no_column_names.vbo"));
  EXPECT_EQ(d.metadata().attributes.at("encoding"), "utf-8");
  EXPECT_EQ(d.names()[0], "satellites");
  EXPECT_EQ(d.names()[4], "velocity_kmh");
  EXPECT_EQ(d.at("velocity_kmh")->info().original_name, "velocity kmh");
  EXPECT_EQ(d.at("Temp")->unit(), "\u00b0C");
  EXPECT_EQ(d.channels().front()->size(), 3u);
  EXPECT_NEAR(d.at("speed_mps")->values()[2], 50.2 / 3.6, 1e-12);
  EXPECT_THAT(
      d.metadata().warnings,
      ::testing::Contains(HasSubstr("no [column names] section; using the [header] names")));
}

TEST(VboReader, ColumnNameWithASpaceFallsBackToHeader) {
  const std::string path = fixture("column_name_with_space.vbo");
  const Dataset d = read_log(path);
  EXPECT_EQ(d.at("Brake_Pressure")->unit(), "bar");
  EXPECT_EQ(d.at("Brake_Pressure")->info().original_name, "Brake Pressure");
  EXPECT_THAT(d.metadata().warnings,
              ::testing::Contains(path + ":14: [column names] has 6 names for 5 columns (a name "
                                         "with a space?); using the [header] names"));
}

TEST(VboReader, RaceBoxLayoutWithSatsLastAndLng) {
  const Dataset d = read_log(fixture("racebox_layout.vbo"));
  EXPECT_EQ(d.metadata().producer, "racebox");
  EXPECT_NEAR(d.at("longitude_deg")->values()[0], 784.38007 / 60.0, 1e-12);
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], 2743.97317 / 60.0, 1e-12);
  EXPECT_EQ(d.at("LatAcc")->convention(), SignConvention::kRightPositive);
  EXPECT_DOUBLE_EQ(d.at("sats_count")->values()[1], 16.0);
}

TEST(VboReader, UnitCountMismatchLeavesUnitsEmptyAndWarns) {
  const std::string path = fixture("units_mismatch.vbo");
  const Dataset d = read_log(path);
  EXPECT_EQ(d.at("Temp")->unit(), "");
  EXPECT_EQ(d.at("Pressure")->unit(), "");
  EXPECT_THAT(d.metadata().warnings,
              ::testing::Contains(path + ":11: [channel units] has 3 lines for 2 non-standard "
                                         "channels; units left empty"));
}

TEST(VboReader, TimeColumnFoundByItsValuesWhenNamesDisagree) {
  const std::string path = fixture("names_disagree.vbo");
  const Dataset d = read_log(path);
  const auto& time = d.channels().front()->time_base();
  ASSERT_EQ(time->size(), 3u);
  EXPECT_NEAR((*time)[1], 0.1, 1e-9);
  EXPECT_NEAR((*time)[2], 0.2, 1e-9);
  EXPECT_NEAR(*time->utc_start(), 86399.9, 1e-9);
  EXPECT_THAT(d.metadata().warnings,
              ::testing::Contains(path + ":14: column 'time' is named like time but holds "
                                         "'0.00'; not used as time"));
  EXPECT_THAT(d.metadata().warnings,
              ::testing::Contains(path + ": column 'utc' holds the time of day (found by its "
                                         "values)"));
}

TEST(VboReader, MidnightRollOverKeepsTimeIncreasing) {
  const Dataset d = read_log(fixture("midnight.vbo"));
  const auto& time = d.channels().front()->time_base();
  ASSERT_EQ(time->size(), 4u);
  EXPECT_NEAR((*time)[2], 0.2, 1e-9);
  EXPECT_NEAR((*time)[3], 0.3, 1e-9);
  const auto& events = d.metadata().time_defects.events;
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, TimeDefectKind::kMidnightRollover);
  EXPECT_EQ(events[0].line, 15u);
  EXPECT_TRUE(d.metadata().time_defects.clean());
}

TEST(VboReader, TimeDefectsAreDroppedInOrderAndReported) {
  const Dataset d = read_log(fixture("time_defects.vbo"));
  const auto& defects = d.metadata().time_defects;
  EXPECT_EQ(defects.duplicate_rows, 1u);
  EXPECT_EQ(defects.repeated_times, 1u);
  EXPECT_EQ(defects.backward_jumps, 1u);
  EXPECT_EQ(defects.gaps, 1u);
  EXPECT_EQ(defects.dropped_rows, 4u);
  ASSERT_EQ(defects.events.size(), 4u);
  EXPECT_EQ(defects.events[0].kind, TimeDefectKind::kDuplicateRow);
  EXPECT_EQ(defects.events[0].line, 16u);
  EXPECT_EQ(defects.events[1].kind, TimeDefectKind::kRepeatedTime);
  EXPECT_EQ(defects.events[1].line, 18u);
  EXPECT_EQ(defects.events[2].kind, TimeDefectKind::kBackwardJump);
  EXPECT_EQ(defects.events[2].line, 20u);
  EXPECT_EQ(defects.events[2].rows, 2u);
  EXPECT_NEAR(defects.events[2].from_s, 0.3, 1e-9);
  EXPECT_NEAR(defects.events[2].to_s, 0.15, 1e-9);
  EXPECT_EQ(defects.events[3].kind, TimeDefectKind::kGap);
  EXPECT_EQ(defects.events[3].line, 23u);
  EXPECT_EQ(defects.events[3].action, "kept");
  // kept rows, in file order: 10, 11, 12, 13, 16, 17, 18 km/h
  const auto v = d.at("velocity")->values();
  EXPECT_EQ(std::vector<double>(v.begin(), v.end()),
            (std::vector<double>{10, 11, 12, 13, 16, 17, 18}));
}

TEST(VboReader, TimeDefectsCanBeErrors) {
  const std::string path = fixture("time_defects.vbo");
  ReadOptions strict;
  strict.duplicate_rows = mathchan::TimeDefectAction::kError;
  EXPECT_EQ(message_of(path, strict),
            path +
                ":16:1: row repeats line 15 exactly (time 0.1 s); expected one row per time; "
                "read with duplicate rows dropped (the default) to load it");
  ReadOptions backward;
  backward.backward_time = mathchan::TimeDefectAction::kError;
  EXPECT_EQ(message_of(path, backward),
            path +
                ":18:1: time 0.2 s is equal to the time 0.2 s of line 17; expected "
                "increasing times; read with the default policy to drop such rows, or split "
                "the log");
}

TEST(VboReader, SegmentsSplitAtGapsAndBackwardJumps) {
  ReadOptions options;
  options.split_at_gaps = true;
  auto segments = mathchan::read_log_segments(fixture("time_defects.vbo"), options);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].channels().front()->size(), 5u);
  EXPECT_EQ(segments[1].channels().front()->size(), 2u);
  EXPECT_NEAR(segments[1].channels().front()->time_base()->front(), 2.0, 1e-9)
      << "segments keep the file's time reference";
  options.split_at_backward_jumps = true;
  segments = mathchan::read_log_segments(fixture("time_defects.vbo"), options);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[1].channels().front()->size(), 3u);  // 14, 15, 16 km/h
  EXPECT_DOUBLE_EQ(segments[1].at("velocity")->values()[0], 14.0);
}

TEST(VboReader, ConventionAndProducerOverrides) {
  ReadOptions options;
  options.producer = "racebox";
  options.conventions["Temp"] = SignConvention::kIso8855;
  options.units["Temp"] = "K";
  const Dataset d = read_log(fixture("vbox_quirks.vbo"), options);
  EXPECT_EQ(d.metadata().producer, "racebox");
  EXPECT_EQ(d.at("YawRate")->convention(), SignConvention::kNone);
  EXPECT_EQ(d.at("Temp")->convention(), SignConvention::kIso8855);
  EXPECT_EQ(d.at("Temp")->unit(), "K");
  options.producer = "garmin";
  EXPECT_EQ(message_of(fixture("vbox_quirks.vbo"), options),
            "unknown producer 'garmin'; use one of: vbox, racebox, racechrono, aim, harrys, "
            "generic");
}

TEST(VboReader, VboxToolsQuotedCsvExport) {
  const Dataset d = read_log(fixture("vbox_tools_export.csv"));
  EXPECT_EQ(d.metadata().format, "vbo-csv");
  EXPECT_EQ(d.metadata().producer, "vbox");
  EXPECT_EQ(d.at("Brake_Pressure")->unit(), "bar");
  EXPECT_DOUBLE_EQ(d.at("Brake_Pressure")->values()[1], 1.75);
  EXPECT_NEAR(d.at("latitude_deg")->values()[0], 3141.68909263 / 60.0, 1e-12);
  EXPECT_NEAR((*d.channels().front()->time_base())[1], 0.01, 1e-9);
}

TEST(VboReader, NumbersAreCorrectlyRoundedInEveryWrittenForm) {
  // Random numbers in every form a log writes them (fixed point with 0 to 19 digits, leading
  // zeros, signs, exponents, 16 to 25 significant digits, ".5" and "5."), each read value
  // compared bit for bit with strtod (correctly rounded) of the same text.
  std::mt19937_64 random(7);
  auto digits = [&](int count) {
    std::string out;
    for (int i = 0; i < count; ++i) out += static_cast<char>('0' + random() % 10);
    return out;
  };
  auto number = [&](std::size_t kind) {
    std::string out = random() % 3 == 0 ? "-" : (random() % 2 == 0 ? "+" : "");
    const int whole = static_cast<int>(random() % 8);
    const int fraction = static_cast<int>(random() % 12);
    switch (kind % 6) {
      case 0:  // fixed, maybe zero padded
        out += whole == 0 ? std::string("0") : digits(whole);
        out += '.';
        out += digits(fraction + 1);
        break;
      case 1:  // VBOX exponent form
        out += digits(1);
        out += '.';
        out += digits(6);
        out += random() % 2 ? "E-" : "E+";
        out += digits(2);
        break;
      case 2:  // many significant digits (some beyond 2^53, some beyond 19 digits)
        out += digits(1 + static_cast<int>(random() % 12));
        out += '.';
        out += digits(5 + static_cast<int>(random() % 14));
        break;
      case 3:  // integers, leading zeros
        out += "000";
        out += digits(1 + static_cast<int>(random() % 18));
        break;
      case 4:  // large and small exponents
        out += digits(1 + static_cast<int>(random() % 17));
        out += 'e';
        out += std::to_string(static_cast<int>(random() % 80) - 40);
        break;
      default:  // no digits on one side of the point
        if (random() % 2 != 0) {
          out += '.';
          out += digits(1 + fraction);
        } else {
          out += digits(1 + whole);
          out += '.';
        }
    }
    return out;
  };
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/numbers.vbo";
  constexpr std::size_t kRows = 3000;
  constexpr std::size_t kColumns = 12;
  std::vector<std::vector<std::string>> texts(kRows);
  {
    std::ofstream out(path, std::ios::binary);
    out << "[header]\r\nsatellites\r\ntime\r\n";
    for (std::size_t c = 0; c < kColumns; ++c) out << "n" << c << "\r\n";
    out << "\r\n[column names]\r\nsats time";
    for (std::size_t c = 0; c < kColumns; ++c) out << " n" << c;
    out << "\r\n\r\n[data]\r\n";
    for (std::size_t r = 0; r < kRows; ++r) {
      out << "008 1000" << r / 1000 << r / 100 % 10 << '.' << r / 10 % 10 << r % 10;
      for (std::size_t c = 0; c < kColumns; ++c) {
        texts[r].push_back(number(c + r));
        out << ' ' << texts[r].back();
      }
      out << "\r\n";
    }
  }
  const Dataset d = read_log(path);
  std::size_t differ = 0;
  for (std::size_t c = 0; c < kColumns; ++c) {
    const auto values = d.channels()[2 + c]->values();  // after sats and time
    ASSERT_EQ(d.channels()[2 + c]->name(), fmt::format("n{}", c));
    ASSERT_EQ(values.size(), kRows);
    for (std::size_t r = 0; r < kRows; ++r) {
      const double expected = std::strtod(texts[r][c].c_str(), nullptr);
      if (std::memcmp(&values[r], &expected, sizeof expected) != 0 && differ++ < 10) {
        ADD_FAILURE() << "'" << texts[r][c] << "' read as " << values[r];
      }
    }
  }
  EXPECT_EQ(differ, 0u);
  std::filesystem::remove_all(dir);
}

TEST(VboReaderBadInput, EmptyFile) {
  const std::string path = fixture("empty.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ": the file is empty; expected a .vbo log with [header], "
                                  "[column names] and [data] sections");
}

TEST(VboReaderBadInput, NoDataSection) {
  const std::string path = fixture("no_data.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":8: no [data] section (is the file truncated?); expected a "
                                  "[data] line followed by the sample rows");
}

TEST(VboReaderBadInput, TruncatedLastRow) {
  const std::string path = fixture("truncated.vbo");
  EXPECT_EQ(message_of(path),
            path +
                ":14:27: the last row ends without a line break and its field '+00' is "
                "shorter than '+0060.00000' in the row before; the file looks truncated; "
                "expected complete rows; copy the log again or cut the last row off");
}

TEST(VboReaderBadInput, BinaryGarbage) {
  const std::string path = fixture("binary.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":1:1: byte 0x7f is not text; this is not a log; expected a "
                                  "text log (.vbo or .csv)");
}

TEST(VboReaderBadInput, NonNumericField) {
  const std::string path = fixture("non_numeric.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":15:39: '1O.500' in column 'velocity' is not a number; "
                                  "expected a finite number such as +012.345 or -1.5E-02");
}

TEST(VboReaderBadInput, RaggedRow) {
  const std::string path = fixture("ragged.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":15:47: row has more than 5 fields; expected 5 fields per "
                                  "row as in the column names");
}

TEST(VboReaderBadInput, NanAndInfText) {
  const std::string path = fixture("nan_inf.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":14:39: 'nan' in column 'velocity' is not a finite number; "
                                  "expected a finite number such as +012.345 or -1.5E-02");
}

TEST(VboReaderBadInput, TimeThatIsNotATimeOfDay) {
  const std::string path = fixture("bad_time.vbo");
  EXPECT_EQ(message_of(path), path +
                                  ":14:5: '126100.10' in column 'time' is not a time of day; "
                                  "expected UTC time as HHMMSS.SS (hours < 24, minutes and "
                                  "seconds < 60)");
}

TEST(VboReaderBadInput, TenMegabyteLine) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/long_line.vbo";
  {
    std::ofstream out(path, std::ios::binary);
    out << "File created on 02/03/2016 @ 10:00\r\n\r\n[header]\r\nsatellites\r\ntime\r\n\r\n"
           "[column names]\r\nsats time\r\n\r\n[data]\r\n008 120000.00\r\n008 ";
    out << std::string(10u << 20, '7') << "\r\n";
  }
  EXPECT_EQ(message_of(path),
            path +
                ":12:5: '7777777777777777777777777777777777777777...' in column 'time' is not a "
                "finite number; expected a finite number such as +012.345 or -1.5E-02");
  std::filesystem::remove_all(dir);
}

TEST(VboReaderBadInput, HugeNumberIsNotInfinite) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/huge.vbo";
  {
    std::ofstream out(path, std::ios::binary);
    out << "[header]\nsatellites\ntime\nlatitude\n\n[column names]\nsats time lat\n\n[data]\n"
           "008 120000.00 1"
        << std::string(400, '0') << "\n";
  }
  EXPECT_THAT(message_of(path),
              HasSubstr(path + ":10:15: '1000000000000000000000000000000000000000...' in column "
                               "'lat' is not a finite number"));
  std::filesystem::remove_all(dir);
}

TEST(VboReaderBadInput, DirectoryMissingFileAndFifo) {
  const std::string dir = mathchan::test::make_temp_dir();
  EXPECT_EQ(message_of(dir),
            "cannot open '" + dir + "': it is a folder; give the path of a log file");
  EXPECT_EQ(message_of(dir + "/missing.vbo"),
            "cannot open '" + dir + "/missing.vbo': no such file or directory");
  const std::string fifo = dir + "/pipe.vbo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message_of(fifo), "cannot open '" + fifo + "': it is not a regular file");
  std::filesystem::remove_all(dir);
}

TEST(ToIdentifier, MapsOddNamesToExpressionIdentifiers) {
  EXPECT_EQ(mathchan::to_identifier("GPS Speed"), "GPS_Speed");
  EXPECT_EQ(mathchan::to_identifier("vert-vel"), "vert_vel");
  EXPECT_EQ(mathchan::to_identifier("_lat"), "_lat");
  EXPECT_EQ(mathchan::to_identifier("Speed (GPS)"), "Speed_GPS");
  EXPECT_EQ(mathchan::to_identifier("1settore"), "_1settore");
  EXPECT_EQ(mathchan::to_identifier("\u00b0C"), "C");
  EXPECT_EQ(mathchan::to_identifier(""), "channel");
  EXPECT_EQ(mathchan::to_identifier("  a  b  "), "a_b");
}

TEST(VboReader, OpticalLateralVelocityIsPositiveLeftAndCanSteeringHasNoConvention) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/optical.vbo";
  {
    std::ofstream out(path, std::ios::binary);
    out << "[header]\r\nsatellites\r\ntime\r\nV_L\r\nV_Q\r\nSteering_Angle\r\n\r\n[channel units]"
           "\r\nkm/h\r\nkm/h\r\ndeg\r\n\r\n[column names]\r\nsats time V_L V_Q Steering_Angle\r\n"
           "\r\n[data]\r\n008 120000.00 +40.0 +1.5 -12.0\r\n008 120000.10 +40.0 +1.6 -12.5\r\n";
  }
  const Dataset d = read_log(path);
  EXPECT_EQ(d.at("V_Q")->convention(), SignConvention::kIso8855);
  EXPECT_EQ(d.at("Steering_Angle")->convention(), SignConvention::kNone);
  EXPECT_EQ(d.at("V_L")->convention(), SignConvention::kNone);
  EXPECT_DOUBLE_EQ(d.at("V_Q")->values()[1], 1.6);
  std::filesystem::remove_all(dir);
}

TEST(VboReaderBadInput, FileCutInsideItsFirstRow) {
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/cut.vbo";
  {
    std::ofstream out(path, std::ios::binary);
    out << "[header]\r\nsatellites\r\ntime\r\nlatitude\r\nlongitude\r\nvelocity kmh\r\n\r\n"
           "[column names]\r\nsats time lat long velocity\r\n\r\n[data]\r\n008 120000.00 +3120.0";
  }
  EXPECT_EQ(message_of(path), path +
                                  ":12:22: row ends after 3 of 5 fields; expected 5 fields per "
                                  "row as in the column names (is the file truncated?)");
  std::filesystem::remove_all(dir);
}
