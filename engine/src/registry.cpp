#include "mathchan/registry.hpp"

#include <set>

#include <fmt/format.h>

#include "mathchan/error.hpp"
#include "mathchan/units.hpp"

namespace mathchan {

bool Parameters::contains(std::string_view name) const noexcept {
  return values_.find(name) != values_.end();
}

double Parameters::number(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw OperatorError(fmt::format("missing parameter '{}'", name));
  if (const auto* value = std::get_if<double>(&it->second)) return *value;
  throw OperatorError(fmt::format("parameter '{}' must be a number, got '{}'", name,
                                  std::get<std::string>(it->second)));
}

const std::string& Parameters::text(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw OperatorError(fmt::format("missing parameter '{}'", name));
  if (const auto* value = std::get_if<std::string>(&it->second)) return *value;
  throw OperatorError(
      fmt::format("parameter '{}' must be a text, got {}", name, std::get<double>(it->second)));
}

std::string to_string(const ParamValue& value) {
  if (const auto* number = std::get_if<double>(&value)) return fmt::format("{}", *number);
  return std::get<std::string>(value);
}

void Registry::add(Operator op) {
  const std::string& name = op.info.name;
  if (name.empty()) throw OperatorError("an operator needs a name; got an empty one");
  if (!op.fn) throw OperatorError(fmt::format("operator '{}' has no function", name));
  if (operators_.contains(name)) throw OperatorError::DuplicateOperator(name);
  std::set<std::string> seen;
  for (const auto& input : op.info.inputs) {
    if (!seen.insert(input.name).second) {
      throw OperatorError(fmt::format("operator '{}' names input '{}' twice", name, input.name));
    }
  }
  for (const auto& param : op.info.params) {
    if (!seen.insert(param.name).second) {
      throw OperatorError(
          fmt::format("operator '{}' names parameter '{}' twice", name, param.name));
    }
  }
  operators_.emplace(name, std::move(op));
}

bool Registry::contains(std::string_view name) const noexcept {
  return operators_.find(name) != operators_.end();
}

const Operator* Registry::find(std::string_view name) const noexcept {
  const auto it = operators_.find(name);
  return it == operators_.end() ? nullptr : &it->second;
}

const Operator& Registry::at(std::string_view name) const {
  if (const Operator* op = find(name)) return *op;
  throw OperatorError::UnknownOperator(name, nearest_names(name, names()));
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  out.reserve(operators_.size());
  for (const auto& [name, op] : operators_) out.push_back(name);
  return out;
}

namespace {

// An input whose unit differs from the one the operator expects is converted; an input without
// a unit (or with a unit mathchan does not know) is taken to be in the expected unit.
ChannelPtr to_expected_unit(std::string_view op, const InputSpec& spec, const ChannelPtr& input) {
  if (spec.unit.empty() || input->unit().empty() || input->unit() == spec.unit ||
      !parse_unit(input->unit())) {
    return input;
  }
  UnitConversion conversion;
  try {
    conversion = unit_conversion(input->unit(), spec.unit);
  } catch (const OperatorError& e) {
    throw OperatorError(fmt::format("operator '{}': input '{}' (channel '{}'): {}", op, spec.name,
                                    input->name(), e.what()));
  }
  if (conversion.is_identity()) return input;
  std::vector<double> values(input->values().begin(), input->values().end());
  for (double& v : values) v = conversion.apply(v);
  ChannelInfo info = input->info();
  info.unit = spec.unit;
  return Channel::create(std::move(info), input->time_base(), std::move(values));
}

}  // namespace

OperatorResult Registry::call(std::string_view name, std::vector<ChannelPtr> inputs,
                              const std::map<std::string, ParamValue, std::less<>>& params) const {
  const Operator& op = at(name);
  std::size_t required = 0;
  for (const auto& input : op.info.inputs) required += input.optional ? 0 : 1;
  if (inputs.size() < required || inputs.size() > op.info.inputs.size()) {
    throw OperatorError::WrongInputCount(name, required, inputs.size());
  }
  inputs.resize(op.info.inputs.size());
  for (std::size_t i = 0; i < required; ++i) {
    if (!inputs[i]) {
      throw OperatorError(
          fmt::format("operator '{}': input '{}' is missing", name, op.info.inputs[i].name));
    }
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i]) inputs[i] = to_expected_unit(name, op.info.inputs[i], inputs[i]);
  }
  OperatorArgs args{std::move(inputs), {}};
  std::vector<std::string> known;
  for (const auto& spec : op.info.params) {
    known.push_back(spec.name);
    args.params.set(spec.name, spec.default_value);
  }
  for (const auto& [key, value] : params) {
    const auto spec = std::find_if(op.info.params.begin(), op.info.params.end(),
                                   [&key = key](const ParamSpec& s) { return s.name == key; });
    if (spec == op.info.params.end()) {
      throw OperatorError::UnknownParameter(name, key, nearest_names(key, known));
    }
    if (spec->default_value.index() != value.index()) {
      throw OperatorError(
          fmt::format("operator '{}': parameter '{}' must be a {}, got '{}'", name, key,
                      std::holds_alternative<double>(spec->default_value) ? "number" : "text",
                      to_string(value)));
    }
    args.params.set(key, value);
  }
  return op.fn(args);
}

std::string Registry::markdown() const {
  std::string out =
      "# Operator reference\n\n"
      "Generated by `mathchan operators --markdown` from the operators' own metadata; do not "
      "edit by hand.\n";
  std::string group;
  std::map<std::string, std::vector<const Operator*>> by_group;
  for (const auto& [name, op] : operators_) by_group[op.info.group].push_back(&op);
  for (const auto& [group_name, ops] : by_group) {
    out += fmt::format("\n## {}\n", group_name.empty() ? "other" : group_name);
    for (const Operator* op : ops) {
      const OperatorInfo& info = op->info;
      out += fmt::format("\n### `{}`\n\n{}\n", info.name, info.summary);
      if (!info.details.empty()) out += "\n" + info.details + "\n";
      if (!info.inputs.empty()) {
        out += "\n| input | unit | description |\n|---|---|---|\n";
        for (const auto& input : info.inputs) {
          out +=
              fmt::format("| `{}`{} | {} | {} |\n", input.name, input.optional ? " (optional)" : "",
                          input.unit.empty() ? "any" : input.unit, input.description);
        }
      }
      if (!info.params.empty()) {
        out += "\n| parameter | unit | default | description |\n|---|---|---|---|\n";
        for (const auto& param : info.params) {
          out += fmt::format("| `{}` | {} | `{}` | {} |\n", param.name,
                             param.unit.empty() ? "-" : param.unit, to_string(param.default_value),
                             param.description);
        }
      }
      if (!info.output_unit.empty()) {
        out += fmt::format("\nOutput unit: {}.\n", info.output_unit == "=input"
                                                       ? "that of the first input"
                                                       : "`" + info.output_unit + "`");
      }
    }
  }
  return out;
}

}  // namespace mathchan
