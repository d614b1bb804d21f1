#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

using mathchan::test::run_cli;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

namespace {

// A temporary plugin folder holding the example plugin and the named broken fixtures.
std::string plugin_folder(const std::vector<std::string>& fixtures) {
  const auto dir = mathchan::test::make_temp_dir();
  fs::copy_file(mathchan::test::plugin_build_dir() + "/mathchan-example.so",
                dir + "/mathchan-example.so");
  for (const auto& name : fixtures) {
    fs::copy_file(std::string(MATHCHAN_TEST_PLUGIN_DIR) + "/" + name + ".so",
                  dir + "/" + name + ".so");
  }
  return dir;
}

}  // namespace

TEST(CliPlugins, PluginDirAddsOperatorsAndWarnsAboutBrokenOnes) {
  const auto dir = plugin_folder({"wrong_abi", "throwing", "duplicate"});
  const auto r = run_cli({"--plugin-dir", dir, "operators"});
  fs::remove_all(dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("example_scale"));
  EXPECT_THAT(r.out, HasSubstr("[" + dir + "/mathchan-example.so]"));
  EXPECT_THAT(r.out, Not(HasSubstr("half_registered")));
  EXPECT_THAT(r.err, HasSubstr("mathchan: warning: plugin '" + dir +
                               "/wrong_abi.so' was built for ABI version 9999"));
  EXPECT_THAT(r.err, HasSubstr("throwing.so' failed to register its operators"));
  EXPECT_THAT(r.err, HasSubstr("duplicate.so' registers operator 'derivative'"));
}

TEST(CliPlugins, PluginPathFromEnvironmentLoadsAfterPluginDir) {
  const auto first = plugin_folder({});
  const auto second = plugin_folder({});
  const auto r = run_cli({"--plugin-dir", first, "operators"}, {"MATHCHAN_PLUGIN_PATH=" + second});
  fs::remove_all(first);
  fs::remove_all(second);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("[" + first + "/mathchan-example.so]"));
  EXPECT_THAT(r.err, HasSubstr("plugin '" + second +
                               "/mathchan-example.so' registers operator 'example_scale', which "
                               "is already registered"));
}

TEST(CliPlugins, MissingPluginDirIsAWarningNotAnError) {
  const auto r = run_cli({"--plugin-dir", "/nonexistent-plugin-folder", "operators"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("derivative"));
  EXPECT_THAT(r.err, HasSubstr("plugin folder '/nonexistent-plugin-folder' does not exist"));
}
