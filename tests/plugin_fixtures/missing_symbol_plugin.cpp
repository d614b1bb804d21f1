// Deliberately broken: exports the ABI version but no register function.
#include "mathchan/plugin.hpp"

extern "C" __attribute__((visibility("default"))) int mathchan_plugin_abi_version() {
  return mathchan::kPluginAbiVersion;
}
