#pragma once

#include <string>
#include <vector>

#include "mathchan/export.hpp"
#include "mathchan/registry.hpp"

/// The plugin ABI. A plugin is a shared object exporting exactly these two C symbols:
///   int  mathchan_plugin_abi_version(void);              // must return kPluginAbiVersion
///   void mathchan_plugin_register(mathchan::Registry&);  // adds the plugin's operators
/// Use MATHCHAN_DEFINE_PLUGIN(register_fn) in one source file of the plugin.
namespace mathchan {

/// Bumped whenever a type in engine/include/mathchan/ changes layout.
inline constexpr int kPluginAbiVersion = 2;

inline constexpr const char* kPluginAbiSymbol = "mathchan_plugin_abi_version";
inline constexpr const char* kPluginRegisterSymbol = "mathchan_plugin_register";

/// Loads one plugin into `registry`. Throws PluginError naming the file and the problem (cannot
/// open, missing symbol, wrong ABI version, register threw); the registry is left unchanged
/// then.
MATHCHAN_API void load_plugin(const std::string& path, Registry& registry);

/// Loads every `*.so` in `directory` (sorted by name); a broken plugin becomes a warning in the
/// returned list and the rest still loads. A missing directory is a warning too.
[[nodiscard]] MATHCHAN_API std::vector<std::string> load_plugin_directory(
    const std::string& directory, Registry& registry);

}  // namespace mathchan

#define MATHCHAN_DEFINE_PLUGIN(register_fn)                                             \
  extern "C" __attribute__((visibility("default"))) int mathchan_plugin_abi_version() { \
    return ::mathchan::kPluginAbiVersion;                                               \
  }                                                                                     \
  extern "C" __attribute__((visibility("default"))) void mathchan_plugin_register(      \
      ::mathchan::Registry& registry) {                                                 \
    register_fn(registry);                                                              \
  }
