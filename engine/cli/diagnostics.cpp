#include "diagnostics.hpp"

#include <filesystem>
#include <ostream>
#include <system_error>

#include <fmt/format.h>

#include "batch.hpp"
#include "mathchan/log_io.hpp"
#include "terminal.hpp"

namespace mathchan::cli {

namespace {

// The progress bar that note() writes through on this thread (null: straight to stderr).
thread_local ProgressBar* t_note_bar = nullptr;

std::uintmax_t file_bytes(const std::string& path) {
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, error);
  return error ? 0 : bytes;
}

}  // namespace

bool verbose(const Context& context) { return context.verbose && !context.quiet; }

void say(const Context& context, std::string_view text) {
  if (context.quiet) return;
  const std::string line = fmt::format("mathchan: {}", text);
  if (t_note_bar != nullptr) {
    t_note_bar->print_line(line);
  } else {
    context.err << line << '\n' << std::flush;
  }
}

void note(const Context& context, std::string_view text) {
  if (verbose(context)) say(context, text);
}

NotesAbove::NotesAbove(ProgressBar& bar) : outside_(t_note_bar) { t_note_bar = &bar; }

NotesAbove::~NotesAbove() { t_note_bar = outside_; }

double Stopwatch::seconds() const {
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  return elapsed.count();
}

std::string count_text(std::size_t count, std::string_view noun, std::string_view plural) {
  if (count == 1) return fmt::format("1 {}", noun);
  if (plural.empty()) return fmt::format("{} {}s", count, noun);
  return fmt::format("{} {}", count, plural);
}

std::string size_text(std::uintmax_t bytes) {
  const auto value = static_cast<double>(bytes);
  if (value >= 1e6) return fmt::format("{:.1f} MB", value / 1e6);
  if (value >= 1e3) return fmt::format("{:.1f} kB", value / 1e3);
  return fmt::format("{} bytes", bytes);
}

std::string describe_log(const Dataset& dataset) {
  const FileMetadata& meta = dataset.metadata();
  std::string text = fmt::format("{} from {}, {}", meta.format.empty() ? "-" : meta.format,
                                 meta.producer.empty() ? "-" : meta.producer,
                                 count_text(dataset.size(), "channel"));
  if (dataset.empty()) return text;
  const TimeBase& time = *dataset.channels().front()->time_base();
  return text + fmt::format(", {} at {:.4g} Hz over {:.3f} s", count_text(time.size(), "sample"),
                            time.median_rate_hz(), time.duration());
}

Dataset read_input_log(const Context& context, const std::string& path) {
  const Stopwatch watch;
  Dataset dataset = read_log(path, batch_read_options(context.read_options));
  if (verbose(context)) {
    const double seconds = watch.seconds();
    const std::uintmax_t bytes = file_bytes(path);
    const std::string speed =
        seconds > 0.0 ? fmt::format(" ({:.1f} MB/s)", static_cast<double>(bytes) / 1e6 / seconds)
                      : std::string();
    note(context, fmt::format("read '{}' ({}) in {:.3f} s{}: {}", path, size_text(bytes), seconds,
                              speed, describe_log(dataset)));
  }
  return dataset;
}

std::vector<ChannelFile> read_channel_files(const Context& context,
                                            const std::vector<std::string>& paths) {
  const Stopwatch watch;
  std::vector<ChannelFile> files = load_channel_files(paths);
  const double seconds = watch.seconds();
  for (const auto& file : files) {
    note(context, fmt::format("channel file '{}': {}, {}, {}", file.path,
                              count_text(file.channels.size(), "channel"),
                              count_text(file.constants.size(), "constant"),
                              count_text(file.aliases.size(), "alias", "aliases")));
  }
  note(context,
       fmt::format("read {} in {:.3f} s", count_text(files.size(), "channel file"), seconds));
  return files;
}

void note_evaluation(const Context& context, std::string_view log, std::string_view what,
                     std::size_t computations, double seconds) {
  note(context, fmt::format("evaluated {} on '{}' ({} computed) in {:.3f} s", what, log,
                            count_text(computations, "graph node"), seconds));
}

void write_output(const Context& context, const std::string& path, std::string_view what,
                  const std::function<void()>& write) {
  const Stopwatch watch;
  write();
  if (!verbose(context)) {
    say(context, fmt::format("wrote '{}' ({})", path, what));
    return;
  }
  const double seconds = watch.seconds();
  say(context, fmt::format("wrote '{}' ({}, {}) in {:.3f} s", path, what,
                           size_text(file_bytes(path)), seconds));
}

std::string labelled_message(std::string_view label, std::string_view message) {
  std::string text = fmt::format("mathchan: {}: ", label);
  for (const char c : message) {
    text += c;
    if (c == '\n') text += "  ";
  }
  while (!text.empty() && (text.back() == ' ' || text.back() == '\n')) text.pop_back();
  return text + '\n';
}

}  // namespace mathchan::cli
