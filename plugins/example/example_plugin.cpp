// A complete operator plugin in one file: one operator, its metadata, and the two exported
// symbols (MATHCHAN_DEFINE_PLUGIN). Copy this folder to start a plugin of your own.
#include <vector>

#include "mathchan/channel.hpp"
#include "mathchan/plugin.hpp"
#include "mathchan/registry.hpp"

namespace {

mathchan::Operator example_scale_operator() {
  mathchan::OperatorInfo info;
  info.name = "example_scale";
  info.group = "example";
  info.summary = "Multiply a channel by a constant factor and add an offset";
  info.details =
      "y = factor · x + offset, sample by sample; NaN stays NaN. A template for plugins.";
  info.inputs = {{"x", "", "channel to scale", false}};
  info.params = {{"factor", "", 1.0, "multiplier"},
                 {"offset", "", 0.0, "added after scaling, in the unit of x"}};
  info.output_unit = "=input";
  return {std::move(info), [](const mathchan::OperatorArgs& args) {
            const mathchan::ChannelPtr& x = args.inputs.at(0);
            const double factor = args.params.number("factor");
            const double offset = args.params.number("offset");
            std::vector<double> y(x->values().begin(), x->values().end());
            for (double& v : y) v = factor * v + offset;
            mathchan::ChannelInfo out;
            out.name = "example_scale(" + x->name() + ")";
            out.unit = x->unit();
            return mathchan::OperatorResult{
                {mathchan::Channel::create(std::move(out), x->time_base(), std::move(y))}, {}};
          }};
}

void register_example(mathchan::Registry& registry) { registry.add(example_scale_operator()); }

}  // namespace

MATHCHAN_DEFINE_PLUGIN(register_example)
