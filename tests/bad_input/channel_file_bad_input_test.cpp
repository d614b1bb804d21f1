#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "mathchan/channel_file.hpp"
#include "mathchan/error.hpp"
#include "support/test_paths.hpp"

using mathchan::FileError;
using mathchan::parse_channel_file;

namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_channel_file(text, "set.ch");
  } catch (const FileError& e) {
    EXPECT_EQ(e.exit_code(), mathchan::ExitCode::kInput);
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

class ChannelFileIncludes : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string load_error(const std::string& path) {
    try {
      (void)mathchan::load_channel_files({path});
    } catch (const FileError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error loading " << path;
    return "";
  }
  std::string dir_;
};

constexpr const char* kIdentifierRule =
    "expected a name of letters, digits and '_' that starts with a letter";

}  // namespace

TEST(ChannelFileBadInput, MisspelledKeywordNamesTheKeywordsAllowed) {
  EXPECT_EQ(error_of("const k = 1\nchanel v = k\n"),
            "set.ch:2:1: unknown keyword 'chanel'; expected dialect, include, const, alias or "
            "channel");
}

TEST(ChannelFileBadInput, BinaryGarbageIsShownEscaped) {
  EXPECT_EQ(error_of(std::string("\x01\x02\x7f\x00zz", 6)),
            std::string("set.ch:1:1: '\\x01\\x02\\x7f\\x00zz' is not a valid keyword; ") +
                kIdentifierRule);
}

TEST(ChannelFileBadInput, NonUtf8BytesAreShownEscaped) {
  EXPECT_EQ(
      error_of("channel \xff\xfe = 1\n"),
      std::string("set.ch:1:9: '\\xff\\xfe = 1' is not a valid channel name; ") + kIdentifierRule);
}

TEST(ChannelFileBadInput, HugeGarbageLineIsCutInTheMessage) {
  EXPECT_EQ(
      error_of(std::string(1'000'000, '@')),
      "set.ch:1:1: '" + std::string(40, '@') + "...' is not a valid keyword; " + kIdentifierRule);
}

TEST(ChannelFileBadInput, HugeExpressionLineIsKeptWhole) {
  std::string sum = "1";
  for (int i = 0; i < 100'000; ++i) sum += "+1";
  const auto file = parse_channel_file("channel n = " + sum + "\n", "set.ch");
  ASSERT_EQ(file.channels.size(), 1u);
  EXPECT_EQ(file.channels[0].expression.size(), sum.size());
}

TEST(ChannelFileBadInput, TruncatedUnitPointsAtTheBracket) {
  EXPECT_EQ(error_of("channel speed[km/h"),
            "set.ch:1:14: unit without a closing ']'; expected name[unit]");
}

TEST(ChannelFileBadInput, TruncatedDefinitionMissesItsExpression) {
  EXPECT_EQ(error_of("channel x ="),
            "set.ch:1:12: missing expression; expected channel name[unit] = expression");
}

TEST(ChannelFileBadInput, DefinitionWithoutEqualsSign) {
  EXPECT_EQ(error_of("channel x speed * 2\n"),
            "set.ch:1:11: unexpected 'speed * 2'; expected channel name[unit] = expression");
}

TEST(ChannelFileBadInput, NanConstantIsRefused) {
  EXPECT_EQ(error_of("const k = nan\n"),
            "set.ch:1:11: 'nan' is not a number; expected const name[unit] = number, e.g. "
            "const dx[m] = 1.25");
}

TEST(ChannelFileBadInput, InfiniteConstantIsRefused) {
  EXPECT_EQ(error_of("\nconst k[m] = -inf\n"),
            "set.ch:2:14: '-inf' is not a number; expected const name[unit] = number, e.g. "
            "const dx[m] = 1.25");
}

TEST(ChannelFileBadInput, OverflowingConstantIsRefused) {
  EXPECT_EQ(error_of("const k = 1e999\n"),
            "set.ch:1:11: '1e999' is not a number; expected const name[unit] = number, e.g. "
            "const dx[m] = 1.25");
}

TEST(ChannelFileBadInput, UnknownUnitPointsInsideTheBrackets) {
  EXPECT_EQ(error_of("channel v[furlong] = 1\n"),
            "set.ch:1:11: unknown unit 'furlong'; expected a unit such as m, m/s, km/h, deg, "
            "deg/s, rad/s, g, s, Hz");
}

TEST(ChannelFileBadInput, IndentedLineWithoutADefinition) {
  EXPECT_EQ(error_of("  description: orphan\n"),
            "set.ch:1:3: indented line outside a definition; expected it to follow a 'channel' "
            "or 'const' line");
}

TEST(ChannelFileBadInput, DialectAfterADefinition) {
  EXPECT_EQ(error_of("channel a = 1\ndialect vbox\n"),
            "set.ch:2:1: 'dialect' after a definition; expected 'dialect' before the first "
            "const, alias or channel line");
}

TEST(ChannelFileBadInput, UnknownDialect) {
  EXPECT_EQ(error_of("dialect excel\n"),
            "set.ch:1:9: unknown dialect 'excel'; expected 'standard' or 'vbox'");
}

TEST(ChannelFileBadInput, AliasWithTrailingText) {
  EXPECT_EQ(error_of("alias YK = True_Head extra\n"),
            "set.ch:1:22: unexpected 'extra'; expected alias CODE = channel");
}

TEST(ChannelFileBadInput, EmptyAndCommentOnlyFilesDefineNothing) {
  EXPECT_TRUE(parse_channel_file("", "set.ch").channels.empty());
  EXPECT_TRUE(parse_channel_file("# nothing\r\n\r\n   \n", "set.ch").channels.empty());
}

TEST_F(ChannelFileIncludes, IncludeCycleIsNamedInFull) {
  const std::string a = write("a.ch", "include \"b.ch\"\nchannel x = 1\n");
  const std::string b = write("b.ch", "include \"a.ch\"\nchannel y = 2\n");
  const std::string ca = std::filesystem::weakly_canonical(a).string();
  const std::string cb = std::filesystem::weakly_canonical(b).string();
  EXPECT_EQ(load_error(a), "channel files include each other in a cycle: " + ca + " -> " + cb +
                               " -> " + dir_ + "/a.ch; remove one of the includes");
}

TEST_F(ChannelFileIncludes, MissingIncludeNamesTheIncludingFile) {
  const std::string a = write("a.ch", "include \"gone.ch\"\n");
  EXPECT_EQ(load_error(a), "cannot open '" + dir_ +
                               "/gone.ch': no such file or not readable "
                               "(included from '" +
                               a + "')");
}

TEST_F(ChannelFileIncludes, FolderGivenAsChannelFile) {
  EXPECT_EQ(load_error(dir_), "cannot open '" + dir_ + "': it is a folder; name a channel file");
}
