#include <map>
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "mathchan/graph.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

namespace {

std::string_view kind_name(GraphNode::Kind kind) {
  switch (kind) {
    case GraphNode::Kind::kInput:
      return "input";
    case GraphNode::Kind::kChannel:
      return "channel";
    case GraphNode::Kind::kExpression:
      return "expression";
    case GraphNode::Kind::kConversion:
      return "conversion";
    case GraphNode::Kind::kOperator:
      return "operator";
  }
  return "input";
}

}  // namespace

Command graph_command() {
  return {"graph", "Show the channel graph of channel files (--dot for Graphviz)",
          [](CLI::App& app, Context& context) -> Action {
            struct Options {
              std::vector<std::string> files;
              std::string log;
              std::vector<std::string> constants;
              bool dot = false;
              bool json = false;
            };
            auto o = std::make_shared<Options>();
            add_channel_file_option(app, o->files, "Channel file (repeatable)")->required();
            app.add_option("log", o->log,
                           "Log whose channels are the inputs (optional): names are then "
                           "checked against it and its channels shown with their units")
                ->type_name("LOG");
            app.add_option("--const", o->constants, "Override a constant: name=value")
                ->type_name("NAME=VALUE");
            app.add_flag("--dot", o->dot, "Print the graph in Graphviz DOT");
            app.add_flag("--json", o->json, "Print the nodes as JSON");
            return [o, &context]() {
              GraphOptions options;
              for (const auto& text : o->constants) {
                options.constants.insert(parse_constant_assignment(text));
              }
              // Without a log every name that no file defines stands for an input channel.
              options.unresolved_as_inputs = o->log.empty();
              Dataset log = o->log.empty() ? Dataset{} : read_input_log(context, o->log);
              std::vector<ChannelFile> files = read_channel_files(context, o->files);
              const Stopwatch watch;
              const Graph graph(context.registry, std::move(log), std::move(files), options);
              if (verbose(context)) {
                const double seconds = watch.seconds();
                std::map<std::string_view, std::size_t> kinds;
                const auto all = graph.nodes();
                for (const auto& node : all) ++kinds[kind_name(node.kind)];
                std::string counts;
                for (const auto& [kind, count] : kinds) {
                  counts +=
                      fmt::format("{}{}", counts.empty() ? "" : ", ", count_text(count, kind));
                }
                note(context, fmt::format("built the graph in {:.3f} s: {} ({})", seconds,
                                          count_text(all.size(), "node"), counts));
              }
              if (o->dot) {
                context.out << graph.dot();
                return 0;
              }
              const auto nodes = graph.nodes();
              if (o->json) {
                nlohmann::json list = nlohmann::json::array();
                for (const auto& node : nodes) {
                  list.push_back({{"id", node.id},
                                  {"kind", kind_name(node.kind)},
                                  {"label", node.label},
                                  {"inputs", node.children},
                                  {"where", node.where.str()}});
                }
                context.out << list.dump(2) << '\n';
                return 0;
              }
              for (const auto& node : nodes) {
                if (node.kind == GraphNode::Kind::kInput) continue;
                std::string inputs;
                for (const auto& child : node.children) {
                  inputs += (inputs.empty() ? "" : ", ") + (child.empty() ? "-" : child);
                }
                context.out << node.id << "  (" << kind_name(node.kind) << ")  <- " << inputs;
                if (node.kind != GraphNode::Kind::kChannel)
                  context.out << "  [" << node.label << "]";
                context.out << '\n';
              }
              return 0;
            };
          }};
}

}  // namespace mathchan::cli
