#include "log_session.hpp"

#include <fmt/format.h>

#include "batch.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

ChannelSet load_channel_set(const std::vector<std::string>& paths) {
  ChannelSet set;
  set.paths = paths;
  if (!paths.empty()) set.files = load_channel_files(paths);
  return set;
}

LogSession::LogSession(const Registry& registry, const std::string& path,
                       const ChannelSet& channels, const ReadOptions& read)
    : path_(path) {
  for (const auto& file : channels.files) channel_paths_.push_back(file.path);
  Dataset log = read_log(path, batch_read_options(read));
  reader_warnings_ = log.metadata().warnings;
  graph_ = std::make_unique<Graph>(registry, std::move(log), channels.files);
}

ChannelPtr LogSession::channel(const std::string& name) { return graph_->channel(name); }

Dataset& LogSession::dataset() {
  if (!evaluated_) evaluated_ = std::make_unique<Dataset>(graph_->evaluate());
  return *evaluated_;
}

ChannelPtr LogSession::condition(const std::string& expression) {
  const std::string name = fmt::format("where_condition_{}", ++conditions_);
  graph_->set_definition(name, expression);
  return graph_->channel(name);
}

std::vector<std::string> LogSession::warnings() const {
  std::vector<std::string> all = reader_warnings_;
  for (const auto& warning : graph_->warnings()) all.push_back(warning);
  return all;
}

std::vector<ProvenanceEntry> LogSession::provenance() const {
  std::vector<ProvenanceEntry> entries{{"log", path_, sha256_of_file(path_)}};
  for (const auto& file : channel_paths_) {
    entries.push_back({"channels", file, sha256_of_file(file)});
  }
  return entries;
}

}  // namespace mathchan::cli
