#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "command.hpp"
#include "mathchan/channel_file.hpp"
#include "mathchan/dataset.hpp"

namespace mathchan::cli {

class ProgressBar;

/// True when `-v` is on and `-q` is off: the only case in which note() prints.
[[nodiscard]] bool verbose(const Context& context);

/// With -v (and not -q), prints "mathchan: TEXT" as one whole line on stderr; inside run_batch's
/// work it is written through the batch's progress bar, so lines from several threads never mix
/// and never break the bar. Never writes to stdout.
void note(const Context& context, std::string_view text);

/// Like note(), but without -q whether or not -v is on (what was written, for instance).
void say(const Context& context, std::string_view text);

/// While it lives, note() calls on this thread write through `bar` (run_batch holds one per
/// item of work).
class NotesAbove {
 public:
  explicit NotesAbove(ProgressBar& bar);
  NotesAbove(const NotesAbove&) = delete;
  NotesAbove& operator=(const NotesAbove&) = delete;
  ~NotesAbove();

 private:
  ProgressBar* outside_;
};

/// Wall-clock seconds since construction, for the times the notes report.
class Stopwatch {
 public:
  [[nodiscard]] double seconds() const;

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// "1 log", "3 logs": a count and its noun, in the plural (`plural`, or the noun and an "s")
/// when the count is not 1.
[[nodiscard]] std::string count_text(std::size_t count, std::string_view noun,
                                     std::string_view plural = {});

/// A size for people, in powers of 1000: "512 bytes", "12.3 kB", "336.4 MB".
[[nodiscard]] std::string size_text(std::uintmax_t bytes);

/// "FORMAT from PRODUCER, N channels, S samples at R Hz over D s".
[[nodiscard]] std::string describe_log(const Dataset& dataset);

/// Reads a log named on the command line or opened by a script, with the global read options
/// (reader threads as batch_read_options() gives them inside a batch), and notes
/// "read 'FILE' (SIZE) in T s (R MB/s): " + describe_log(). Throws what read_log throws.
[[nodiscard]] Dataset read_input_log(const Context& context, const std::string& path);

/// Reads `paths` and their includes with load_channel_files() and notes each file
/// ("channel file 'F': N channels, C constants, A aliases") and the time taken.
[[nodiscard]] std::vector<ChannelFile> read_channel_files(const Context& context,
                                                          const std::vector<std::string>& paths);

/// Notes "evaluated WHAT on 'LOG' (K graph nodes computed) in T s", WHAT being e.g.
/// "2 defined channels".
void note_evaluation(const Context& context, std::string_view log, std::string_view what,
                     std::size_t computations, double seconds);

/// Runs `write`, which writes `path`, then says "wrote 'PATH' (WHAT)", with -v "wrote 'PATH'
/// (WHAT, SIZE) in T s": the one announcement of every file a command writes.
void write_output(const Context& context, const std::string& path, std::string_view what,
                  const std::function<void()>& write);

/// "mathchan: LABEL: MESSAGE" and a newline, each further line of MESSAGE indented by two
/// spaces and trailing blank lines dropped: the one layout of errors ("error", "internal
/// error") and warnings ("warning"), for a single command and for each item of a batch.
[[nodiscard]] std::string labelled_message(std::string_view label, std::string_view message);

}  // namespace mathchan::cli
