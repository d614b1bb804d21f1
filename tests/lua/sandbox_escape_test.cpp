#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/channel.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "support/test_paths.hpp"

using mathchan::Channel;
using mathchan::ExitCode;
using mathchan::ScriptOptions;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// Escape attempts the sandbox tests of the Lua embedding do not already cover.
class SandboxEscape : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "x.lua") {
    const std::string path = dir_ + "/" + name;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Options with one log of a channel x = 0, 1, 2 and the channel file `channels` as an input.
  ScriptOptions with_channel_file(const std::string& channels) {
    ScriptOptions options = small_limits();
    options.logs = {write("stand-in\n", "run.vbo")};
    options.open_log = [](const std::string& path) {
      mathchan::FileMetadata meta;
      meta.source_path = path;
      mathchan::Dataset log(meta);
      log.add(Channel::create({.name = "x",
                               .unit = "m",
                               .original_name = "",
                               .convention = {},
                               .description = "",
                               .attributes = {}},
                              mathchan::TimeBase::uniform(3, 1.0), {0.0, 1.0, 2.0}));
      return log;
    };
    options.set = {{"channels", channels}};
    return options;
  }

  static constexpr const char* kLoadChannels =
      "local p = mathchan.params{{name = 'channels', type = 'input'}}\n"
      "local defs = mathchan.open(1):load_channels(p.channels)\n"
      "print(defs.y[3])\n";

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
              StartsWith("scripts/x.lua:1: invalid conversion specification: '%99999d'"));
}

TEST_F(SandboxEscape, BinaryChunkHiddenBehindAShebangIsRefused) {
  EXPECT_THAT(failure(std::string("#!/usr/bin/env lua\n\x1bLua\x54\x00", 25)),
              HasSubstr("precompiled (binary) chunks are refused"));
}

TEST_F(SandboxEscape, FinalizerThatNeverEndsIsRefused) {
  // Lua runs finalizers with the count hook off: this one would hang the end of the run.
  EXPECT_THAT(failure("setmetatable({}, {__gc = function() while true do end end})\n"
                      "print('done')\n"),
              StartsWith("scripts/x.lua:1: finalizers ('__gc' in a metatable) are not available "
                         "to scripts; release resources explicitly or with a to-be-closed "
                         "variable ('local x <close> = ...')"));
}

TEST_F(SandboxEscape, PlaceholderFinalizerIsRefused) {
  // A __gc field of any value marks the object; the function could be put in later.
  EXPECT_THAT(failure("local mt = {__gc = false}\nsetmetatable({}, mt)\n"
                      "mt.__gc = function() while true do end end\n"),
              StartsWith("scripts/x.lua:2: finalizers ('__gc' in a metatable) are not available"));
}

TEST_F(SandboxEscape, FinalizerAddedAfterSetmetatableNeverRuns) {
  EXPECT_EQ(printed("local mt = {}\nlocal t = setmetatable({}, mt)\n"
                    "mt.__gc = function() while true do end end\nt = nil\nprint('done')\n",
                    small_limits()),
            "done\n");
}

TEST_F(SandboxEscape, EndlessToBeClosedHandlerStopsAtTheBudget) {
  EXPECT_THAT(failure("do\n  local x <close> = setmetatable({}, {__close = function()\n"
                      "    while true do end\n  end})\nend\n"),
              StartsWith("scripts/x.lua:3: the script exceeded its instruction budget of "
                         "1000000 instructions"));
}

TEST_F(SandboxEscape, EndlessMessageHandlerStopsAtTheBudget) {
  EXPECT_THAT(failure("xpcall(error, function() while true do end end)\nprint('after')\n"),
              HasSubstr("the script exceeded its instruction budget of 1000000 instructions"));
}

TEST_F(SandboxEscape, MessageHandlerCannotCatchTheBudgetError) {
  // Lua calls the handler of an error the count hook raised with hooks still off.
  EXPECT_THAT(failure("xpcall(function() while true do end end,\n"
                      "       function() while true do end end)\n"),
              StartsWith("scripts/x.lua:2: the script exceeded its instruction budget of "
                         "1000000 instructions"));
}

TEST_F(SandboxEscape, MessageHandlersStillSeeOrdinaryErrors) {
  EXPECT_EQ(printed("print(xpcall(error, function(m) return 'handled ' .. m end, 'x', 0))\n",
                    small_limits()),
            "false\thandled x\n");
}

TEST_F(SandboxEscape, BacktrackingPatternIsRefusedBeforeItRuns) {
  // Lua's matcher would try about 5000^4 ways before failing, all inside one C call.
  EXPECT_THAT(failure("local s = ('a'):rep(5000)\nprint(s:find('a-a-a-a-b'))\n"),
              AllOf(StartsWith("scripts/x.lua:2: string.find with the pattern 'a-a-a-a-b' on a "
                               "text of 5000 bytes could take up to 3.13e+19 steps, more than "
                               "the "),
                    HasSubstr(" left of the script's instruction budget; use a simpler pattern "
                              "(fewer '*', '+', '-', '?', '%b' and back-references) or a shorter "
                              "text, or raise the budget with --max-instructions")));
}

