#include "terminal.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>

#include <fmt/format.h>

namespace mathchan::cli {

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }
bool stdout_is_terminal() { return isatty(STDOUT_FILENO) == 1; }

bool colour_on_stdout() {
  const char* no_colour = std::getenv("NO_COLOR");
  return stdout_is_terminal() && (no_colour == nullptr || *no_colour == '\0');
}

std::string coloured_verdict(std::string_view text, bool passed, bool colour) {
  if (!colour) return std::string(text);
  return fmt::format("\x1b[{}m{}\x1b[0m", passed ? "32" : "31", text);
}

namespace {

// Columns of the terminal on stderr (80 when it does not say).
std::size_t terminal_columns() {
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

}  // namespace

ProgressBar::ProgressBar(std::ostream& err, std::size_t total, bool enabled)
    : err_(err), total_(total), enabled_(enabled && total > 1) {
  if (enabled_) draw("");
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::string_view label) {
  std::lock_guard lock(mutex_);
  ++done_;
  if (!enabled_ || finished_) return;
  draw(label);
}

void ProgressBar::draw(std::string_view label) {
  constexpr std::size_t kWidth = 30;
  const std::size_t filled = total_ == 0 ? kWidth : kWidth * done_ / total_;
  std::string line = fmt::format("[{}{}] {}/{} ", std::string(filled, '#'),
                                 std::string(kWidth - filled, '.'), done_, total_);
  // One line that never wraps, or the next redraw could not overwrite it.
  const std::size_t columns = terminal_columns();
  const std::size_t room = columns > line.size() + 1 ? columns - line.size() - 1 : 0;
  line += label.substr(label.size() > room ? label.size() - room : 0);
  if (line.size() >= columns) line.resize(columns - 1);
  err_ << "\r\x1b[K" << line << std::flush;
}

void ProgressBar::print_line(std::string_view line) {
  std::lock_guard lock(mutex_);
  if (enabled_ && !finished_) err_ << "\r\x1b[K";
  err_ << line << '\n' << std::flush;
}

void ProgressBar::finish() {
  std::lock_guard lock(mutex_);
  if (!enabled_ || finished_) return;
  finished_ = true;
  err_ << "\r\x1b[K" << std::flush;
}

}  // namespace mathchan::cli
