// Deliberately broken: its register function throws something that is not a std::exception.
#include "mathchan/plugin.hpp"

namespace {

void register_non_standard(mathchan::Registry&) { throw 42; }

}  // namespace

MATHCHAN_DEFINE_PLUGIN(register_non_standard)
