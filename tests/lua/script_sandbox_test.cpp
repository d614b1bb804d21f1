#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "support/test_paths.hpp"

using mathchan::ExitCode;
using mathchan::Registry;
using mathchan::ScriptError;
using mathchan::ScriptOptions;
using mathchan::ScriptReport;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

class ScriptSandbox : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = mathchan::test::make_temp_dir(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Runs `text` as scripts/x.lua and returns what it printed, one line each.
  std::string printed(const std::string& text, ScriptOptions options = {}) {
    std::string out;
    options.print = [&](const std::string& line) { out += line + "\n"; };
    (void)mathchan::run_script(write("x.lua", text), registry_, options);
    return out;
  }

  // The message of the error running `text` raises.
  std::string failure(const std::string& text, ScriptOptions options = {},
                      ExitCode expected = ExitCode::kScript) {
    try {
      (void)mathchan::run_script(write("x.lua", text), registry_, options);
    } catch (const mathchan::Error& e) {
      EXPECT_EQ(e.exit_code(), expected) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "the script ran without an error";
    return "";
  }

  std::string dir_;
  Registry registry_;
};

TEST_F(ScriptSandbox, ForbiddenLibrariesAreAbsent) {
  EXPECT_EQ(printed("print(io, os, debug, package, utf8 == nil)"), "nil\tnil\tnil\tnil\tfalse\n");
}

TEST_F(ScriptSandbox, ForbiddenBaseFunctionsAreAbsent) {
  EXPECT_EQ(printed("print(require, load, loadfile, dofile, collectgarbage)"),
            "nil\tnil\tnil\tnil\tnil\n");
}

TEST_F(ScriptSandbox, StringDumpIsAbsentAlsoThroughTheStringMetatable) {
  EXPECT_EQ(printed("print(string.dump, ('').dump, getmetatable('').__index.dump)"),
            "nil\tnil\tnil\n");
}

TEST_F(ScriptSandbox, AllowedLibrariesWork) {
  EXPECT_EQ(printed("print(table.concat({1, 2}, ','), string.format('%.1f', math.pi), "
                    "utf8.char(72), select('#', 1, 2), tostring(nil))"),
            "1,2\t3.1\tH\t2\tnil\n");
}

TEST_F(ScriptSandbox, BinaryChunksAreRefused) {
  EXPECT_THAT(failure(std::string("\x1bLua\x54\x00\x19\x93\r\n\x1a\n", 12)),
              HasSubstr("scripts/x.lua: precompiled (binary) chunks are refused"));
}

TEST_F(ScriptSandbox, EndlessLoopStopsAtTheInstructionBudget) {
  ScriptOptions options;
  options.limits.max_instructions = 100000;
  const std::string message = failure("local x = 0\nwhile true do x = x + 1 end\n", options);
  EXPECT_THAT(message, StartsWith("scripts/x.lua:2: the script exceeded its instruction budget "
                                  "of 100000 instructions"));
  EXPECT_THAT(message, HasSubstr("--max-instructions"));
}

TEST_F(ScriptSandbox, CatchingTheBudgetErrorDoesNotEscapeIt) {
  ScriptOptions options;
  options.limits.max_instructions = 100000;
  EXPECT_THAT(failure("while true do pcall(function() while true do end end) end\n", options),
              HasSubstr("exceeded its instruction budget"));
}

TEST_F(ScriptSandbox, MemoryBombStopsAtTheMemoryLimit) {
  ScriptOptions options;
  options.limits.max_memory_bytes = 8u << 20;
  const std::string message =
      failure("local t = {}\nfor i = 1, 1e9 do t[i] = string.rep('x', 100) .. i end\n", options);
  EXPECT_THAT(message, HasSubstr("scripts/x.lua: the script exceeded its memory limit of 8 MiB"));
  EXPECT_THAT(message, HasSubstr("--max-memory"));
}

TEST_F(ScriptSandbox, DoublingStringStopsAtTheMemoryLimit) {
  ScriptOptions options;
  options.limits.max_memory_bytes = 8u << 20;
  EXPECT_THAT(failure("local s = 'x'\nwhile true do s = s .. s end\n", options),
              HasSubstr("exceeded its memory limit of 8 MiB"));
}

TEST_F(ScriptSandbox, ChannelsCountAgainstTheMemoryLimit) {
  ScriptOptions options;
  options.limits.max_memory_bytes = 4u << 20;
  // Each product is a new 80 kB channel kept alive in a table.
  EXPECT_THAT(failure("local t, v = {}, {}\nfor i = 1, 10000 do t[i] = i; v[i] = i end\n"
                      "local c = mathchan.channel{name='c', time=t, values=v}\n"
                      "local keep = {}\nfor i = 1, 1000 do keep[i] = c * i end\n",
                      options),
              HasSubstr("scripts/x.lua:5: the script exceeded its memory limit of 4 MiB"));
}

TEST_F(ScriptSandbox, ErrorsPointAtTheScriptLineWithATraceback) {
  const std::string message = failure("local function f()\n  error('boom')\nend\nf()\n");
  EXPECT_THAT(message, StartsWith("scripts/x.lua:2: boom\nstack traceback:"));
  EXPECT_THAT(message, HasSubstr("scripts/x.lua:4: in main chunk"));
}

TEST_F(ScriptSandbox, SyntaxErrorsPointAtTheLine) {
  EXPECT_THAT(failure("local a = 1\nx = = 1\n"),
              StartsWith("scripts/x.lua:2: unexpected symbol near '='"));
}

TEST_F(ScriptSandbox, ShebangLineKeepsLineNumbers) {
  EXPECT_THAT(failure("#!/usr/bin/env mathchan\nlocal a = 1\nerror('here')\n"),
              StartsWith("scripts/x.lua:3: here"));
}

TEST_F(ScriptSandbox, EngineErrorsKeepTheirExitCodeAndPointAtTheLine) {
  const std::string message = failure(
      "local c = mathchan.channel{name='a', time={0, 1}, values={1, 2}}\n"
      "mathchan.apply('nope', c)\n",
      {}, ExitCode::kOperator);
  EXPECT_THAT(message, StartsWith("scripts/x.lua:2: unknown operator 'nope'"));
}

TEST_F(ScriptSandbox, WritingOutsideNamedPathsIsRefused) {
  const std::string target = dir_ + "/evil.txt";
  EXPECT_THAT(failure("mathchan.write_text('" + target + "', 'x')\n"),
              HasSubstr("scripts/x.lua:1: the script may not write '" + target +
                        "': it was not named on the command line"));
  EXPECT_FALSE(std::filesystem::exists(target));
}

TEST_F(ScriptSandbox, WritingANamedOutputWorks) {
  const std::string target = dir_ + "/summary.txt";
  ScriptOptions options;
  options.set["out"] = target;
  (void)printed(
      "local p = mathchan.params{{name='out', type='output', description='where'}}\n"
      "mathchan.write_text(p.out, 'R5 = 24.1')\n",
      options);
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "R5 = 24.1");
}

