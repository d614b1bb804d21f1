#include "mathchan/channel_file.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "support/test_paths.hpp"

using mathchan::Dialect;
using mathchan::FileError;
using mathchan::parse_channel_file;
using ::testing::HasSubstr;

namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_channel_file(text, "set.ch");
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(ChannelFile, ParsesEveryKindOfLine) {
  const auto file = parse_channel_file(
      "# radius of turn\n"
      "dialect vbox\n"
      "include \"common.ch\"\n"
      "\n"
      "const dx[m] = 1.25   # forward of the antenna\n"
      "  description: point of interest, forward\n"
      "const c = +3.99\n"
      "alias YK = True_Head\n"
      "channel radius_b[m] = ((C*0.2777)/(YQ*0.0174))\n"
      "  description: radius at the antenna,\n"
      "  description: clockwise runs only\n"
      "  convention: iso8855\n",
      "dir/set.ch");
  EXPECT_EQ(file.dialect, Dialect::kVbox);
  ASSERT_EQ(file.includes.size(), 1u);
  EXPECT_EQ(file.includes[0], "dir/common.ch");
  ASSERT_EQ(file.constants.size(), 2u);
  EXPECT_EQ(file.constants[0].name, "dx");
  EXPECT_EQ(file.constants[0].unit, "m");
  EXPECT_EQ(file.constants[0].value, 1.25);
  EXPECT_EQ(file.constants[0].description, "point of interest, forward");
  EXPECT_EQ(file.constants[1].value, 3.99);
  ASSERT_EQ(file.aliases.size(), 1u);
  EXPECT_EQ(file.aliases[0].alias, "YK");
  EXPECT_EQ(file.aliases[0].channel, "True_Head");
  ASSERT_EQ(file.channels.size(), 1u);
  const auto& ch = file.channels[0];
  EXPECT_EQ(ch.name, "radius_b");
  EXPECT_EQ(ch.unit, "m");
  EXPECT_EQ(ch.expression, "((C*0.2777)/(YQ*0.0174))");
  EXPECT_EQ(ch.description, "radius at the antenna, clockwise runs only");
  EXPECT_EQ(ch.convention, mathchan::SignConvention::kIso8855);
  EXPECT_EQ(ch.dialect, Dialect::kVbox);
  EXPECT_EQ(ch.where.str(), "dir/set.ch:9:1");
  EXPECT_EQ(ch.expression_at.str(), "dir/set.ch:9:23");
}

TEST(ChannelFile, CrlfAndMissingFinalNewlineAreFine) {
  const auto file = parse_channel_file("channel a = b + 1\r\nchannel c = a * 2", "set.ch");
  ASSERT_EQ(file.channels.size(), 2u);
  EXPECT_EQ(file.channels[0].expression, "b + 1");
  EXPECT_EQ(file.channels[1].expression, "a * 2");
}

TEST(ChannelFile, ErrorsPointAtLineAndColumn) {
  EXPECT_THAT(error_of("chanel a = b\n"), HasSubstr("set.ch:1:1: unknown keyword 'chanel'"));
  EXPECT_THAT(error_of("\nconst dx[m] = 1,5\n"),
              HasSubstr("set.ch:2:15: '1,5' is not a number; expected const name[unit] = number"));
  EXPECT_THAT(error_of("channel a b\n"), HasSubstr("set.ch:1:11: unexpected 'b'"));
  EXPECT_THAT(error_of("channel a[furlong/s] = b\n"),
              HasSubstr("set.ch:1:11: unknown unit 'furlong/s'"));
  EXPECT_THAT(error_of("channel a =\n"), HasSubstr("set.ch:1:12: missing expression"));
  EXPECT_THAT(error_of("  description: x\n"),
              HasSubstr("set.ch:1:3: indented line outside a definition"));
  EXPECT_THAT(error_of("channel a = b\n  colour: red\n"),
              HasSubstr("set.ch:2:3: unknown key 'colour'"));
  EXPECT_THAT(error_of("channel a = b\ndialect vbox\n"),
              HasSubstr("set.ch:2:1: 'dialect' after a definition"));
  EXPECT_THAT(error_of("dialect excel\n"), HasSubstr("set.ch:1:9: unknown dialect 'excel'"));
  EXPECT_THAT(error_of("channel 2a = b\n"),
              HasSubstr("set.ch:1:9: '2a = b' is not a valid channel name"));
}

TEST(ChannelFile, LoadsIncludesFirstAndOnce) {
  const std::string dir = mathchan::test::make_temp_dir();
  write(dir + "/common.ch", "const k = 2\n");
  write(dir + "/a.ch", "include common.ch\nchannel a = x * k\n");
  write(dir + "/b.ch", "include \"common.ch\"\ninclude a.ch\nchannel b = a + k\n");
  const auto files = mathchan::load_channel_files({dir + "/b.ch"});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].constants.size(), 1u);
  EXPECT_EQ(files[1].channels.at(0).name, "a");
  EXPECT_EQ(files[2].channels.at(0).name, "b");
}

TEST(ChannelFile, IncludeCycleAndMissingFileAreErrors) {
  const std::string dir = mathchan::test::make_temp_dir();
  write(dir + "/a.ch", "include b.ch\n");
  write(dir + "/b.ch", "include a.ch\n");
  write(dir + "/c.ch", "include nowhere.ch\n");
  try {
    (void)mathchan::load_channel_files({dir + "/a.ch"});
    ADD_FAILURE() << "no error";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("include each other in a cycle"));
  }
  try {
    (void)mathchan::load_channel_files({dir + "/c.ch"});
    ADD_FAILURE() << "no error";
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nowhere.ch"));
    EXPECT_THAT(e.what(), HasSubstr("(included from"));
  }
}
