// The channel-file parser on arbitrary text; a file that parses is built into a graph over a
// small log and every definition evaluated. Includes are not followed (they would read other
// files). Only mathchan::Error may come out.

#include <cstdint>

#include "fuzz_input.hpp"
#include "mathchan/channel_file.hpp"
#include "mathchan/error.hpp"
#include "mathchan/graph.hpp"
#include "sample_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    mathchan::ChannelFile file =
        mathchan::parse_channel_file(mathchan::fuzz::as_text(data, size), "fuzz/set.ch");
    file.includes.clear();
    mathchan::Graph graph(mathchan::fuzz::builtin_registry(), mathchan::fuzz::sample_log("run.vbo"),
                          {std::move(file)});
    (void)graph.evaluate();
  } catch (const mathchan::Error&) {
  }
  return 0;
}
