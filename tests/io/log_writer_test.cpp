#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"
#include "support/test_paths.hpp"

using mathchan::Dataset;
using mathchan::read_log;
using mathchan::write_log;
using ::testing::HasSubstr;

namespace {

std::string fixture(const std::string& name) {
  return mathchan::test::source_dir() + "/tests/fixtures/logs/" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Same channels (names, units, conventions, values bit for bit) on the same times.
void expect_same(const Dataset& a, const Dataset& b) {
  ASSERT_EQ(a.names(), b.names());
  const auto& ta = a.channels().front()->time_base();
  const auto& tb = b.channels().front()->time_base();
  ASSERT_EQ(ta->size(), tb->size());
  for (std::size_t i = 0; i < ta->size(); ++i) EXPECT_NEAR((*ta)[i], (*tb)[i], 1e-9);
  EXPECT_EQ(ta->utc_start().has_value(), tb->utc_start().has_value());
  for (std::size_t c = 0; c < a.size(); ++c) {
    const auto& x = *a.channels()[c];
    const auto& y = *b.channels()[c];
    EXPECT_EQ(x.unit(), y.unit()) << x.name();
    EXPECT_EQ(x.convention(), y.convention()) << x.name();
    EXPECT_EQ(x.info().attributes.count("long_name") ? x.info().attributes.at("long_name") : "",
              y.info().attributes.count("long_name") ? y.info().attributes.at("long_name") : "")
        << x.name();
    ASSERT_EQ(x.size(), y.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < x.size(); ++i) differ += x[i] == y[i] ? 0u : 1u;
    EXPECT_EQ(differ, 0u) << x.name();
  }
}

// The data rows of a written .vbo (CRLF) or .csv (LF, one header and one unit row), split at
// the separator.
std::vector<std::vector<std::string>> data_rows(const std::string& text, bool vbo) {
  std::size_t at = vbo ? text.find("[data]\r\n") + 8 : 0;
  const std::string end = vbo ? "\r\n" : "\n";
  const char sep = vbo ? ' ' : ',';
  std::vector<std::vector<std::string>> rows;
  for (int skip = vbo ? 0 : 2; at < text.size(); --skip) {
    const std::size_t next = text.find(end, at);
    const std::string_view line(text.data() + at, next - at);
    at = next + end.size();
    if (skip > 0) continue;
    std::vector<std::string> fields;
    std::size_t from = 0;
    while (true) {
      const std::size_t cut = line.find(sep, from);
      fields.emplace_back(line.substr(from, cut == std::string_view::npos ? cut : cut - from));
      if (cut == std::string_view::npos) break;
      from = cut + 1;
    }
    rows.push_back(std::move(fields));
  }
  return rows;
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(RoundTrip, ReadWriteReadKeepsEveryChannel) {
  const auto shared = mathchan::test::shared_dir();
  MATHCHAN_REQUIRE_SHARED(shared);
  const std::string input = *shared + "/data/" + GetParam();
  const Dataset first = read_log(input);
  const std::string dir = mathchan::test::make_temp_dir();
  if (input.ends_with(".csv")) {
    // A CSV keeps names, units and values; the producer (so the conventions) is not in it.
    write_log(first, dir + "/out.csv");
    const Dataset again = read_log(dir + "/out.csv");
    EXPECT_TRUE(again.contains("time_s"));
    for (const auto& c : first.channels()) {
      if (c->info().attributes.contains("derived")) continue;
      const auto copy = again.at(c->name());
      EXPECT_EQ(copy->unit(), c->unit()) << c->name();
      ASSERT_EQ(copy->size(), c->size());
      for (std::size_t i = 0; i < c->size(); ++i) ASSERT_EQ((*copy)[i], (*c)[i]) << c->name();
    }
  } else {
    write_log(first, dir + "/out.vbo");
    const Dataset again = read_log(dir + "/out.vbo");
    expect_same(first, again);
    EXPECT_EQ(again.metadata().producer, first.metadata().producer);
    EXPECT_EQ(again.metadata().unknown_sections.size(), first.metadata().unknown_sections.size());
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SharedData, RoundTrip,
                         ::testing::Values("vbo/lumbrer_VB3i_IMU_CAN_Example_File.VBO",
                                           "vbo/tobi_videovbox_25IR05_RdAm_FP1_Run01_KO.vbo",
                                           "vbo/doves_racebox-lignano.vbo",
                                           "vbo/doves_racechrono-modena.vbo",
                                           "csv/killme2008_racechrono_v3_tianma_lap9.csv"),
                         [](const auto& param_info) {
                           return "File" + std::to_string(param_info.index);
                         });

TEST(VboWriter, WritesTheVboxLayoutWithDerivedChannels) {
  Dataset d = read_log(fixture("vbox_quirks.vbo"));
  mathchan::ChannelInfo info;
  info.name = "radius_b";
  info.unit = "m";
  d.add(mathchan::Channel::create(info, d.channels().front()->time_base(), {1.5, 2.25, 1e-7}));
  const std::string dir = mathchan::test::make_temp_dir();
  write_log(d, dir + "/out.vbo");
  const std::string text = slurp(dir + "/out.vbo");
  EXPECT_TRUE(text.starts_with("File created on "));
  EXPECT_THAT(text, HasSubstr("\r\n[header]\r\nsatellites\r\ntime\r\n"));
  // units only for the non-standard channels, in order, Windows-1252
  EXPECT_THAT(text, HasSubstr("[channel units]\r\n\xb0/s\r\n\xb0"
                              "C\r\ndeg\r\nm\r\n\r\n"));
  EXPECT_THAT(text, HasSubstr("[laptiming]\r\n"));
  EXPECT_THAT(text, HasSubstr("[column names]\r\nsats time lat long velocity heading YawRate "
                              "Temp Steer radius_b\r\n\r\n[data]\r\n"));
  EXPECT_THAT(text, HasSubstr("14 142619.860 3141.68909263 99.51333601 0.018 226.24 "
                              "-1.269374E-04 21.50 -0.00 1.5\r\n"));
  EXPECT_EQ(text.find("latitude_deg"), std::string::npos) << "derived standard channels stay out";
  const Dataset back = read_log(dir + "/out.vbo");
  EXPECT_EQ(back.at("radius_b")->unit(), "m");
  EXPECT_DOUBLE_EQ(back.at("radius_b")->values()[2], 1e-7);
  std::filesystem::remove_all(dir);
}

TEST(VboWriter, RefusesMissingSamplesAndMixedTimeBases) {
  Dataset d = read_log(fixture("generic_semicolon.csv"));
  const std::string dir = mathchan::test::make_temp_dir();
  try {
    write_log(d, dir + "/out.vbo");
    FAIL() << "expected an error";
  } catch (const mathchan::OutputError& e) {
    EXPECT_STREQ(e.what(),
                 "channel 'Yaw_rate' has a missing or infinite sample at t = 0.1 s; a .vbo cannot "
                 "hold it: fill the gaps or write a .csv");
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.vbo"));
  mathchan::ChannelInfo info;
  info.name = "other";
  d.add(mathchan::Channel::create(info, mathchan::TimeBase::uniform(2, 1.0), {1.0, 2.0}));
  try {
    write_log(d, dir + "/out.csv");
    FAIL() << "expected an error";
  } catch (const mathchan::OutputError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot write channels 'Elapsed_Time' and 'other' into one .csv file: they have "
                 "different time bases; resample them onto one time base first");
  }
  std::filesystem::remove_all(dir);
}

TEST(LogWriter, RefusesToOverwriteTheInput) {
  const std::string dir = mathchan::test::make_temp_dir();
  std::filesystem::copy_file(fixture("midnight.vbo"), dir + "/in.vbo");
  const Dataset d = read_log(dir + "/in.vbo");
  try {
    write_log(d, dir + "/in.vbo");
    FAIL() << "expected an error";
  } catch (const mathchan::OutputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is one of the inputs"));
  }
  EXPECT_EQ(slurp(dir + "/in.vbo"), slurp(fixture("midnight.vbo")));
  std::filesystem::remove_all(dir);
}

TEST(CsvWriter, HeaderUnitRowAndEmptyFieldsForMissingSamples) {
  const Dataset d = read_log(fixture("generic_semicolon.csv"));
  const std::string dir = mathchan::test::make_temp_dir();
  write_log(d, dir + "/out.csv");
  EXPECT_EQ(slurp(dir + "/out.csv"),
            "time_s,Elapsed_Time,Speed_GPS,Yaw_rate,note\ns,s,km/h,deg/s,-\n"
            "0,0.0,36.0,1.50,1\n0.1,0.1,37.5,,2\n0.2,0.2,39.0,-2.25,3\n");
  const Dataset back = read_log(dir + "/out.csv");
  EXPECT_TRUE(std::isnan(back.at("Yaw_rate")->values()[1]));
  EXPECT_DOUBLE_EQ(back.at("Yaw_rate")->values()[2], -2.25);
  mathchan::WriteOptions no_units;
  no_units.csv_unit_row = false;
  write_log(d, dir + "/bare.csv", no_units);
  EXPECT_TRUE(
      slurp(dir + "/bare.csv").starts_with("time_s,Elapsed_Time,Speed_GPS,Yaw_rate,note\n0,"));
  std::filesystem::remove_all(dir);
}

TEST(LogWriter, WritesEveryValueAsFmtDoesWithTheChannelsDecimals) {
  // Enough rows for the writers' two-thread path; values of every magnitude, and the cases
  // where the digit loops must hand over to fmt (near ties, |x|·10^d >= 2^40, huge, tiny).
  constexpr std::size_t kRows = 20011;
  const auto time = mathchan::TimeBase::uniform(kRows, 100.0);
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> power(-14, 16);
  const std::vector<double> special = {0.0,     -0.0,  0.0005,    -0.0005,  0.125, 2.675,
                                       1e-300,  -1e-9, 9.9999996, 99.99995, 1e15,  -1e200,
                                       4.35e-7, 1e-5,  123456.5,  0.5,      1.5,   -2.5};
  struct Column {
    std::string decimals;
    bool exponent;
    bool time;
  };
  std::vector<Column> columns = {{"3", false, true}, {"", false, false}, {"0", false, false}};
  for (int d = 1; d <= 9; ++d) columns.push_back({std::to_string(d), false, false});
  for (int d = 0; d <= 8; d += 2) columns.push_back({std::to_string(d), true, false});
  Dataset d;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    std::vector<double> values(kRows);
    for (std::size_t i = 0; i < kRows; ++i) {
      if (columns[c].time) {
        values[i] = 120000.0 + static_cast<double>(i) * 0.01;
      } else if (i < special.size()) {
        values[i] = special[i];
      } else {
        values[i] = mantissa(random) * std::pow(10.0, power(random));
      }
    }
    mathchan::ChannelInfo info;
    info.name = fmt::format("c{}", c);
    if (!columns[c].decimals.empty()) info.attributes["decimals"] = columns[c].decimals;
    if (columns[c].exponent) info.attributes["exponent"] = "1";
    if (columns[c].time) info.attributes["role"] = "time";
    d.add(mathchan::Channel::create(info, time, std::move(values)));
  }
  auto expected = [&](std::size_t c, double v) {
    const Column& col = columns[c];
    if (col.decimals.empty()) return fmt::format("{}", v);
    const int digits = std::stoi(col.decimals);
    if (col.exponent) return fmt::format("{:+.{}E}", v, digits);
    if (col.time) return fmt::format("{:0{}.{}f}", v, 7 + digits, digits);
    return fmt::format("{:.{}f}", v, digits);
  };
  const std::string dir = mathchan::test::make_temp_dir();
  write_log(d, dir + "/out.vbo");
  write_log(d, dir + "/out.csv");
  for (const bool vbo : {true, false}) {
    const auto rows = data_rows(slurp(dir + (vbo ? "/out.vbo" : "/out.csv")), vbo);
    ASSERT_EQ(rows.size(), kRows);
    const std::size_t skip = vbo ? 0 : 1;  // the CSV starts with time_s
    std::size_t differ = 0;
    for (std::size_t i = 0; i < kRows; ++i) {
      ASSERT_EQ(rows[i].size(), columns.size() + skip) << i;
      if (!vbo) {
        EXPECT_EQ(rows[i][0], fmt::format("{}", (*time)[i]));
      }
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const double v = d.channels()[c]->values()[i];
        if (rows[i][c + skip] != expected(c, v) && differ++ < 10) {
          ADD_FAILURE() << "row " << i << " column " << c << ": " << rows[i][c + skip] << " for "
                        << fmt::format("{:.17g}", v) << ", expected " << expected(c, v);
        }
      }
    }
    EXPECT_EQ(differ, 0u);
  }
  // by hand, for the cases above
  const auto first = data_rows(slurp(dir + "/out.vbo"), true);
  EXPECT_EQ(first[0][0], "120000.000");
  EXPECT_EQ(first[1][4], "-0.00");                           // -0.0, 2 decimals
  EXPECT_EQ(first[2][5], "0.001");                           // 0.0005 is a little above the tie
  EXPECT_EQ(first[8][columns.size() - 2], "+1.000000E+01");  // 9.9999996, 6 decimals
  EXPECT_EQ(first[10][3], "1000000000000000.0");             // 1e15, 1 decimal
  std::filesystem::remove_all(dir);
}
