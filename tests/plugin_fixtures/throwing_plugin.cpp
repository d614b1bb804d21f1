// Deliberately broken: its register function adds one operator and then throws.
#include <stdexcept>

#include "mathchan/plugin.hpp"

namespace {

void register_throwing(mathchan::Registry& registry) {
  mathchan::OperatorInfo info;
  info.name = "half_registered";
  info.group = "broken";
  info.summary = "Return nothing";
  registry.add({info, [](const mathchan::OperatorArgs&) { return mathchan::OperatorResult{}; }});
  throw std::runtime_error("calibration table 'gains.csv' not found");
}

}  // namespace

MATHCHAN_DEFINE_PLUGIN(register_throwing)
