#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/channel.hpp"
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
std::string example_module() { return mathchan::test::plugin_build_dir() + "/mathchan-example.so"; }
std::string fixture(const std::string& name) {
  return std::string(MATHCHAN_TEST_PLUGIN_DIR) + "/" + name + ".so";
}

// The message load_plugin throws for `path`, or "" when it loads.
std::string load_error(const std::string& path, Registry& registry) {
  try {
    mathchan::load_plugin(path, registry);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PluginLoader, LoadsOutOfTreeExamplePluginAndCallsItsOperator) {
  Registry registry;
  mathchan::load_plugin(example_module(), registry);
  ASSERT_TRUE(registry.contains("example_scale"));
  EXPECT_EQ(registry.find("example_scale")->origin, example_module());
  mathchan::ChannelInfo info;
  info.name = "x";
  info.unit = "m";
  const auto x =
      mathchan::Channel::create(info, mathchan::TimeBase::uniform(3, 10.0), {1.0, 2.0, -4.0});
  const auto y =
      registry.call("example_scale", {x}, {{"factor", 3.0}, {"offset", 0.5}}).channels.at(0);
  EXPECT_THAT(y->values(), ::testing::ElementsAre(3.5, 6.5, -11.5));
  EXPECT_EQ(y->unit(), "m");
  EXPECT_TRUE(y->aligned_with(*x));
}

TEST(PluginLoader, WrongAbiVersionIsRefusedWithTheVersions) {
  Registry registry;
  EXPECT_THAT(load_error(fixture("wrong_abi"), registry),
              HasSubstr("wrong_abi.so' was built for ABI version 9999, this mathchan has version " +
                        std::to_string(mathchan::kPluginAbiVersion) +
                        "; rebuild the plugin against this mathchan"));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, MissingRegisterSymbolIsRefused) {
  Registry registry;
  EXPECT_THAT(load_error(fixture("missing_symbol"), registry),
              HasSubstr("missing_symbol.so' does not export 'mathchan_plugin_register'; build it "
                        "with MATHCHAN_DEFINE_PLUGIN"));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, ThrowingRegisterAddsNothingAndQuotesTheReason) {
  Registry registry;
  EXPECT_THAT(load_error(fixture("throwing"), registry),
              HasSubstr("throwing.so' failed to register its operators: calibration table "
                        "'gains.csv' not found; none of them was loaded"));
  EXPECT_FALSE(registry.contains("half_registered"));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, NonStandardExceptionFromRegisterIsAPluginError) {
  Registry registry;
  EXPECT_THAT(load_error(fixture("non_standard_throw"), registry),
              HasSubstr("threw an exception that is not a std::exception"));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, NameClashWithBuiltInIsRefusedAndBuiltInKept) {
  Registry registry;
  mathchan::load_plugin(signal_module(), registry);
  const auto before = registry.size();
  EXPECT_THAT(load_error(fixture("duplicate"), registry),
              HasSubstr("duplicate.so' registers operator 'derivative', which is already "
                        "registered; rename it in the plugin"));
  EXPECT_EQ(registry.size(), before);
  EXPECT_EQ(registry.find("derivative")->origin, signal_module());
}

TEST(PluginLoader, FolderWithEveryKindOfBrokenPluginWarnsForEachAndLoadsTheRest) {
  const auto dir = mathchan::test::make_temp_dir();
  fs::copy_file(signal_module(), dir + "/0-signal.so");
  for (const char* name :
       {"wrong_abi", "missing_symbol", "throwing", "duplicate", "non_standard_throw"}) {
    fs::copy_file(fixture(name), dir + "/" + name + ".so");
  }
  fs::copy_file(example_module(), dir + "/example.so");
  Registry registry;
  const auto warnings = mathchan::load_plugin_directory(dir, registry);
  fs::remove_all(dir);
  ASSERT_THAT(warnings, SizeIs(5));
  EXPECT_THAT(warnings[0], HasSubstr("duplicate.so' registers operator 'derivative'"));
  EXPECT_THAT(warnings[1], HasSubstr("missing_symbol.so' does not export"));
  EXPECT_THAT(warnings[2], HasSubstr("non_standard_throw.so' failed to register"));
  EXPECT_THAT(warnings[3], HasSubstr("throwing.so' failed to register"));
  EXPECT_THAT(warnings[4], HasSubstr("wrong_abi.so' was built for ABI version 9999"));
  EXPECT_TRUE(registry.contains("derivative"));
  EXPECT_TRUE(registry.contains("example_scale"));
  EXPECT_FALSE(registry.contains("half_registered"));
}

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
    // The first clashing name in alphabetical order is reported.
    EXPECT_THAT(e.what(), HasSubstr("registers operator '" + registry.names().front() +
                                    "', which is already registered"));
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
