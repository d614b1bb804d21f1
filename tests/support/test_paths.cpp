#include "support/test_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace mathchan::test {

std::optional<std::string> shared_dir() {
  const std::filesystem::path dir(MATHCHAN_SHARED_DIR);
  if (std::filesystem::is_directory(dir)) return std::filesystem::canonical(dir).string();
  return std::nullopt;
}

std::string source_dir() { return MATHCHAN_SOURCE_DIR; }

std::string plugin_build_dir() { return MATHCHAN_PLUGIN_BUILD_DIR; }

std::string make_temp_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "mathchan-test-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

std::optional<nlohmann::json> numerics() {
  const auto dir = shared_dir();
  if (!dir) return std::nullopt;
  std::ifstream in(*dir + "/reference/numerics.json");
  if (!in) return std::nullopt;
  return nlohmann::json::parse(in);
}

std::optional<nlohmann::json> numerics_case(const std::string& name) {
  const auto all = numerics();
  if (!all) return std::nullopt;
  for (const auto& c : all->at("cases")) {
    if (c.at("name") == name) return c;
  }
  throw std::runtime_error("numerics.json has no case '" + name + "'");
}

}  // namespace mathchan::test