TEST_F(SandboxEscape, EveryPatternFunctionIsBounded) {
  EXPECT_EQ(printed("local s = ('a'):rep(5000)\n"
                    "for _, call in ipairs{\n"
                    "  function() return s:find('.-.-.-b') end,\n"
                    "  function() return s:match('.-.-.-b') end,\n"
                    "  function() return s:gmatch('.-.-.-b') end,\n"
                    "  function() return s:gsub('.-.-.-b', '') end,\n"
                    "  function() return string.find(s, '(a*)%1%1b') end,\n"
                    "  function() return s:find('%b()%b()%b()x') end,\n"
                    "} do\n"
                    "  local ok, message = pcall(call)\n"
                    "  local from, to = message:find('with the pattern', 1, true), message:find("
                    "' steps', 1, true)\n"
                    "  print(ok, message:sub(from, to + 5))\n"
                    "end\n",
                    small_limits()),
            "false\twith the pattern '.-.-.-b' on a text of 5000 bytes could take up to 5e+15 "
            "steps\n"
            "false\twith the pattern '.-.-.-b' on a text of 5000 bytes could take up to 5e+15 "
            "steps\n"
            "false\twith the pattern '.-.-.-b' on a text of 5000 bytes could take up to 5e+15 "
            "steps\n"
            "false\twith the pattern '.-.-.-b' on a text of 5000 bytes could take up to 5e+15 "
            "steps\n"
            "false\twith the pattern '(a*)%1%1b' on a text of 5000 bytes could take up to "
            "6.26e+15 steps\n"
            "false\twith the pattern '%b()%b()%b()x' on a text of 5000 bytes could take up to "
            "8.76e+15 steps\n");
}

TEST_F(SandboxEscape, OrdinaryPatternsStillWork) {
  EXPECT_EQ(printed("local line = 'x=12, y=34'\n"
                    "print(line:match('x=(%d+), y=(%d+)'))\n"
                    "print(line:gsub('%d+', '#'))\n"
                    "for key in line:gmatch('(%a)=') do print(key) end\n"
                    "print(line:find('y=', 1, true), ('a.b'):find('.', 1, true))\n",
                    small_limits()),
            "12\t34\nx=#, y=#\t2\nx\ny\n7\t2\t2\n");
}

TEST_F(SandboxEscape, PatternWorkIsBoundedByTheRunsItsClassesMatch) {
  // %d+ can only try as many lengths as the longest run of digits (5), not the 10000 bytes.
  EXPECT_EQ(printed("local s = ('12345.678 '):rep(1000)\n"
                    "print(s:find('(%d+)%.(%d+)x'), s:match('(%d+)%.(%d+) $'))\n",
                    ScriptOptions{}),
            "nil\t12345\t678\n");
}

TEST_F(SandboxEscape, ManyCheapPatternsStillStopAtTheBudget) {
  EXPECT_THAT(failure("local s = ('a'):rep(20)\nwhile true do s:find('a-a-b') end\n"),
              HasSubstr("instruction budget"));
}

TEST_F(SandboxEscape, EmptyStringRepeatedForeverReturnsAtOnce) {
  // string.rep of an empty text would otherwise copy nothing 2^63 times without allocating.
  EXPECT_EQ(
      printed("print(#(''):rep(math.maxinteger), #string.rep('', 1e15, ''))\n", small_limits()),
      "0\t0\n");
}

TEST_F(SandboxEscape, TableMoveOverAHugeRangeIsRefused) {
  // Moving nils onto the same table allocates nothing, so only the budget can stop it.
  EXPECT_THAT(failure("local t = {}\ntable.move(t, 1, 1e15, 2)\n"),
              StartsWith("scripts/x.lua:2: table.move of 1000000000000000 elements could take up "
                         "to 1e+15 steps, more than the "));
}

TEST_F(SandboxEscape, DeepMetamethodRecursionIsAStackOverflowError) {
  EXPECT_THAT(failure("local t = setmetatable({}, {__index = function(t, k) return t[k] end})\n"
                      "print(t.x)\n"),
              HasSubstr("stack overflow"));
}

TEST_F(SandboxEscape, IncludeOutsideTheChannelFileFolderIsRefused) {
  write("channel secret[m] = x\n", "secret.ch");
  const std::string channels = write("include \"../secret.ch\"\nchannel y[m] = x\n", "set/y.ch");
  EXPECT_THAT(failure(kLoadChannels, with_channel_file(channels)),
              StartsWith("scripts/x.lua:2: the script may not read '" + dir_ +
                         "/secret.ch' (included from '" + channels +
                         "'): a channel file loaded by a script may include only files in its "
                         "own folder or below it, or files named on the command line; move the "
                         "file there or pass it with --set of an 'input' parameter"));
}

TEST_F(SandboxEscape, AbsoluteIncludeIsRefused) {
  const std::string channels = write("include \"/etc/passwd\"\nchannel y[m] = x\n", "set/y.ch");
  EXPECT_THAT(failure(kLoadChannels, with_channel_file(channels)),
              StartsWith("scripts/x.lua:2: the script may not read '/etc/passwd' (included from '" +
                         channels + "')"));
}

TEST_F(SandboxEscape, IncludeThroughASymbolicLinkOutOfTheFolderIsRefused) {
  write("channel secret[m] = x\n", "secret.ch");
  std::filesystem::create_directories(dir_ + "/set");
  std::filesystem::create_symlink(dir_ + "/secret.ch", dir_ + "/set/link.ch");
  const std::string channels = write("include \"link.ch\"\nchannel y[m] = x\n", "set/y.ch");
  EXPECT_THAT(failure(kLoadChannels, with_channel_file(channels)),
              StartsWith("scripts/x.lua:2: the script may not read '" + dir_ +
                         "/set/link.ch' (included from '" + channels + "')"));
}

TEST_F(SandboxEscape, IncludeInsideTheChannelFileFolderIsRead) {
  write("const k[m] = 10\n", "set/common/k.ch");
  const std::string channels = write("include \"common/k.ch\"\nchannel y[m] = x + k\n", "set/y.ch");
  EXPECT_EQ(printed(kLoadChannels, with_channel_file(channels)), "12.0\n");
}
