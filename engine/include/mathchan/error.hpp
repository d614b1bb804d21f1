#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/export.hpp"

namespace mathchan {

/// Process exit codes of the command line (documented in docs/cli.md).
enum class ExitCode : int {
  kOk = 0,
  kCheckFailed = 1,
  kUsage = 2,
  kInput = 3,
  kExpression = 4,
  kGraph = 5,
  kOperator = 6,
  kPlugin = 7,
  kScript = 8,
  kOutput = 9,
  kInternal = 70,
};

/// A place in a text file; line and column are 1-based, 0 means "unknown".
struct SourceLocation {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;

  /// "file:line:column", dropping the parts that are unknown.
  [[nodiscard]] MATHCHAN_API std::string str() const;
};

/// Root of every error mathchan throws on purpose. Messages are lower case, name the thing in
/// quotes, point at the place and say what to do.
class MATHCHAN_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ExitCode code = ExitCode::kInternal);
  [[nodiscard]] ExitCode exit_code() const noexcept { return code_; }

 private:
  ExitCode code_;
};

/// The command line was used wrongly.
class MATHCHAN_API UsageError : public Error {
 public:
  explicit UsageError(const std::string& message) : Error(message, ExitCode::kUsage) {}
};

/// An input file (log, channel file, script) cannot be read or is malformed.
class MATHCHAN_API FileError : public Error {
 public:
  explicit FileError(const std::string& message) : Error(message, ExitCode::kInput) {}
  static FileError CannotOpen(std::string_view path, std::string_view reason);
  static FileError Malformed(const SourceLocation& where, std::string_view what,
                             std::string_view expected);
};

/// An output file cannot be written; nothing partial is left behind.
class MATHCHAN_API OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error(message, ExitCode::kOutput) {}
  static OutputError CannotWrite(std::string_view path, std::string_view reason);
  static OutputError WouldOverwriteInput(std::string_view path);
};

/// An expression does not parse or cannot be evaluated.
class MATHCHAN_API ExpressionError : public Error {
 public:
  explicit ExpressionError(const std::string& message) : Error(message, ExitCode::kExpression) {}
};

/// The channel graph is inconsistent: cycles, unknown or duplicate names, misaligned inputs.
class MATHCHAN_API GraphError : public Error {
 public:
  explicit GraphError(const std::string& message) : Error(message, ExitCode::kGraph) {}
  static GraphError Cycle(const std::vector<std::string>& names);
};

/// A channel or operator was used with invalid data or parameters.
class MATHCHAN_API OperatorError : public Error {
 public:
  explicit OperatorError(const std::string& message) : Error(message, ExitCode::kOperator) {}
  static OperatorError UnknownOperator(std::string_view name,
                                       const std::vector<std::string>& nearest);
  static OperatorError DuplicateOperator(std::string_view name);
  static OperatorError UnknownParameter(std::string_view op, std::string_view param,
                                        const std::vector<std::string>& nearest);
  static OperatorError WrongInputCount(std::string_view op, std::size_t expected, std::size_t got);
};

/// A plugin could not be loaded.
class MATHCHAN_API PluginError : public Error {
 public:
  explicit PluginError(const std::string& message) : Error(message, ExitCode::kPlugin) {}
};

/// A Lua script failed.
class MATHCHAN_API ScriptError : public Error {
 public:
  explicit ScriptError(const std::string& message) : Error(message, ExitCode::kScript) {}
};

/// Up to `count` names from `candidates` closest to `name` (edit distance, case-insensitive),
/// nearest first; names further than about half the length of `name` are left out.
[[nodiscard]] MATHCHAN_API std::vector<std::string> nearest_names(
    std::string_view name, const std::vector<std::string>& candidates, std::size_t count = 3);

/// " (did you mean 'a', 'b'?)" or "" when there is nothing near.
[[nodiscard]] MATHCHAN_API std::string did_you_mean(const std::vector<std::string>& nearest);

}  // namespace mathchan
