#include "input_files.hpp"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan::cli {

namespace {

namespace fs = std::filesystem;

bool is_log_name(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".vbo" || ext == ".csv";
}

std::vector<std::string> folder_logs(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && is_log_name(entry.path()))
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> glob_matches(const std::string& pattern) {
  glob_t matches{};
  std::vector<std::string> files;
  if (glob(pattern.c_str(), 0, nullptr, &matches) == 0) {
    for (std::size_t i = 0; i < matches.gl_pathc; ++i) files.emplace_back(matches.gl_pathv[i]);
  }
  globfree(&matches);
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<std::string> expand_inputs(const std::vector<std::string>& arguments) {
  std::vector<std::string> files;
  std::set<std::string> seen;
  auto add = [&](const std::string& file) {
    std::error_code ec;
    const auto key = fs::weakly_canonical(file, ec).string();
    if (seen.insert(ec ? file : key).second) files.push_back(file);
  };
  for (const auto& argument : arguments) {
    std::error_code ec;
    if (fs::is_directory(argument, ec)) {
      const auto logs = folder_logs(argument);
      if (logs.empty()) {
        throw UsageError(fmt::format(
            "folder '{}' holds no log (*.vbo, *.csv); name the files or another folder", argument));
      }
      for (const auto& log : logs) add(log);
    } else if (fs::exists(argument, ec)) {
      add(argument);
    } else if (argument.find_first_of("*?[") != std::string::npos) {
      const auto matches = glob_matches(argument);
      if (matches.empty()) {
        throw UsageError(
            fmt::format("pattern '{}' matches no file; check the folder and the "
                        "spelling, or quote it only when mathchan should expand it",
                        argument));
      }
      for (const auto& match : matches) add(match);
    } else {
      throw UsageError(fmt::format(
          "input '{}' does not exist; name a log file, a folder or a pattern", argument));
    }
  }
  return files;
}

bool is_log_file_name(const std::string& name) { return is_log_name(name); }

bool names_several(const std::string& argument) {
  std::error_code ec;
  if (fs::is_directory(argument, ec)) return true;
  return !fs::exists(argument, ec) && argument.find_first_of("*?[") != std::string::npos;
}

}  // namespace mathchan::cli
