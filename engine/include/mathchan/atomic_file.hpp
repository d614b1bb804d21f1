#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "mathchan/export.hpp"

namespace mathchan {

/// Writes `path` all or nothing: `write` fills a temporary file beside the target, which is
/// flushed, synced and renamed over the target only when `write` returned and every byte
/// reached the disk. On any failure the temporary file is removed, the old target (if any) is
/// untouched, and OutputError names the path and the reason. Throws OutputError
/// ("would overwrite an input") when `path` is the same file as one of `inputs`.
MATHCHAN_API void write_file_atomically(const std::string& path,
                                        const std::function<void(std::ostream&)>& write,
                                        const std::vector<std::string>& inputs = {});

}  // namespace mathchan
