#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/plugin.hpp"
#include "support/test_paths.hpp"

using mathchan::PluginError;
using mathchan::Registry;
using ::testing::HasSubstr;
using ::testing::SizeIs;
namespace fs = std::filesystem;

namespace {
std::string signal_module() { return mathchan::test::plugin_build_dir() + "/mathchan-signal.so"; }
}  // namespace

TEST(PluginLoader, LoadsSignalGroupModule) {
  Registry registry;
  mathchan::load_plugin(signal_module(), registry);
  ASSERT_TRUE(registry.contains("derivative"));
  EXPECT_EQ(registry.find("derivative")->origin, signal_module());
}

TEST(PluginLoader, DuplicateOperatorLeavesRegistryUnchanged) {
  Registry registry;
  mathchan::load_plugin(signal_module(), registry);
  const auto before = registry.size();
  try {
    mathchan::load_plugin(signal_module(), registry);
    FAIL() << "expected an error";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("registers operator 'derivative', which is already registered"));
  }
  EXPECT_EQ(registry.size(), before);
}

TEST(PluginLoader, MissingFileNamesThePath) {
  Registry registry;
  try {
    mathchan::load_plugin("/nonexistent/p.so", registry);
    FAIL() << "expected an error";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot load plugin '/nonexistent/p.so'"));
  }
}

TEST(PluginLoader, BrokenFileInFolderIsAWarningAndTheRestLoads) {
  const auto dir = mathchan::test::make_temp_dir();
  std::ofstream(dir + "/0-broken.so") << "not an ELF file";
  fs::copy_file(signal_module(), dir + "/1-signal.so");
  Registry registry;
  const auto warnings = mathchan::load_plugin_directory(dir, registry);
  ASSERT_THAT(warnings, SizeIs(1));
  EXPECT_THAT(warnings[0], HasSubstr("0-broken.so"));
  EXPECT_TRUE(registry.contains("derivative"));
  fs::remove_all(dir);
}

TEST(PluginLoader, MissingFolderIsAWarning) {
  Registry registry;
  const auto warnings = mathchan::load_plugin_directory("/nonexistent-plugins", registry);
  ASSERT_THAT(warnings, SizeIs(1));
  EXPECT_THAT(warnings[0], HasSubstr("'/nonexistent-plugins' does not exist"));
}
