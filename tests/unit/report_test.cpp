#include "mathchan/report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "support/browser_check.hpp"
#include "support/image_check.hpp"
#include "support/test_paths.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::Dataset;
using mathchan::TimeBase;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

Dataset sample_log() {
  mathchan::FileMetadata meta;
  meta.source_path = "run01.vbo";
  meta.format = "vbo";
  meta.producer = "vbox";
  meta.comments = {"Log rate (Hz) : 100.00"};
  Dataset d(meta);
  const auto t = TimeBase::uniform(1001, 100.0);
  std::vector<double> speed;
  std::vector<double> yaw;
  std::vector<double> sats;
  for (std::size_t i = 0; i < t->size(); ++i) {
    const double s = (*t)[i];
    speed.push_back(50.0 + 10.0 * std::sin(s));
    yaw.push_back(s > 6.0 && s < 6.5 ? std::numeric_limits<double>::quiet_NaN() : 5.0 * s);
    sats.push_back(s > 8.0 && s < 8.2 ? 0.0 : 9.0);
  }
  d.add(Channel::create(ChannelInfo{"velocity", "km/h", "", {}, "", {}}, t, speed));
  d.add(Channel::create(ChannelInfo{"yaw_rate", "deg/s", "", {}, "", {}}, t, yaw));
  d.add(Channel::create(ChannelInfo{"sats_count", "count", "", {}, "", {}}, t, sats));
  return d;
}

// The Measure statistics computed directly from the samples (population sigma).
mathchan::MeasureRow direct_measure(const Channel& c, double from, double to) {
  mathchan::MeasureRow r;
  r.channel = c.name();
  r.unit = c.unit();
  const auto& t = *c.time_base();
  std::vector<double> v;
  double t0 = 0.0;
  double t1 = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (t[i] < from || t[i] > to || !std::isfinite(c[i])) continue;
    if (v.empty()) t0 = t[i];
    t1 = t[i];
    v.push_back(c[i]);
  }
  r.count = v.size();
  if (v.empty()) return r;
  r.start = v.front();
  r.end = v.back();
  r.difference = r.end - r.start;
  r.maximum = *std::max_element(v.begin(), v.end());
  r.minimum = *std::min_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  r.average = sum / static_cast<double>(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - r.average) * (x - r.average);
  r.sigma = std::sqrt(sq / static_cast<double>(v.size()));
  r.duration = t1 - t0;
  return r;
}

mathchan::ReportContent sample_report(const Dataset& log) {
  mathchan::ReportContent content;
  content.title = "Steady circle, run 1";
  mathchan::ReportLog section;
  section.name = "run01.vbo";
  section.dataset = &log;
  section.window_from = 1.0;
  section.window_to = 9.0;
  for (const auto& c : log.channels()) section.measure.push_back(direct_measure(*c, 1.0, 9.0));
  section.checks = {{"radius growth", true, "0.55 m", "<= 0.7 m", ""},
                    {"speed held", false, "26.4 km/h", "25 +- 1 km/h", "too fast"}};
  section.verdict = "FAIL";
  content.logs.push_back(section);
  content.provenance = {{"log", "run01.vbo", mathchan::sha256_hex("log bytes")}};
  return content;
}

}  // namespace

