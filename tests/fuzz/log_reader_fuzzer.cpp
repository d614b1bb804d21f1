// Every log reader on arbitrary bytes. The first byte chooses the reader, the rest is the file:
//   0 .vbo   1 generic CSV   2 VBOX Tools CSV   3 AiM RaceStudio CSV   4 RaceChrono CSV
//   5 an unknown extension (the layout told from the content)
// Bit 3 of the first byte splits at gaps and backward jumps. A log that reads is written back
// as .vbo and CSV and read again. Only mathchan::Error may come out; anything else (a crash, a
// sanitizer report, another exception) is a finding.

#include <array>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "mathchan/error.hpp"
#include "mathchan/log_io.hpp"

namespace {

struct Reader {
  const char* extension;
  const char* producer;
};

constexpr std::array<Reader, 6> kReaders{{
    {".vbo", ""},
    {".csv", "generic"},
    {".csv", ""},
    {".csv", "aim"},
    {".csv", "racechrono"},
    {".log", ""},
}};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Reader& reader = kReaders[data[0] % kReaders.size()];
  mathchan::ReadOptions options;
  options.producer = reader.producer;
  options.threads = 1;
  options.split_at_gaps = (data[0] & 0x08) != 0;
  options.split_at_backward_jumps = (data[0] & 0x08) != 0;
  const std::string path = mathchan::fuzz::scratch_file(
      std::string("input") + reader.extension, mathchan::fuzz::as_text(data + 1, size - 1));
  try {
    const auto segments = mathchan::read_log_segments(path, options);
    for (const char* extension : {".vbo", ".csv"}) {
      const std::string copy = mathchan::fuzz::scratch_path(std::string("copy") + extension);
      mathchan::write_log(segments.front(), copy);
      (void)mathchan::read_log(copy);
    }
  } catch (const mathchan::Error&) {
  }
  return 0;
}
