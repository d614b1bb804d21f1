#include "mathchan/dataset.hpp"

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

void Dataset::add(ChannelPtr channel) {
  if (!channel) throw GraphError("cannot add a null channel to a dataset");
  if (index_.contains(channel->name())) {
    throw GraphError(
        fmt::format("channel '{}' is already defined in '{}'; channel names must be "
                    "unique",
                    channel->name(), metadata_.source_path));
  }
  index_.emplace(channel->name(), channels_.size());
  channels_.push_back(std::move(channel));
}

void Dataset::put(ChannelPtr channel) {
  if (!channel) throw GraphError("cannot put a null channel into a dataset");
  if (const auto it = index_.find(channel->name()); it != index_.end()) {
    channels_[it->second] = std::move(channel);
  } else {
    add(std::move(channel));
  }
}

bool Dataset::contains(std::string_view name) const noexcept { return index_.contains(name); }

ChannelPtr Dataset::find(std::string_view name) const noexcept {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : channels_[it->second];
}

const ChannelPtr& Dataset::at(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    const std::string where =
        metadata_.source_path.empty() ? "" : fmt::format(" in '{}'", metadata_.source_path);
    throw GraphError(fmt::format("unknown channel '{}'{}{}; 'mathchan info' lists the channels",
                                 name, where, did_you_mean(nearest_names(name, names()))));
  }
  return channels_[it->second];
}

std::vector<std::string> Dataset::names() const {
  std::vector<std::string> out;
  out.reserve(channels_.size());
  for (const auto& channel : channels_) out.push_back(channel->name());
  return out;
}

}  // namespace mathchan
