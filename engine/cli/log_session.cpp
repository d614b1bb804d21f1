#include "log_session.hpp"

#include <fmt/format.h>

#include "diagnostics.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

ChannelSet load_channel_set(const Context& context, const std::vector<std::string>& paths) {
  ChannelSet set;
  set.paths = paths;
  if (!paths.empty()) set.files = read_channel_files(context, paths);
  return set;
}

LogSession::LogSession(const Context& context, const std::string& path, const ChannelSet& channels)
    : context_(context), path_(path) {
  for (const auto& file : channels.files) channel_paths_.push_back(file.path);
  Dataset log = read_input_log(context, path);
  reader_warnings_ = log.metadata().warnings;
  graph_ = std::make_unique<Graph>(context.registry, std::move(log), channels.files);
  for (auto& name : graph_->definitions()) defined_.insert(std::move(name));
}

ChannelPtr LogSession::channel(const std::string& name) {
  const Stopwatch watch;
  ChannelPtr channel = graph_->channel(name);
  evaluation_seconds_ += watch.seconds();
  if (defined_.contains(name)) requested_.insert(name);
  return channel;
}

Dataset& LogSession::dataset() {
  if (!evaluated_) {
    const Stopwatch watch;
    evaluated_ = std::make_unique<Dataset>(graph_->evaluate());
    evaluation_seconds_ += watch.seconds();
    requested_.insert(defined_.begin(), defined_.end());
  }
  return *evaluated_;
}

ChannelPtr LogSession::condition(const std::string& expression) {
  const std::string name = fmt::format("where_condition_{}", ++conditions_);
  graph_->set_definition(name, expression);
  const Stopwatch watch;
  ChannelPtr channel = graph_->channel(name);
  evaluation_seconds_ += watch.seconds();
  return channel;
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

void LogSession::note_evaluation() const {
  if (requested_.empty() && conditions_ == 0 && graph_->evaluations() == 0) return;
  std::string what = count_text(requested_.size(), "defined channel");
  if (conditions_ > 0) {
    what += " and " + count_text(static_cast<std::size_t>(conditions_), "condition");
  }
  cli::note_evaluation(context_, path_, what, graph_->evaluations(), evaluation_seconds_);
}

}  // namespace mathchan::cli
