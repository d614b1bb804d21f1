#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/export.hpp"
#include "mathchan/time_defects.hpp"

namespace mathchan {

/// A section of a source file kept verbatim (e.g. `[laptiming]`, `[AVI]`).
struct RawSection {
  std::string name;  ///< as written, without brackets
  std::vector<std::string> lines;
};

/// What is known about the file a dataset came from.
struct FileMetadata {
  std::string source_path;
  std::string format;    ///< "vbo", "csv", "simulated", ...
  std::string producer;  ///< "vbox", "racebox", "racechrono", "aim", "harrys", "unknown", ...
  std::vector<std::string> header_lines;  ///< e.g. the "File created on ..." line
  std::vector<std::string> comments;      ///< free text of a [comments] section
  std::vector<RawSection> unknown_sections;
  std::vector<std::string> warnings;  ///< everything the reader noticed and repaired
  TimeDefects time_defects;           ///< the reader's report on the time column
  std::map<std::string, std::string> attributes;
};

/// Channels in file order plus the file's metadata. Names are unique.
class MATHCHAN_API Dataset {
 public:
  Dataset() = default;
  explicit Dataset(FileMetadata metadata) : metadata_(std::move(metadata)) {}

  /// Appends a channel; throws GraphError when the name is taken.
  void add(ChannelPtr channel);
  /// Replaces the channel of the same name, or appends it.
  void put(ChannelPtr channel);

  [[nodiscard]] bool contains(std::string_view name) const noexcept;
  /// Null when there is no such channel.
  [[nodiscard]] ChannelPtr find(std::string_view name) const noexcept;
  /// Throws GraphError naming the nearest existing channels when there is no such channel.
  [[nodiscard]] const ChannelPtr& at(std::string_view name) const;

  [[nodiscard]] const std::vector<ChannelPtr>& channels() const noexcept { return channels_; }
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::size_t size() const noexcept { return channels_.size(); }
  [[nodiscard]] bool empty() const noexcept { return channels_.empty(); }

  [[nodiscard]] const FileMetadata& metadata() const noexcept { return metadata_; }
  [[nodiscard]] FileMetadata& metadata() noexcept { return metadata_; }

 private:
  std::vector<ChannelPtr> channels_;
  std::map<std::string, std::size_t, std::less<>> index_;
  FileMetadata metadata_;
};

}  // namespace mathchan
