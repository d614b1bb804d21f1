#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "support/test_paths.hpp"

using mathchan::ExitCode;
using mathchan::ScriptOptions;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// Escape attempts the sandbox tests of the Lua embedding do not already cover.
class SandboxEscape : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string path = dir_ + "/x.lua";
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::string printed(const std::string& text, ScriptOptions options = {}) {
    std::string out;
    options.print = [&](const std::string& line) { out += line + "\n"; };
    (void)mathchan::run_script(write(text), registry_, options);
    return out;
  }

  std::string failure(const std::string& text, ScriptOptions options = small_limits()) {
    try {
      (void)mathchan::run_script(write(text), registry_, options);
    } catch (const mathchan::Error& e) {
      EXPECT_EQ(e.exit_code(), ExitCode::kScript) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "the script ran without an error";
    return "";
  }

  static ScriptOptions small_limits() {
    ScriptOptions options;
    options.limits.max_instructions = 1'000'000;
    options.limits.max_memory_bytes = 8u << 20;
    return options;
  }

  std::string dir_;
  mathchan::Registry registry_;
};

}  // namespace

TEST_F(SandboxEscape, CoroutinesToDodgeTheBudgetAreNotAvailable) {
  EXPECT_THAT(failure("local co = coroutine.wrap(function() while true do end end)\nco()\n"),
              StartsWith("scripts/x.lua:1: attempt to index a nil value (global 'coroutine')"));
}

TEST_F(SandboxEscape, HugeStringRepStopsAtTheMemoryLimit) {
  EXPECT_THAT(failure("local s = ('x'):rep(1 << 28)\n"),
              HasSubstr("the script exceeded its memory limit of 8 MiB"));
}

TEST_F(SandboxEscape, HugeTableConcatStopsAtTheMemoryLimit) {
  EXPECT_THAT(failure("local t = {}\nfor i = 1, 64 do t[i] = ('y'):rep(1 << 20) end\n"
                      "local s = table.concat(t)\n"),
              HasSubstr("the script exceeded its memory limit of 8 MiB"));
}

TEST_F(SandboxEscape, DeepRecursionIsAStackOverflowError) {
  EXPECT_THAT(failure("local function f(n) return 1 + f(n + 1) end\nf(1)\n", ScriptOptions{}),
              StartsWith("scripts/x.lua:1: stack overflow"));
}

TEST_F(SandboxEscape, LoaderFunctionsCannotBeReachedThroughTheGlobals) {
  EXPECT_EQ(printed("print(rawget(_G, 'load'), _ENV.loadstring, _G.dofile, rawget(_ENV, 'require'),"
                    " getmetatable(_G), string.load)"),
            "nil\tnil\tnil\tnil\tnil\tnil\n");
}

TEST_F(SandboxEscape, StringMetatableCannotBeReplaced) {
  EXPECT_THAT(failure("setmetatable('', {__index = {}})\n"),
              StartsWith("scripts/x.lua:1: bad argument #1 to 'setmetatable' (table expected, got "
                         "string)"));
}

TEST_F(SandboxEscape, PatchedStringMetatableOnlyAffectsTheScript) {
  EXPECT_EQ(printed("getmetatable('').__index = {upper = function() return 'patched' end}\n"
                    "print(('a'):upper())\n"),
            "patched\n");
  EXPECT_EQ(printed("print(('a'):upper())\n"), "A\n");
}

TEST_F(SandboxEscape, HugeFormatWidthIsRefused) {
  EXPECT_THAT(failure("print(string.format('%99999d', 1))\n"),
              StartsWith("scripts/x.lua:1: bad argument #1 to 'format' (invalid conversion"));
}

TEST_F(SandboxEscape, BinaryChunkHiddenBehindAShebangIsRefused) {
  EXPECT_THAT(failure(std::string("#!/usr/bin/env lua\n\x1bLua\x54\x00", 25)),
              HasSubstr("precompiled (binary) chunks are refused"));
}
