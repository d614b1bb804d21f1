#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace mathchan::io {

/// A read-only view of a whole file: memory-mapped (no copy of the text), or empty.
class MappedFile {
 public:
  /// Throws FileError naming `path` when it is missing, a folder or unreadable.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  [[nodiscard]] std::string_view text() const noexcept { return {data_, size_}; }
  /// Tells the kernel the whole pages inside [begin, end) are no longer needed in this
  /// process's memory (they are read again from the page cache if touched).
  void release(std::size_t begin, std::size_t end) const noexcept;

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace mathchan::io
