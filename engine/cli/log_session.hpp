#pragma once

#include <cstddef>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "command.hpp"
#include "mathchan/channel_file.hpp"
#include "mathchan/dataset.hpp"
#include "mathchan/graph.hpp"
#include "mathchan/log_io.hpp"
#include "mathchan/registry.hpp"
#include "mathchan/report.hpp"

namespace mathchan::cli {

/// Channel files named with -c, parsed once and shared by every log of a batch.
struct ChannelSet {
  std::vector<std::string> paths;  ///< as named on the command line
  std::vector<ChannelFile> files;  ///< parsed, includes first
};

/// Parses the -c files (FileError / ExpressionError with file:line:column), noting each with -v.
[[nodiscard]] ChannelSet load_channel_set(const Context& context,
                                          const std::vector<std::string>& paths);

/// One log read and joined with the channel files' definitions.
class LogSession {
 public:
  /// Reads `path` with read_input_log() and builds the channel graph of `channels` over it with
  /// the context's registry. Throws FileError for an unreadable or malformed log, GraphError /
  /// ExpressionError for the definitions.
  LogSession(const Context& context, const std::string& path, const ChannelSet& channels);

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// An input channel or a defined one, evaluated on demand; GraphError with the nearest names.
  [[nodiscard]] ChannelPtr channel(const std::string& name);
  /// Every input channel plus every definition, evaluated.
  [[nodiscard]] Dataset& dataset();
  /// A condition (an expression, e.g. "velocity > 20 && sats_count >= 6") as a 0/1 channel.
  /// Throws ExpressionError pointing into the condition text.
  [[nodiscard]] ChannelPtr condition(const std::string& expression);
  /// What the reader noticed and repaired in the log, then the graph's unit warnings so far
  /// (more may come as channels are evaluated).
  [[nodiscard]] std::vector<std::string> warnings() const;
  /// The log's and the channel files' SHA-256, for a report's provenance.
  [[nodiscard]] std::vector<ProvenanceEntry> provenance() const;
  /// With -v, notes how many defined channels and conditions were evaluated so far, the graph
  /// nodes computed and the time it took; nothing when none was.
  void note_evaluation() const;

 private:
  const Context& context_;
  std::string path_;
  std::vector<std::string> channel_paths_;
  std::vector<std::string> reader_warnings_;
  std::unique_ptr<Graph> graph_;
  std::unique_ptr<Dataset> evaluated_;
  int conditions_ = 0;
  std::set<std::string> defined_;    ///< the channel files' definitions
  std::set<std::string> requested_;  ///< definitions evaluated so far
  double evaluation_seconds_ = 0.0;
};

}  // namespace mathchan::cli
