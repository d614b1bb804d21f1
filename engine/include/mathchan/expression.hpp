#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/error.hpp"
#include "mathchan/export.hpp"
#include "mathchan/units.hpp"

namespace mathchan {

/// The spelling rules of an expression.
enum class Dialect {
  kStandard,  ///< case-sensitive names, trigonometry in radians
  kVbox,      ///< VBOX Tools: case-insensitive function names, ARCTAN/SQRT/..., degrees
};

/// "standard" or "vbox".
[[nodiscard]] MATHCHAN_API std::string_view to_string(Dialect dialect) noexcept;
/// Inverse of to_string (case-insensitive); throws UsageError listing the dialects.
[[nodiscard]] MATHCHAN_API Dialect dialect_from_string(std::string_view text);

/// How a compiled expression is run over arrays. Both paths give the same numbers: bit for bit
/// for arithmetic, comparisons and the scalar functions, within 2 ulp where a vectorised
/// transcendental kernel (sin, cos, tan, atan, exp, log) replaces libm.
enum class EvaluationPath {
  kAuto,          ///< block kernels when the whole bytecode is understood, else muparser
  kBlockKernels,  ///< muparser's optimised bytecode run block-wise over the arrays
  kMuparser,      ///< muparser's own bulk evaluation
};

/// What an expression may refer to besides channels.
struct ExpressionOptions {
  Dialect dialect = Dialect::kStandard;
  /// Named numbers; `G` (9.80665) and `PI` are always defined and may not be redefined.
  std::map<std::string, double, std::less<>> constants;
  /// Identifier -> channel name (e.g. VBOX letter codes "YK" -> "True_Head"). In the VBOX
  /// dialect an alias matches regardless of case.
  std::map<std::string, std::string, std::less<>> aliases;
  /// Names that are operator calls (`name(...)` becomes its own graph node), e.g. a lookup in
  /// the Registry. Unset: no operator calls.
  std::function<bool(std::string_view)> is_operator;
  /// Where the text starts, for messages (column of the first character).
  SourceLocation location;
};

/// One argument of an operator call written inside an expression.
struct CallArgument {
  std::string name;        ///< the `name` of a `name=value` argument, else empty
  std::string text;        ///< the argument (the value part for `name=value`), trimmed
  std::size_t offset = 0;  ///< 0-based offset of `text` in the expression text
};

/// An operator call found in the expression text, e.g. `derivative(unwrap(heading))`. Its
/// arguments are left as text: the graph turns them into nodes or parameters.
struct OperatorCall {
  std::string op;        ///< registry name
  std::string variable;  ///< variable standing for the call's result in the expression
  std::vector<CallArgument> arguments;
  std::size_t offset = 0;  ///< 0-based offset of the operator name
};

/// A reference to a channel, `name` or `name[unit]` (unit request: the value converted into
/// `unit` before the expression sees it).
struct ChannelReference {
  std::string channel;     ///< channel name after alias mapping
  std::string unit;        ///< requested unit, "" = as stored
  std::string variable;    ///< variable standing for it in the expression
  std::size_t offset = 0;  ///< 0-based offset in the expression text
};

/// Result of the dimension check of one expression.
struct UnitCheck {
  /// nullopt when an input unit is unknown or the result adapts like a number (a product with
  /// a number may hide a conversion factor, as in the VBOX formula `C*0.2777`)
  std::optional<Dimension> dimension;
  std::vector<std::string> problems;  ///< e.g. adding km/h to deg/s; each names the place
};

struct ExpressionTask;

/// A formula over channels, compiled once by muparser. Not copyable; movable. evaluate() may be
/// called from several threads at once.
class MATHCHAN_API Expression {
 public:
  /// Parses and checks `text`. Throws ExpressionError pointing at file:line:column of the
  /// offending character with what to do (unknown function, unbalanced bracket, ...).
  Expression(std::string text, ExpressionOptions options);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  Expression(const Expression&) = delete;
  Expression& operator=(const Expression&) = delete;

  [[nodiscard]] const std::string& text() const noexcept;
  [[nodiscard]] Dialect dialect() const noexcept;
  /// Channels the expression reads, in order of first appearance (one entry per distinct
  /// channel and unit).
  [[nodiscard]] const std::vector<ChannelReference>& references() const noexcept;
  /// Operator calls at the top level of the text (calls nested in their arguments stay text).
  [[nodiscard]] const std::vector<OperatorCall>& calls() const noexcept;
  /// The variables evaluate() takes arrays for: the references' variables, then the calls'.
  [[nodiscard]] const std::vector<std::string>& variables() const noexcept;
  /// User constants the text uses, with the values compiled in.
  [[nodiscard]] std::map<std::string, double> used_constants() const;
  /// The text as muparser compiles it (dialect functions renamed, aliases resolved).
  [[nodiscard]] const std::string& compiled_text() const noexcept;

  /// Propagates the dimensions of the variables (units in the order of variables(); "" or an
  /// unknown unit makes the result unknown) through the formula. Numbers and constants adapt
  /// to any dimension; angles count as dimensionless when compared, as in SI.
  [[nodiscard]] UnitCheck check_units(const std::vector<std::string>& variable_units) const;

  /// True when the block-kernel path understands every bytecode token.
  [[nodiscard]] bool has_block_kernels() const noexcept;

  /// Evaluates over `size` samples; `variables[i]` holds the samples of variables()[i] and must
  /// have `size` elements. Throws ExpressionError when the counts or sizes differ.
  [[nodiscard]] std::vector<double> evaluate(std::span<const std::span<const double>> variables,
                                             std::size_t size,
                                             EvaluationPath path = EvaluationPath::kAuto) const;

  /// The place of a 0-based offset in the text, for messages.
  [[nodiscard]] SourceLocation location_of(std::size_t offset) const;

 private:
  friend MATHCHAN_API std::vector<std::vector<double>> evaluate_together(
      std::span<const ExpressionTask> tasks, std::size_t size);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An input of an ExpressionTask: an array of samples, or the result of an earlier task of the
/// same evaluate_together() call.
struct TaskInput {
  std::span<const double> samples;  ///< used when `task` is unset
  std::optional<std::size_t> task;  ///< index of an earlier task
};

/// One expression of evaluate_together() with its inputs, one per variables() entry.
struct ExpressionTask {
  const Expression* expression = nullptr;
  std::vector<TaskInput> inputs;
};

/// Evaluates several expressions over the same `size` samples in one pass on the block path:
/// block by block, and within a block task by task, so a task that reads an earlier task's
/// result reads the block just computed from cache instead of memory (a chain of channels such
/// as angle A -> radius a costs one pass, not one per channel). The results, in task order, are
/// those each Expression::evaluate gives on EvaluationPath::kBlockKernels. Throws
/// ExpressionError when an expression has no block kernels, an input count or size is wrong, or
/// a task reads itself or a later task.
[[nodiscard]] MATHCHAN_API std::vector<std::vector<double>> evaluate_together(
    std::span<const ExpressionTask> tasks, std::size_t size);

/// Names of the functions an expression of `dialect` can call (for docs and suggestions).
[[nodiscard]] MATHCHAN_API std::vector<std::string> expression_functions(Dialect dialect);

}  // namespace mathchan
