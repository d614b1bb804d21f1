#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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
