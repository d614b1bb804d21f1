#include "mathchan/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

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
  const int fd = ::open(temp.c_str(), O_RDONLY);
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

}  // namespace mathchan
