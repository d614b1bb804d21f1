// Deliberately broken: claims an ABI version this mathchan does not have.
#include "mathchan/registry.hpp"

extern "C" __attribute__((visibility("default"))) int mathchan_plugin_abi_version() { return 9999; }
extern "C" __attribute__((visibility("default"))) void mathchan_plugin_register(
    mathchan::Registry&) {}