TEST_F(ScriptSandbox, AnOutputOverAnInputIsRefused) {
  const std::string log = write("a.vbo", "not a log");
  ScriptOptions options;
  options.logs = {log};
  options.set["out"] = log;
  EXPECT_THAT(failure("local p = mathchan.params{{name='out', type='output'}}\n"
                      "mathchan.write_text(p.out, 'x')\n",
                      options, ExitCode::kOutput),
              HasSubstr("it is one of the inputs"));
}

TEST_F(ScriptSandbox, ReadingAFileNotNamedIsRefused) {
  EXPECT_THAT(failure("mathchan.open('/etc/passwd')\n"),
              HasSubstr("scripts/x.lua:1: the script may not read '/etc/passwd'"));
}

TEST_F(ScriptSandbox, ReadingAThirdLogThatWasNotGivenIsAUsageError) {
  EXPECT_THAT(failure("mathchan.open(3)\n", {}, ExitCode::kUsage),
              HasSubstr("the script asks for log 3 but 0 log(s) were named"));
}

TEST_F(ScriptSandbox, MetatablesOfEngineObjectsAreHidden) {
  // getmetatable gives only the type name, so a script cannot replace __gc or __index.
  EXPECT_EQ(printed("local c = mathchan.channel{name='a', time={0, 1}, values={1, 2}}\n"
                    "print(getmetatable(c), type(getmetatable(c)))\n"),
            "mathchan.Channel\tstring\n");
}

TEST_F(ScriptSandbox, MissingScriptIsAFileError) {
  try {
    (void)mathchan::run_script(dir_ + "/none.lua", registry_, {});
    ADD_FAILURE() << "no error";
  } catch (const mathchan::FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open '" + dir_ + "/none.lua'"));
  }
}

}  // namespace
