#include "mathchan/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan {

void load_plugin(const std::string& path, Registry& registry) {
  void* raw = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (raw == nullptr) {
    const char* reason = dlerror();
    throw PluginError(fmt::format("cannot load plugin '{}': {}", path,
                                  reason != nullptr ? reason : "unknown dlopen error"));
  }
  std::shared_ptr<void> handle(raw, [](void* h) { dlclose(h); });
  using AbiFn = int (*)();
  using RegisterFn = void (*)(Registry&);
  void* abi_symbol = dlsym(raw, kPluginAbiSymbol);
  void* register_symbol = dlsym(raw, kPluginRegisterSymbol);
  if (abi_symbol == nullptr || register_symbol == nullptr) {
    throw PluginError(
        fmt::format("plugin '{}' does not export '{}'; build it with "
                    "MATHCHAN_DEFINE_PLUGIN from mathchan/plugin.hpp",
                    path, abi_symbol == nullptr ? kPluginAbiSymbol : kPluginRegisterSymbol));
  }
  const int abi = reinterpret_cast<AbiFn>(abi_symbol)();
  if (abi != kPluginAbiVersion) {
    throw PluginError(
        fmt::format("plugin '{}' was built for ABI version {}, this mathchan has "
                    "version {}; rebuild the plugin against this mathchan",
                    path, abi, kPluginAbiVersion));
  }
  // Register into a scratch registry first so a throwing or clashing plugin changes nothing.
  Registry scratch;
  try {
    reinterpret_cast<RegisterFn>(register_symbol)(scratch);
  } catch (const std::exception& e) {
    throw PluginError(
        fmt::format("plugin '{}' failed to register its operators: {}; none of "
                    "them was loaded",
                    path, e.what()));
  } catch (...) {
    // A plugin is foreign code: whatever it throws must not take mathchan down.
    throw PluginError(
        fmt::format("plugin '{}' failed to register its operators: it threw an "
                    "exception that is not a std::exception; none of them was "
                    "loaded",
                    path));
  }
  for (const auto& name : scratch.names()) {
    if (registry.contains(name)) {
      throw PluginError(
          fmt::format("plugin '{}' registers operator '{}', which is already "
                      "registered; rename it in the plugin",
                      path, name));
    }
  }
  for (const auto& name : scratch.names()) {
    Operator op = *scratch.find(name);
    op.origin = path;
    registry.add(std::move(op));
  }
  registry.keep_alive(std::move(handle));
}

std::vector<std::string> load_plugin_directory(const std::string& directory, Registry& registry) {
  namespace fs = std::filesystem;
  std::vector<std::string> warnings;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    warnings.push_back(
        fmt::format("plugin folder '{}' does not exist or is not a folder", directory));
    return warnings;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    try {
      load_plugin(file, registry);
    } catch (const Error& e) {
      warnings.emplace_back(e.what());
    }
  }
  return warnings;
}

}  // namespace mathchan
