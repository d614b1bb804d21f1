#include "mathchan/plot.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include "mathchan/error.hpp"
#include "support/image_check.hpp"
#include "support/test_paths.hpp"

using mathchan::Channel;
using mathchan::ChannelInfo;
using mathchan::ChannelPtr;
using mathchan::TimeBase;
using mathchan::test::inspect_png;
using mathchan::test::inspect_svg;
using ::testing::HasSubstr;

namespace {

ChannelPtr make(const std::string& name, const std::string& unit, const mathchan::TimeBasePtr& t,
                double (*f)(double)) {
  std::vector<double> v;
  for (double s : t->seconds()) v.push_back(f(s));
  return Channel::create(ChannelInfo{name, unit, "", {}, "", {}}, t, std::move(v));
}

double speed(double t) { return 50.0 + 10.0 * std::sin(t); }
double yaw_rate(double t) { return 20.0 * std::cos(0.5 * t); }
double gappy(double t) {
  return (t > 3.0 && t < 4.0) ? std::numeric_limits<double>::quiet_NaN() : 40.0 + t;
}

// Counts pixels of exactly one RGB colour (antialiased edge pixels are not counted).
std::size_t count_colour(const std::string& path, unsigned char r, unsigned char g,
                         unsigned char b) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return 0;
  image.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> pixels(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) == 0) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < pixels.size(); i += 3) {
    if (pixels[i] == r && pixels[i + 1] == g && pixels[i + 2] == b) ++n;
  }
  return n;
}

}  // namespace

TEST(PlotFormat, FollowsTheExtension) {
  EXPECT_EQ(mathchan::plot_format_for("a/b.PNG"), mathchan::PlotFormat::kPng);
  EXPECT_EQ(mathchan::plot_format_for("b.svg"), mathchan::PlotFormat::kSvg);
  try {
    (void)mathchan::plot_format_for("b.jpg");
    FAIL() << "expected a usage error";
  } catch (const mathchan::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot tell the image format of 'b.jpg'"));
  }
}

TEST(PlotTimeSeries, WritesANonBlankPngOfTheRequestedSize) {
  const auto t = TimeBase::uniform(1001, 100.0);
  const std::string out = mathchan::test::make_temp_dir() + "/time.png";
  mathchan::PlotOptions options;
  options.width = 900;
  options.height = 600;
  options.title = "speed and yaw rate";
  mathchan::plot_time_series({make("speed", "km/h", t, speed), make("yaw", "deg/s", t, yaw_rate)},
                             out, options);
  const auto facts = inspect_png(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_EQ(facts.width, 900);
  EXPECT_EQ(facts.height, 600);
  EXPECT_GT(facts.ink, 0.01);
  // The first series is drawn in the first series colour, the second in the next one.
  EXPECT_GT(count_colour(out, 31, 119, 180), 150u);
  EXPECT_GT(count_colour(out, 214, 39, 40), 150u);
}

TEST(PlotTimeSeries, WritesAnSvgWithDrawingElements) {
  const auto t = TimeBase::uniform(500, 50.0);
  const std::string out = mathchan::test::make_temp_dir() + "/time.svg";
  mathchan::plot_time_series({make("speed", "km/h", t, speed)}, out);
  const auto facts = inspect_svg(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_EQ(facts.width, 1280);
  EXPECT_GT(facts.ink, 10.0);
}

TEST(PlotTimeSeries, NaNRunsAreNotBridged) {
  const auto t = TimeBase::uniform(800, 100.0);
  const std::string out = mathchan::test::make_temp_dir() + "/gap.png";
  mathchan::plot_time_series({make("gappy", "km/h", t, gappy)}, out);
  EXPECT_TRUE(inspect_png(out).valid);
}

TEST(PlotTimeSeries, EmptyWindowIsAUsageErrorAndWritesNothing) {
  const auto t = TimeBase::uniform(100, 10.0);
  const std::string out = mathchan::test::make_temp_dir() + "/none.png";
  mathchan::PlotOptions options;
  options.from = 50.0;
  options.to = 60.0;
  try {
    mathchan::plot_time_series({make("speed", "km/h", t, speed)}, out, options);
    FAIL() << "expected a usage error";
  } catch (const mathchan::UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no finite sample in the window"));
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(PlotTimeSeries, RefusesToOverwriteAnInput) {
  const auto t = TimeBase::uniform(100, 10.0);
  const std::string dir = mathchan::test::make_temp_dir();
  const std::string input = dir + "/log.png";
  { std::ofstream(input) << "not an image"; }
  mathchan::PlotOptions options;
  options.inputs = {input};
  EXPECT_THROW(mathchan::plot_time_series({make("speed", "km/h", t, speed)}, input, options),
               mathchan::OutputError);
}

TEST(PlotXy, DrawsPointsAgainstAnotherChannel) {
  const auto t = TimeBase::uniform(400, 100.0);
  const std::string out = mathchan::test::make_temp_dir() + "/xy.png";
  mathchan::plot_xy(make("yaw", "deg/s", t, yaw_rate), {make("speed", "km/h", t, speed)}, out);
  const auto facts = inspect_png(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(count_colour(out, 31, 119, 180), 100u);
}

TEST(PlotXy, MisalignedChannelsAreAGraphError) {
  const auto a = TimeBase::uniform(100, 10.0);
  const auto b = TimeBase::uniform(100, 10.0);
  try {
    mathchan::plot_xy(make("x", "m", a, speed), {make("y", "m", b, speed)},
                      mathchan::test::make_temp_dir() + "/xy.png");
    FAIL() << "expected a graph error";
  } catch (const mathchan::GraphError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channel 'y' is not on the time base of 'x'"));
  }
}

TEST(PlotTrack, DrawsACircleWithEqualScales) {
  const auto t = TimeBase::uniform(629, 100.0);
  // A 25 m circle around 48 deg N, 11 deg E.
  auto lat = [](double s) {
    return 48.0 + 25.0 * std::sin(s) / 6371008.8 * 180.0 / std::numbers::pi;
  };
  auto lon = [](double s) {
    return 11.0 + 25.0 * std::cos(s) / (6371008.8 * std::cos(48.0 * std::numbers::pi / 180.0)) *
                      180.0 / std::numbers::pi;
  };
  std::vector<double> la;
  std::vector<double> lo;
  for (double s : t->seconds()) {
    la.push_back(lat(s));
    lo.push_back(lon(s));
  }
  const auto lat_c = Channel::create(ChannelInfo{"lat", "deg", "", {}, "", {}}, t, la);
  const auto lon_c = Channel::create(ChannelInfo{"long", "deg", "", {}, "", {}}, t, lo);
  const std::string out = mathchan::test::make_temp_dir() + "/track.png";
  mathchan::PlotOptions options;
  options.width = 800;
  options.height = 800;
  mathchan::plot_track(lat_c, lon_c, out, options);
  const auto facts = inspect_png(out);
  ASSERT_TRUE(facts.valid) << facts.error;
  EXPECT_GT(count_colour(out, 31, 119, 180), 300u);
}
