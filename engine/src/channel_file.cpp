#include "mathchan/channel_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <fmt/format.h>

namespace mathchan {

namespace {

// At most 40 characters of `text` for a message, bytes outside printable ASCII as \xNN.
std::string excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (text.size() > kMax) out += "...";
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// A cursor over one line that knows its place in the file for messages.
class Line {
 public:
  Line(std::string_view text, const std::string& path, std::size_t number)
      : text_(text), path_(path), number_(number) {}

  [[nodiscard]] SourceLocation here() const { return {path_, number_, pos_ + 1}; }
  [[nodiscard]] SourceLocation at(std::size_t pos) const { return {path_, number_, pos + 1}; }
  [[nodiscard]] std::size_t pos() const { return pos_; }
  [[nodiscard]] bool done() const { return pos_ >= text_.size(); }
  [[nodiscard]] char peek() const { return done() ? '\0' : text_[pos_]; }
  [[nodiscard]] std::string_view rest() const { return text_.substr(std::min(pos_, text_.size())); }

  void skip_space() {
    while (!done() && is_space(text_[pos_])) ++pos_;
  }

  [[noreturn]] void fail(std::string_view what, std::string_view expected) const {
    throw FileError::Malformed(here(), what, expected);
  }

  std::string identifier(std::string_view what) {
    skip_space();
    if (!is_ident_start(peek())) {
      fail(done() ? fmt::format("missing {}", what)
                  : fmt::format("'{}' is not a valid {}", excerpt(rest()), what),
           "a name of letters, digits and '_' that starts with a letter");
    }
    const std::size_t start = pos_;
    while (!done() && is_ident_char(text_[pos_])) ++pos_;
    return std::string(text_.substr(start, pos_ - start));
  }

  // "[unit]" right after a name, or "".
  std::string unit() {
    if (peek() != '[') return "";
    const std::size_t open = pos_;
    const std::size_t close = text_.find(']', open);
    if (close == std::string_view::npos) fail("unit without a closing ']'", "name[unit]");
    std::string unit(text_.substr(open + 1, close - open - 1));
    while (!unit.empty() && is_space(unit.back())) unit.pop_back();
    while (!unit.empty() && is_space(unit.front())) unit.erase(unit.begin());
    if (!unit.empty() && !parse_unit(unit)) {
      throw FileError::Malformed(at(open + 1), fmt::format("unknown unit '{}'", unit),
                                 "a unit such as m, m/s, km/h, deg, deg/s, rad/s, g, s, Hz");
    }
    pos_ = close + 1;
    return unit;
  }

  void expect(char c, std::string_view expected) {
    skip_space();
    if (peek() != c) {
      fail(
          done() ? fmt::format("missing '{}'", c) : fmt::format("unexpected '{}'", excerpt(rest())),
          expected);
    }
    ++pos_;
  }

  // The rest of the line, trimmed; its start column is in `start`.
  std::string tail(std::size_t& start) {
    skip_space();
    start = pos_;
    std::string out(rest());
    while (!out.empty() && is_space(out.back())) out.pop_back();
    pos_ = text_.size();
    return out;
  }

