#pragma once

#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>

namespace mathchan::cli {

/// True when standard error is a terminal (progress bars and colour go there only then).
[[nodiscard]] bool stderr_is_terminal();
/// True when standard output is a terminal.
[[nodiscard]] bool stdout_is_terminal();
/// True when results on stdout may be coloured: stdout is a terminal and NO_COLOR is unset or
/// empty (no-color.org).
[[nodiscard]] bool colour_on_stdout();

/// `text` in green (pass) or red (fail) when `colour` is on, else unchanged.
[[nodiscard]] std::string coloured_verdict(std::string_view text, bool passed, bool colour);

/// A one-line progress bar on a terminal (drawn at 0/N at once, redrawn in place, never wider
/// than the terminal); does nothing when disabled. Safe to advance from several threads.
class ProgressBar {
 public:
  ProgressBar(std::ostream& err, std::size_t total, bool enabled);
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar();
  /// Counts one more item done; `label` names it.
  void advance(std::string_view label);
  /// Writes a whole line of diagnostics above the bar (the bar is drawn again on the next
  /// advance); works when the bar is disabled too.
  void print_line(std::string_view line);
  /// Clears the line.
  void finish();

 private:
  void draw(std::string_view label);  ///< with the mutex held (or before any thread starts)

  std::ostream& err_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace mathchan::cli
