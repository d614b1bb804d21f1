#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mathchan/channel_file.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/export.hpp"
#include "mathchan/expression.hpp"
#include "mathchan/registry.hpp"

namespace mathchan {

/// How a graph is built and evaluated.
struct GraphOptions {
  /// `--const name=value`: overrides a constant of the channel files (it must exist there).
  std::map<std::string, double, std::less<>> constants;
  /// Unit problems (adding km/h to deg/s, a wrong declared unit) are errors, not warnings.
  bool strict = false;
  EvaluationPath path = EvaluationPath::kAuto;
  /// Names that are neither in the dataset nor defined become input nodes without data, so a
  /// graph can be listed without a log (`mathchan graph -c FILE`); evaluating them throws.
  bool unresolved_as_inputs = false;
};

/// Parses a `--const` argument "name=value"; throws UsageError saying the expected form.
[[nodiscard]] MATHCHAN_API std::pair<std::string, double> parse_constant_assignment(
    std::string_view text);

/// Parses "auto", "kernels" or "muparser"; throws UsageError listing them.
[[nodiscard]] MATHCHAN_API EvaluationPath evaluation_path_from_string(std::string_view text);

/// One node of the graph, for `mathchan graph` and tests.
struct GraphNode {
  enum class Kind { kInput, kChannel, kExpression, kConversion, kOperator };
  std::string id;  ///< channel name, "name[unit]", or "owner/op#k" for an operator call
  Kind kind = Kind::kInput;
  std::string label;                  ///< expression text, operator call or unit
  std::vector<std::string> children;  ///< ids of the nodes it reads ("" = omitted input)
  SourceLocation where;
};

/// The channel graph: the channels of a dataset plus the definitions of channel files, each
/// expression channel and each operator call inside an expression its own node. Evaluation is
/// lazy, in dependency order, and incremental: a node is recomputed only when its definition,
/// constants or one of its inputs changed. An operator call, conversion or argument
/// expression that several channels write identically is computed once. Not thread-safe.
class MATHCHAN_API Graph {
 public:
  /// Compiles every definition. Throws ExpressionError (bad formula) or GraphError (unknown
  /// name with the nearest ones, duplicate definition with both places, a cycle named in full,
  /// an unknown --const), each pointing at file:line:column.
  Graph(const Registry& registry, Dataset inputs, std::vector<ChannelFile> files,
        GraphOptions options = {});
  ~Graph();
  Graph(Graph&&) noexcept;
  Graph& operator=(Graph&&) noexcept;

  /// The defined channels in file order (includes first).
  [[nodiscard]] std::vector<std::string> definitions() const;
  [[nodiscard]] const Dataset& inputs() const noexcept;
  [[nodiscard]] std::vector<GraphNode> nodes() const;
  /// The definition of a defined channel; throws GraphError when there is none.
  [[nodiscard]] const ChannelDef& definition(std::string_view name) const;

  /// An input channel or an evaluated definition (evaluating what it needs). The result
  /// carries the declared unit, description and provenance attributes: "definition", "inputs",
  /// "parameters", "file", "dialect". Throws GraphError naming the nearest channels.
  [[nodiscard]] ChannelPtr channel(std::string_view name);

  /// The input channels plus the evaluated `outputs` (every definition when empty), with the
  /// inputs' file metadata. Only what the outputs need is computed.
  [[nodiscard]] Dataset evaluate(const std::vector<std::string>& outputs = {});

  /// Replaces (or adds) an input channel; its dependents are recomputed on the next request.
  void set_input(ChannelPtr channel);
  /// Replaces the expression of a defined channel, or adds a definition (standard dialect)
  /// when there is none; recompiles and checks the graph.
  void set_definition(const std::string& name, const std::string& expression,
                      const std::string& unit = "");
  /// Changes a constant; only the nodes that use it are recomputed.
  void set_constant(const std::string& name, double value);

  /// Unit problems found so far (when not strict) and other notes.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept;
  /// Number of node computations since construction (inputs are not counted).
  [[nodiscard]] std::size_t evaluations() const noexcept;

  /// The graph in Graphviz DOT.
  [[nodiscard]] std::string dot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mathchan