TEST(Sha256, MatchesTheStandardTestVector) {
  EXPECT_EQ(mathchan::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(mathchan::sha256_hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, OfAMissingFileIsAFileError) {
  try {
    (void)mathchan::sha256_of_file("/nonexistent/run.vbo");
    FAIL() << "expected a file error";
  } catch (const mathchan::FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'/nonexistent/run.vbo'"));
  }
}

TEST(ReportHtml, IsOneFileWithTheLibraryAndDataInlined) {
  const Dataset log = sample_log();
  const std::string html = mathchan::render_report_html(sample_report(log));
  EXPECT_THAT(html, HasSubstr("<!DOCTYPE html>"));
  EXPECT_THAT(html, HasSubstr("uPlot"));
  EXPECT_THAT(html, HasSubstr("id=\"mathchan-data\""));
  EXPECT_THAT(html, Not(HasSubstr("<script src")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
}

TEST(ReportHtml, DataCannotCloseTheScriptElement) {
  Dataset log = sample_log();
  log.metadata().comments.push_back("note : </script><b>x</b>");
  const std::string html = mathchan::render_report_html(sample_report(log));
  EXPECT_THAT(html, Not(HasSubstr("</script><b>")));
}

TEST(ReportHtml, UnknownPlotChannelNamesTheNearest) {
  const Dataset log = sample_log();
  auto content = sample_report(log);
  content.logs[0].plot_channels = {"velocty"};
  try {
    (void)mathchan::render_report_html(content);
    FAIL() << "expected an error";
  } catch (const mathchan::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("velocity"));
  }
}

TEST(ReportBrowser, LoadsOfflineDrawsPlotsAndRecomputesTheMeasureTable) {
  const Dataset log = sample_log();
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string path = dir + "/report.html";
  mathchan::write_report(sample_report(log), path);
  const auto seen = mathchan::test::check_report_in_browser(path, dir + "/shot.png", 2.0, 4.5);

  EXPECT_EQ(seen.at("consoleErrors").size(), 0u) << seen.at("consoleErrors").dump();
  EXPECT_EQ(seen.at("pageErrors").size(), 0u) << seen.at("pageErrors").dump();
  EXPECT_EQ(seen.at("requests").size(), 0u) << seen.at("requests").dump();
  EXPECT_EQ(seen.at("title"), "Steady circle, run 1");
  // One chart per unit: km/h, deg/s, count.
  EXPECT_EQ(seen.at("logs").at(0).at("plots"), 3);
  ASSERT_GE(seen.at("canvases").get<int>(), 3);
  for (const auto& inked : seen.at("inkedPixels")) EXPECT_GT(inked.get<int>(), 1000);
  EXPECT_EQ(seen.at("verdicts"), nlohmann::json::array({"FAIL"}));
  EXPECT_EQ(seen.at("checkResults"), nlohmann::json::array({"PASS", "FAIL"}));
  EXPECT_EQ(seen.at("hashes").at(0), mathchan::sha256_hex("log bytes"));
  EXPECT_THAT(seen.at("text").get<std::string>(), HasSubstr("GPS quality"));
  EXPECT_THAT(seen.at("text").get<std::string>(), HasSubstr("mathchan engine"));

  // The initial table is the engine's; after selecting 2..4.5 s the page computes its own, which
  // must agree with a direct computation from the samples.
  EXPECT_EQ(seen.at("logs").at(0).at("source"), "mathchan engine");
  const auto& selected = seen.at("selected");
  EXPECT_EQ(selected.at("source"), "this page");
  EXPECT_EQ(selected.at("tableRows"), 3);
  const auto& rows = selected.at("measure");
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto expected = direct_measure(*log.channels()[i], 2.0, 4.5);
    const auto& row = rows[i];
    EXPECT_EQ(row.at("channel"), expected.channel);
    EXPECT_EQ(row.at("count").get<std::size_t>(), expected.count);
    EXPECT_NEAR(row.at("start").get<double>(), expected.start, 1e-12);
    EXPECT_NEAR(row.at("end").get<double>(), expected.end, 1e-12);
    EXPECT_NEAR(row.at("maximum").get<double>(), expected.maximum, 1e-12);
    EXPECT_NEAR(row.at("minimum").get<double>(), expected.minimum, 1e-12);
    EXPECT_NEAR(row.at("average").get<double>(), expected.average, 1e-9);
    EXPECT_NEAR(row.at("sigma").get<double>(), expected.sigma, 1e-9);
    EXPECT_NEAR(row.at("duration").get<double>(), expected.duration, 1e-12);
  }

  const auto shot = mathchan::test::inspect_png(dir + "/shot.png");
  ASSERT_TRUE(shot.valid) << shot.error;
  EXPECT_EQ(shot.width, 1280);
  EXPECT_GT(shot.ink, 0.02);
}
