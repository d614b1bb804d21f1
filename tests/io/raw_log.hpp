#pragma once

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

// Reads a .vbo's [column names] and [data] rows as plain texts, independently of the reader
// under test, so the tests can compute what the reader must find.
namespace mathchan::test {

struct RawVbo {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::size_t first_data_line = 0;  // 1-based line of the first data row
};

inline std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

inline std::string lowered(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

inline RawVbo read_raw_vbo(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  RawVbo raw;
  bool names_next = false;
  bool data = false;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (data) {
      auto t = tokens(line);
      if (t.empty()) continue;
      if (raw.first_data_line == 0) raw.first_data_line = number;
      raw.rows.push_back(std::move(t));
    } else if (names_next) {
      raw.names = tokens(line);
      names_next = false;
    } else if (lowered(line) == "[column names]") {
      names_next = true;
    } else if (lowered(line) == "[data]") {
      data = true;
    }
  }
  return raw;
}

/// Seconds of day of an HHMMSS.SS text, by digit position.
inline double time_of_day(const std::string& text) {
  return std::stoi(text.substr(0, 2)) * 3600.0 + std::stoi(text.substr(2, 2)) * 60.0 +
         std::stod(text.substr(4));
}

}  // namespace mathchan::test
