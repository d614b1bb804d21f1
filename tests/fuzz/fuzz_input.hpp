#pragma once

// Shared by the fuzz targets: each defines LLVMFuzzerTestOneInput, which libFuzzer drives in
// the fuzzing build and replay_main.cpp drives over the stored corpus in the normal build.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mathchan::fuzz {

/// The fuzz input as text.
[[nodiscard]] inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Writes `bytes` to a file named `name` in this process's scratch folder (made on first use,
/// removed at exit) and returns its path.
[[nodiscard]] std::string scratch_file(const std::string& name, std::string_view bytes);

/// A path in the scratch folder, not created.
[[nodiscard]] std::string scratch_path(const std::string& name);

}  // namespace mathchan::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
