#include <map>
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"

namespace mathchan::cli {

namespace {

nlohmann::json to_json(const ParamValue& value) {
  if (const auto* number = std::get_if<double>(&value)) return *number;
  return std::get<std::string>(value);
}

nlohmann::json to_json(const Operator& op) {
  const OperatorInfo& info = op.info;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& input : info.inputs) {
    inputs.push_back({{"name", input.name},
                      {"unit", input.unit},
                      {"optional", input.optional},
                      {"description", input.description}});
  }
  nlohmann::json params = nlohmann::json::array();
  for (const auto& param : info.params) {
    params.push_back({{"name", param.name},
                      {"unit", param.unit},
                      {"default", to_json(param.default_value)},
                      {"description", param.description}});
  }
  return {{"name", info.name},  {"group", info.group},  {"summary", info.summary},
          {"inputs", inputs},   {"parameters", params}, {"output_unit", info.output_unit},
          {"origin", op.origin}};
}

}  // namespace

Command operators_command() {
  return {"operators", "List the registered operators (--markdown writes the reference)",
          [](CLI::App& app, Context& context) -> Action {
            auto markdown = std::make_shared<bool>(false);
            auto json = std::make_shared<bool>(false);
            app.add_flag("--markdown", *markdown, "Print the operator reference in markdown");
            app.add_flag("--json", *json, "Print the operators as JSON");
            return [markdown, json, &context]() {
              const Registry& registry = context.registry;
              if (verbose(context)) {
                std::map<std::string, std::size_t> origins;
                for (const auto& name : registry.names()) ++origins[registry.find(name)->origin];
                std::string counts;
                for (const auto& [origin, count] : origins) {
                  counts += fmt::format("{}{} {}{}", counts.empty() ? "" : ", ", count,
                                        origin == "built-in" ? "" : "from ", origin);
                }
                note(context, fmt::format("{} registered ({})",
                                          count_text(registry.names().size(), "operator"), counts));
              }
              if (*markdown) {
                context.out << registry.markdown();
                return 0;
              }
              if (*json) {
                nlohmann::json list = nlohmann::json::array();
                for (const auto& name : registry.names())
                  list.push_back(to_json(*registry.find(name)));
                context.out << list.dump(2) << '\n';
                return 0;
              }
              std::size_t width = 0;
              for (const auto& name : registry.names()) width = std::max(width, name.size());
              for (const auto& name : registry.names()) {
                const Operator& op = *registry.find(name);
                context.out << name << std::string(width + 2 - name.size(), ' ') << op.info.summary;
                if (op.origin != "built-in") context.out << "  [" << op.origin << "]";
                context.out << '\n';
              }
              return 0;
            };
          }};
}

}  // namespace mathchan::cli
