#include "mathchan/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>

#include <ext/stdio_filebuf.h>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

namespace {

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

std::string temporary_name(const std::filesystem::path& target) {
  std::random_device device;
  return (target.parent_path() /
          fmt::format(".{}.tmp-{}-{:08x}", target.filename().string(), ::getpid(), device()))
      .string();
}

// Fallback for file systems without unnamed temporary files.
void write_named_temporary(const std::string& path, const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write) {
  const std::string temp = temporary_name(target);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError::CannotWrite(path, std::strerror(errno));
    try {
      write(out);
      out.flush();
    } catch (...) {
      out.close();
      std::remove(temp.c_str());
      throw;
    }
    if (!out) {
      const int saved = errno;
      out.close();
      std::remove(temp.c_str());
      throw OutputError::CannotWrite(path, saved != 0 ? std::strerror(saved) : "write failed");
    }
  }
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int sync_errno = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) {
    std::remove(temp.c_str());
    throw OutputError::CannotWrite(path, std::strerror(sync_errno));
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const int saved = errno;
    std::remove(temp.c_str());
    throw OutputError::CannotWrite(path, std::strerror(saved));
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                           const std::vector<std::string>& inputs) {
  for (const auto& input : inputs) {
    if (input == path || same_file(input, path)) throw OutputError::WouldOverwriteInput(path);
  }
  namespace fs = std::filesystem;
  const fs::path target = fs::absolute(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw OutputError::CannotWrite(path, "it is a folder");
  struct stat existing {};
  if (::stat(target.c_str(), &existing) == 0 && !S_ISREG(existing.st_mode)) {
    // A device or pipe (/dev/null, a FIFO) cannot be replaced by a rename: write it directly.
    std::ofstream out(target, std::ios::binary);
    if (!out) throw OutputError::CannotWrite(path, std::strerror(errno));
    errno = 0;
    write(out);
    out.flush();
    if (!out) {
      throw OutputError::CannotWrite(path, errno != 0 ? std::strerror(errno) : "write failed");
    }
    return;
  }
  // An unnamed file in the target's folder: a process killed while writing leaves nothing.
  const int fd = ::open(target.parent_path().c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (fd < 0) {
    write_named_temporary(path, target, write);
    return;
  }
  __gnu_cxx::stdio_filebuf<char> buffer(fd, std::ios::out | std::ios::binary);
  std::ostream out(&buffer);
  const auto fail = [&](int error) {
    buffer.close();
    throw OutputError::CannotWrite(path, error != 0 ? std::strerror(error) : "write failed");
  };
  try {
    errno = 0;
    write(out);
  } catch (...) {
    buffer.close();
    throw;
  }
  out.flush();
  if (!out) fail(errno);
  if (::fsync(fd) != 0) fail(errno);
  // Named only for the moment between link and rename.
  const std::string temp = temporary_name(target);
  const std::string self = fmt::format("/proc/self/fd/{}", fd);
  if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temp.c_str(), AT_SYMLINK_FOLLOW) != 0) {
    fail(errno);
  }
  buffer.close();
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const int saved = errno;
    std::remove(temp.c_str());
    throw OutputError::CannotWrite(path, std::strerror(saved));
  }
}

}  // namespace mathchan
