// Deliberately broken: registers an operator whose name a built-in group already uses.
#include "mathchan/plugin.hpp"

namespace {

void register_duplicate(mathchan::Registry& registry) {
  mathchan::OperatorInfo info;
  info.name = "derivative";
  info.group = "broken";
  info.summary = "Return nothing";
  registry.add({info, [](const mathchan::OperatorArgs&) { return mathchan::OperatorResult{}; }});
}

}  // namespace

MATHCHAN_DEFINE_PLUGIN(register_duplicate)
