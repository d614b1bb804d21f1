#include "mathchan/error.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

namespace mathchan {

std::string SourceLocation::str() const {
  std::string out = file;
  if (line > 0) {
    out += fmt::format(":{}", line);
    if (column > 0) out += fmt::format(":{}", column);
  }
  return out;
}

Error::Error(const std::string& message, ExitCode code)
    : std::runtime_error(message), code_(code) {}

FileError FileError::CannotOpen(std::string_view path, std::string_view reason) {
  return FileError(fmt::format("cannot open '{}': {}", path, reason));
}

FileError FileError::Malformed(const SourceLocation& where, std::string_view what,
                               std::string_view expected) {
  return FileError(fmt::format("{}: {}; expected {}", where.str(), what, expected));
}

OutputError OutputError::CannotWrite(std::string_view path, std::string_view reason) {
  return OutputError(fmt::format("cannot write '{}': {}; nothing was written", path, reason));
}

OutputError OutputError::WouldOverwriteInput(std::string_view path) {
  return OutputError(fmt::format(
      "refusing to write '{}': it is one of the inputs; choose another output path", path));
}

GraphError GraphError::Cycle(const std::vector<std::string>& names) {
  std::string chain;
  for (const auto& name : names) {
    if (!chain.empty()) chain += " -> ";
    chain += name;
  }
  if (!names.empty()) chain += " -> " + names.front();
  return GraphError(
      fmt::format("channel definitions form a cycle: {}; break it by renaming or "
                  "removing one definition",
                  chain));
}

OperatorError OperatorError::UnknownOperator(std::string_view name,
                                             const std::vector<std::string>& nearest) {
  return OperatorError(fmt::format("unknown operator '{}'{}; 'mathchan operators' lists them all",
                                   name, did_you_mean(nearest)));
}

OperatorError OperatorError::DuplicateOperator(std::string_view name) {
  return OperatorError(
      fmt::format("operator '{}' is already registered; each operator needs a unique name", name));
}

OperatorError OperatorError::UnknownParameter(std::string_view op, std::string_view param,
                                              const std::vector<std::string>& nearest) {
  return OperatorError(
      fmt::format("operator '{}' has no parameter '{}'{}", op, param, did_you_mean(nearest)));
}

OperatorError OperatorError::WrongInputCount(std::string_view op, std::size_t expected,
                                             std::size_t got) {
  return OperatorError(fmt::format("operator '{}' takes {} input channel{}, got {}", op, expected,
                                   expected == 1 ? "" : "s", got));
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<std::string> nearest_names(std::string_view name,
                                       const std::vector<std::string>& candidates,
                                       std::size_t count) {
  const std::size_t limit = std::max<std::size_t>(2, (name.size() + 1) / 2);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(name, candidate);
    if (d <= limit) scored.emplace_back(d, candidate);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < count; ++i) out.push_back(scored[i].second);
  return out;
}

std::string did_you_mean(const std::vector<std::string>& nearest) {
  if (nearest.empty()) return {};
  std::string list;
  for (const auto& name : nearest) {
    if (!list.empty()) list += ", ";
    list += "'" + name + "'";
  }
  return " (did you mean " + list + "?)";
}

}  // namespace mathchan
