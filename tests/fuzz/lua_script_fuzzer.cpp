// A Lua test script of arbitrary text run under the sandbox with a small budget (200 000
// instructions, 32 MiB) against one small log. Only mathchan::Error may come out; a hang shows
// up as a libFuzzer timeout.

#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "mathchan/error.hpp"
#include "mathchan/script.hpp"
#include "sample_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string log = mathchan::fuzz::scratch_file("run.vbo", "stand-in\n");
  const std::string script =
      mathchan::fuzz::scratch_file("fuzz.lua", mathchan::fuzz::as_text(data, size));
  mathchan::ScriptOptions options;
  options.logs = {log};
  options.limits.max_instructions = 200'000;
  options.limits.max_memory_bytes = 32u << 20;
  options.open_log = [](const std::string& path) { return mathchan::fuzz::sample_log(path); };
  options.print = [](const std::string&) {};
  try {
    (void)mathchan::run_script(script, mathchan::fuzz::builtin_registry(), options);
  } catch (const mathchan::Error&) {
  }
  return 0;
}