 private:
  std::string_view text_;
  const std::string& path_;
  std::size_t number_;
  std::size_t pos_ = 0;
};

// Removes a '#' comment (outside double quotes) and a trailing '\r'.
std::string_view strip_comment(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') quoted = !quoted;
    if (line[i] == '#' && !quoted) return line.substr(0, i);
  }
  return line;
}

bool blank(std::string_view line) {
  for (char c : line) {
    if (!is_space(c)) return false;
  }
  return true;
}

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw FileError::CannotOpen(path, "it is a folder; name a channel file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError::CannotOpen(path, "no such file or not readable");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ChannelFile parse_channel_file(std::string_view text, const std::string& path) {
  ChannelFile file;
  file.path = path;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  bool seen_definition = false;
  enum class Owner { kNone, kChannel, kConstant } owner = Owner::kNone;

  std::size_t number = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = strip_comment(text.substr(begin, end - begin));
    begin = end + 1;
    ++number;
    if (blank(raw)) {
      if (end == text.size()) break;
      continue;
    }
    Line line(raw, path, number);

    if (is_space(raw.front())) {  // an indented line belongs to the definition above
      line.skip_space();
      const std::size_t key_at = line.pos();
      const std::string key = line.identifier("key");
      line.expect(':', "'description: text' or 'convention: iso8855' under a definition");
      std::size_t value_at = 0;
      const std::string value = line.tail(value_at);
      if (owner == Owner::kNone) {
        throw FileError::Malformed(line.at(key_at), "indented line outside a definition",
                                   "it to follow a 'channel' or 'const' line");
      }
      if (key == "description") {
        std::string& description = owner == Owner::kChannel ? file.channels.back().description
                                                            : file.constants.back().description;
        if (!description.empty()) description += ' ';
        description += value;
      } else if (key == "convention" && owner == Owner::kChannel) {
        try {
          file.channels.back().convention = sign_convention_from_string(value);
        } catch (const UsageError& e) {
          throw FileError::Malformed(line.at(value_at), e.what(), "a known convention");
        }
      } else {
        throw FileError::Malformed(
            line.at(key_at), fmt::format("unknown key '{}'", key),
            owner == Owner::kChannel ? "'description' or 'convention'" : "'description'");
      }
      if (end == text.size()) break;
      continue;
    }

    const std::size_t keyword_at = line.pos();
    const std::string keyword = line.identifier("keyword");
    if (keyword == "dialect") {
      if (seen_definition) {
        throw FileError::Malformed(line.at(keyword_at), "'dialect' after a definition",
                                   "'dialect' before the first const, alias or channel line");
      }
      std::size_t at = 0;
      const std::string name = line.tail(at);
      try {
        file.dialect = dialect_from_string(name);
      } catch (const UsageError&) {
        throw FileError::Malformed(line.at(at), fmt::format("unknown dialect '{}'", excerpt(name)),
                                   "'standard' or 'vbox'");
      }
      owner = Owner::kNone;
    } else if (keyword == "include") {
      std::size_t at = 0;
      std::string target = line.tail(at);
      if (target.size() >= 2 && target.front() == '"' && target.back() == '"') {
        target = target.substr(1, target.size() - 2);
      }
      if (target.empty()) line.fail("missing file name", "include \"other.ch\"");
      const std::filesystem::path resolved = std::filesystem::path(target).is_absolute()
                                                 ? std::filesystem::path(target)
                                                 : folder / target;
      file.includes.push_back(resolved.lexically_normal().string());
      owner = Owner::kNone;
    } else if (keyword == "const") {
      ConstantDef constant;
      constant.where = line.at(keyword_at);
      constant.name = line.identifier("constant name");
      constant.unit = line.unit();
      line.expect('=', "const name[unit] = number");
      std::size_t at = 0;
      const std::string value = line.tail(at);
      const char* first = value.data();
      const char* last = value.data() + value.size();
      if (first != last && *first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, constant.value);
      if (value.empty() || ec != std::errc() || ptr != last || !std::isfinite(constant.value)) {
        throw FileError::Malformed(line.at(at), fmt::format("'{}' is not a number", excerpt(value)),
                                   "const name[unit] = number, e.g. const dx[m] = 1.25");
      }
      file.constants.push_back(std::move(constant));
      owner = Owner::kConstant;
      seen_definition = true;
    } else if (keyword == "alias") {
      AliasDef alias;
      alias.where = line.at(keyword_at);
      alias.alias = line.identifier("alias");
      line.expect('=', "alias CODE = channel");
      alias.channel = line.identifier("channel name");
      line.skip_space();
      if (!line.done())
        line.fail(fmt::format("unexpected '{}'", excerpt(line.rest())), "alias CODE = channel");
      file.aliases.push_back(std::move(alias));
      owner = Owner::kNone;
      seen_definition = true;
    } else if (keyword == "channel") {
      ChannelDef channel;
      channel.where = line.at(keyword_at);
      channel.dialect = file.dialect;
      channel.name = line.identifier("channel name");
      channel.unit = line.unit();
      line.expect('=', "channel name[unit] = expression");
      std::size_t at = 0;
      channel.expression = line.tail(at);
      channel.expression_at = line.at(at);
      if (channel.expression.empty()) {
        line.fail("missing expression", "channel name[unit] = expression");
      }
      file.channels.push_back(std::move(channel));
      owner = Owner::kChannel;
      seen_definition = true;
    } else {
      throw FileError::Malformed(line.at(keyword_at), fmt::format("unknown keyword '{}'", keyword),
                                 "dialect, include, const, alias or channel");
    }
    if (end == text.size()) break;
  }
  return file;
}

std::vector<ChannelFile> load_channel_files(const std::vector<std::string>& paths,
                                            const IncludeCheck& check) {
  std::vector<ChannelFile> out;
  std::set<std::string> done;
  std::vector<std::string> stack;
  std::function<void(const std::string&)> load = [&](const std::string& path) {
    std::error_code ec;
    const std::string key = std::filesystem::weakly_canonical(path, ec).string();
    if (std::find(stack.begin(), stack.end(), key) != stack.end()) {
      std::string chain;
      for (const auto& p : stack) chain += p + " -> ";
      throw FileError(
          fmt::format("channel files include each other in a cycle: {}{}; remove "
                      "one of the includes",
                      chain, path));
    }
    if (done.contains(key)) return;
    stack.push_back(key);
    ChannelFile file = parse_channel_file(read_text(path), path);
    for (const auto& include : file.includes) {
      if (check) check(include, path);
      try {
        load(include);
      } catch (const FileError& e) {
        if (std::string_view(e.what()).starts_with("cannot open")) {
          throw FileError(fmt::format("{} (included from '{}')", e.what(), path));
        }
        throw;
      }
    }
    stack.pop_back();
    done.insert(key);
    out.push_back(std::move(file));
  };
  for (const auto& path : paths) load(path);
  return out;
}

}  // namespace mathchan
