#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mathchan::io {

/// One line of a text with its 1-based number; `text` excludes the CR/LF ending.
struct Line {
  std::string_view text;
  std::size_t number = 0;
  std::size_t offset = 0;  ///< byte offset of the line's first character
};

/// Reads lines ending in LF, CRLF or CR alone (mixed endings allowed).
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t first_number = 1)
      : text_(text), number_(first_number) {}
  /// False at the end of the text.
  bool next(Line& line);
  [[nodiscard]] std::size_t offset() const noexcept { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_;
};

[[nodiscard]] std::string_view trim(std::string_view text) noexcept;
[[nodiscard]] std::string lower(std::string_view text);
[[nodiscard]] bool iequals(std::string_view a, std::string_view b) noexcept;
[[nodiscard]] bool istarts_with(std::string_view text, std::string_view prefix) noexcept;
[[nodiscard]] bool icontains(std::string_view text, std::string_view part);
/// Blank-separated tokens.
[[nodiscard]] std::vector<std::string_view> split_blanks(std::string_view text);

/// True when `text` is valid UTF-8.
[[nodiscard]] bool is_utf8(std::string_view text) noexcept;
/// Windows-1252 bytes to UTF-8.
[[nodiscard]] std::string windows_1252_to_utf8(std::string_view text);
/// UTF-8 to Windows-1252 where representable ('?' otherwise).
[[nodiscard]] std::string utf8_to_windows_1252(std::string_view text);

/// The text quoted for a message, cut to at most `max` characters, non-printable bytes as \xNN.
[[nodiscard]] std::string excerpt(std::string_view text, std::size_t max = 40);

/// strerror in lower case.
[[nodiscard]] std::string errno_text(int code);

}  // namespace mathchan::io

namespace mathchan::io {

/// Fields of one CSV line: `delimiter`-separated, double quotes around a field removed ("" is a
/// quote inside a quoted field).
[[nodiscard]] std::vector<std::string> split_csv(std::string_view line, char delimiter = ',');

}  // namespace mathchan::io
