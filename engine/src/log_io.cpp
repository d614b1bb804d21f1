#include "mathchan/log_io.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "io/log_builder.hpp"
#include "io/mapped_file.hpp"
#include "io/readers.hpp"
#include "io/text.hpp"
#include "mathchan/atomic_file.hpp"
#include "mathchan/error.hpp"

namespace mathchan {

namespace {

std::string extension(const std::string& path) {
  return io::lower(std::filesystem::path(path).extension().string());
}

io::Table read_table(const std::string& path, const ReadOptions& options) {
  const io::MappedFile file(path);
  const std::string_view text = file.text();
  const std::string ext = extension(path);
  std::string_view head = io::trim(text.substr(0, 256));
  const bool quoted = !head.empty() && head.front() == '"';
  if (ext == ".vbo") return io::read_vbo_table(file, path, options, quoted);
  if (ext == ".csv" || ext == ".txt") {
    if (quoted && io::icontains(head, "file created")) {
      return io::read_vbo_table(file, path, options, true);
    }
    return io::read_csv_table(file, path, options);
  }
  // Unknown extension: a [data] line means the .vbo layout.
  io::require_text(text, path);
  const std::string start = io::lower(text.substr(0, std::min<std::size_t>(text.size(), 1 << 20)));
  if (start.find("\n[data]") != std::string::npos ||
      start.find("\"[data]\"") != std::string::npos) {
    return io::read_vbo_table(file, path, options, quoted);
  }
  return io::read_csv_table(file, path, options);
}

}  // namespace

Dataset read_log(const std::string& path, const ReadOptions& options) {
  ReadOptions single = options;
  single.split_at_gaps = false;
  single.split_at_backward_jumps = false;
  auto datasets = io::build_datasets(read_table(path, single), single);
  return std::move(datasets.front());
}

std::vector<Dataset> read_log_segments(const std::string& path, const ReadOptions& options) {
  return io::build_datasets(read_table(path, options), options);
}

void write_log(const Dataset& dataset, const std::string& path, const WriteOptions& options) {
  const std::string ext = extension(path);
  std::vector<std::string> inputs = options.inputs;
  if (!dataset.metadata().source_path.empty()) inputs.push_back(dataset.metadata().source_path);
  if (ext != ".vbo" && ext != ".csv") {
    throw OutputError::CannotWrite(
        path, fmt::format("unknown format '{}'; name the output .vbo or .csv", ext));
  }
  write_file_atomically(
      path,
      [&](std::ostream& out) {
        if (ext == ".vbo") {
          io::write_vbo(dataset, out, options);
        } else {
          io::write_csv(dataset, out, options);
        }
      },
      inputs);
}

}  // namespace mathchan
