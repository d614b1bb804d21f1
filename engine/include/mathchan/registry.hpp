#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/export.hpp"

namespace mathchan {

/// A parameter value: a number (booleans are 0/1) or a text (a mode name, a channel name).
using ParamValue = std::variant<double, std::string>;

/// One input channel an operator expects.
struct InputSpec {
  std::string name;
  std::string unit;  ///< expected unit ("" = any); "deg/s", "m/s", ...
  std::string description;
  bool optional = false;
};

/// One parameter an operator takes, with its default.
struct ParamSpec {
  std::string name;
  std::string unit;  ///< unit of a numeric parameter ("" = none)
  ParamValue default_value;
  std::string description;
};

/// Everything a user (or the docs generator) needs to know about an operator.
struct OperatorInfo {
  std::string name;     ///< the one user-visible name: C++, Lua, channel files and the CLI
  std::string group;    ///< "signal", "vehicle", a plugin's group, ...
  std::string summary;  ///< one line starting with a verb
  std::vector<InputSpec> inputs;
  std::vector<ParamSpec> params;
  std::string output_unit;  ///< unit of the main output; "=input" keeps the first input's unit
  std::string details;      ///< longer description for the reference (markdown)
};

/// Parameters after defaults have been filled in and names checked.
class MATHCHAN_API Parameters {
 public:
  Parameters() = default;
  explicit Parameters(std::map<std::string, ParamValue, std::less<>> values)
      : values_(std::move(values)) {}

  [[nodiscard]] bool contains(std::string_view name) const noexcept;
  /// Numeric value; throws OperatorError when missing or not a number.
  [[nodiscard]] double number(std::string_view name) const;
  /// Text value; throws OperatorError when missing or not a text.
  [[nodiscard]] const std::string& text(std::string_view name) const;
  [[nodiscard]] const std::map<std::string, ParamValue, std::less<>>& values() const noexcept {
    return values_;
  }
  void set(std::string name, ParamValue value) { values_[std::move(name)] = std::move(value); }

 private:
  std::map<std::string, ParamValue, std::less<>> values_;
};

/// The arguments of one operator call.
struct OperatorArgs {
  std::vector<ChannelPtr>
      inputs;  ///< in the order of OperatorInfo::inputs; optional ones may be null
  Parameters params;
};

/// A scalar result with its unit (e.g. a circle fit's radius).
struct ScalarValue {
  double value = 0.0;
  std::string unit;
};

/// What an operator returns: channels (the first is the main output) and named scalars.
struct OperatorResult {
  std::vector<ChannelPtr> channels;
  std::map<std::string, ScalarValue> values;
};

/// A pure function of (inputs, parameters). Must be safe to call from several threads at once.
using OperatorFn = std::function<OperatorResult(const OperatorArgs&)>;

/// An operator is a value: metadata plus a pure function.
struct Operator {
  OperatorInfo info;
  OperatorFn fn;
  std::string origin = "built-in";  ///< "built-in" or the plugin file it came from
};

/// The set of operators known to one run of mathchan. Owned by the composition root and passed
/// by reference; there is no global instance.
class MATHCHAN_API Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  Registry(Registry&&) = default;
  Registry& operator=(Registry&&) = default;

  /// Adds an operator; throws OperatorError when the name is already registered, the name is
  /// empty, or a parameter or input is named twice.
  void add(Operator op);

  [[nodiscard]] bool contains(std::string_view name) const noexcept;
  /// Null when unknown.
  [[nodiscard]] const Operator* find(std::string_view name) const noexcept;
  /// Throws OperatorError listing the nearest registered names when unknown.
  [[nodiscard]] const Operator& at(std::string_view name) const;
  /// Names in alphabetical order.
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::size_t size() const noexcept { return operators_.size(); }

  /// Fills defaults, rejects unknown parameter names (with the nearest names) and a wrong
  /// number of inputs, converts each input to the unit its InputSpec expects (an input without
  /// a known unit is taken as already in that unit; an incompatible unit throws OperatorError),
  /// then calls the operator.
  [[nodiscard]] OperatorResult call(
      std::string_view name, std::vector<ChannelPtr> inputs,
      const std::map<std::string, ParamValue, std::less<>>& params = {}) const;

  /// Keeps a loaded library alive as long as the registry (and so its operators) lives.
  void keep_alive(std::shared_ptr<void> library) { libraries_.push_back(std::move(library)); }

  /// Operator reference in markdown, generated from the metadata (docs/operators.md).
  [[nodiscard]] std::string markdown() const;

 private:
  // Declared first so the libraries are unloaded after the operators they registered.
  std::vector<std::shared_ptr<void>> libraries_;
  std::map<std::string, Operator, std::less<>> operators_;
};

/// "2.5" for numbers (shortest round-trip form), the text itself for texts.
[[nodiscard]] MATHCHAN_API std::string to_string(const ParamValue& value);

}  // namespace mathchan
