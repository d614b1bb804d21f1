#include "mathchan/graph.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "huge_pages.hpp"
#include "mathchan/units.hpp"

namespace mathchan {

namespace {

using Kind = GraphNode::Kind;

bool is_identifier(std::string_view text) {
  if (text.empty() || !(std::isalpha(static_cast<unsigned char>(text[0])) != 0 || text[0] == '_')) {
    return false;
  }
  return std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

std::optional<double> parse_number(std::string_view text) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last) return std::nullopt;
  return value;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string describe_time_base(const TimeBasePtr& time) {
  return fmt::format("{} samples at {:.4g} Hz", time->size(), time->median_rate_hz());
}

std::string dot_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

struct Graph::Impl {
  struct Node {
    Kind kind = Kind::kInput;
    std::string id;
    std::string label;
    std::vector<std::string> children;
    std::string signature;
    std::shared_ptr<const Expression> expression;
    const ChannelDef* def = nullptr;
    std::string unit;  // conversion target
    std::string op;
    std::map<std::string, ParamValue, std::less<>> params;
    std::vector<std::string> constants_used;
    SourceLocation where;
  };
  struct Cached {
    std::string key;
    ChannelPtr value;
    std::uint64_t serial = 0;
  };

  const Registry* registry = nullptr;
  Dataset inputs;
  std::map<std::string, std::uint64_t, std::less<>> input_serials;
  std::vector<ChannelDef> defs;
  std::vector<ConstantDef> constants;
  std::map<std::string, double, std::less<>> constant_values;
  std::map<std::string, std::string, std::less<>> aliases;
  GraphOptions options;

  std::map<std::string, Node, std::less<>> nodes;
  std::vector<std::string> order;
  std::map<std::string, Cached, std::less<>> cache;
  // Cache key -> the node whose cached value was computed under it (checked on use: that node
  // may have been recomputed since).
  std::map<std::string, std::string, std::less<>> computed_under;
  std::vector<std::string> warnings;
  std::set<std::string> warned;
  std::size_t evaluations = 0;
  std::uint64_t next_serial = 1;

  void warn(const std::string& message) {
    if (options.strict) throw GraphError(message + " (an error because of --strict)");
    if (warned.insert(message).second) warnings.push_back(message);
  }

  const ChannelDef* find_def(std::string_view name) const {
    for (const auto& def : defs) {
      if (def.name == name) return &def;
    }
    return nullptr;
  }

  std::vector<std::string> known_names() const {
    std::vector<std::string> names = inputs.names();
    for (const auto& def : defs) names.push_back(def.name);
    for (const auto& [alias, channel] : aliases) names.push_back(alias);
    return names;
  }

  ExpressionOptions expression_options(Dialect dialect, const SourceLocation& where) const {
    ExpressionOptions o;
    o.dialect = dialect;
    o.constants = constant_values;
    o.aliases = aliases;
    const Registry* reg = registry;
    o.is_operator = [reg](std::string_view name) { return reg->contains(name); };
    o.location = where;
    return o;
  }

  std::string resolve_alias(const std::string& name, Dialect dialect) const {
    if (const auto it = aliases.find(name); it != aliases.end()) return it->second;
    if (dialect == Dialect::kVbox) {
      for (const auto& [alias, channel] : aliases) {
        if (lower(alias) == lower(name)) return channel;
      }
    }
    return name;
  }

  // The node id of a channel (input or definition), or a GraphError naming the nearest names.
  std::string channel_node(const std::string& channel, const SourceLocation& where) {
    if (inputs.contains(channel) || find_def(channel) != nullptr) return channel;
    if (options.unresolved_as_inputs) {
      if (!nodes.contains(channel)) {
        Node node;
        node.kind = Kind::kInput;
        node.id = channel;
        node.label = "not in a log";
        node.signature = "unresolved";
        node.where = where;
        add_node(std::move(node));
      }
      return channel;
    }
    throw GraphError(
        fmt::format("{}: unknown channel '{}'{}; check the spelling, or define it "
                    "in a channel file",
                    where.str(), channel, did_you_mean(nearest_names(channel, known_names()))));
  }

  Node& add_node(Node node) {
    const std::string id = node.id;
    if (!nodes.contains(id)) order.push_back(id);
    return nodes[id] = std::move(node);
  }

  void compile_expression(const std::string& id, const std::string& text, Dialect dialect,
                          const SourceLocation& where, const ChannelDef* def) {
    auto expression = std::make_shared<const Expression>(text, expression_options(dialect, where));
    Node node;
    node.kind = def != nullptr ? Kind::kChannel : Kind::kExpression;
    node.id = id;
    node.label = text;
    node.def = def;
    node.where = where;
    for (const auto& ref : expression->references()) {
      const std::string target = channel_node(ref.channel, expression->location_of(ref.offset));
      if (ref.unit.empty()) {
        node.children.push_back(target);
        continue;
      }
      const std::string conversion = fmt::format("{}[{}]", target, ref.unit);
      if (!nodes.contains(conversion)) {
        Node conv;
        conv.kind = Kind::kConversion;
        conv.id = conversion;
        conv.label = ref.unit;
        conv.unit = ref.unit;
        conv.children = {target};
        conv.signature = "conversion:" + ref.unit;
        conv.where = expression->location_of(ref.offset);
        add_node(std::move(conv));
      }
      node.children.push_back(conversion);
    }
    std::size_t call_number = 0;
    for (const auto& call : expression->calls()) {
      node.children.push_back(compile_call(id, ++call_number, call, *expression, dialect));
    }
    std::string signature =
        fmt::format("expression:{}:{}", to_string(dialect), expression->compiled_text());
    for (const auto& [name, value] : expression->used_constants()) {
      signature += fmt::format(";{}={}", name, value);
      node.constants_used.push_back(name);
    }
    if (def != nullptr) {
      signature += fmt::format(";unit={};convention={};description={}", def->unit,
                               to_string(def->convention), def->description);
    }
    node.signature = std::move(signature);
    node.expression = std::move(expression);
    add_node(std::move(node));
  }

  ParamValue parameter_value(const ParamSpec& spec, const CallArgument& arg, const std::string& op,
                             const SourceLocation& where,
                             std::vector<std::string>& constants_used) const {
    const std::string& text = arg.text;
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
      return text.substr(1, text.size() - 2);
    }
    if (const auto number = parse_number(text)) return *number;
    if (const auto it = constant_values.find(text); it != constant_values.end()) {
      constants_used.push_back(text);
      return it->second;
    }
    if (is_identifier(text) && std::holds_alternative<std::string>(spec.default_value)) {
      return text;
    }
    throw GraphError(fmt::format(
        "{}: parameter '{}' of operator '{}' must be a number or a constant, got '{}'; write a "
        "number, a constant of the channel file or \"text\"",
        where.str(), spec.name, op, text));
  }

  std::string compile_call(const std::string& owner, std::size_t number, const OperatorCall& call,
                           const Expression& expression, Dialect dialect) {
    const Operator& op = registry->at(call.op);
    const OperatorInfo& info = op.info;
    Node node;
    node.kind = Kind::kOperator;
    node.id = fmt::format("{}/{}#{}", owner, call.op, number);
    node.op = call.op;
    node.where = expression.location_of(call.offset);
    std::vector<std::string> inputs_ids;
    bool in_params = false;
    std::size_t positional = 0;
    std::vector<std::string> param_names;
    for (const auto& spec : info.params) param_names.push_back(spec.name);
    for (const auto& arg : call.arguments) {
      const SourceLocation where = expression.location_of(arg.offset);
      if (!arg.name.empty()) {
        in_params = true;
        const auto spec = std::find_if(info.params.begin(), info.params.end(),
                                       [&](const ParamSpec& s) { return s.name == arg.name; });
        if (spec == info.params.end()) {
          throw GraphError(fmt::format(
              "{}: operator '{}' has no parameter '{}'{}; 'mathchan "
              "operators --markdown' documents its parameters",
              where.str(), call.op, arg.name, did_you_mean(nearest_names(arg.name, param_names))));
        }
        node.params[arg.name] = parameter_value(*spec, arg, call.op, where, node.constants_used);
        continue;
      }
      const bool looks_like_parameter = parse_number(arg.text).has_value() ||
                                        constant_values.contains(arg.text) ||
                                        (arg.text.size() >= 2 && arg.text.front() == '"');
      if (!in_params && inputs_ids.size() < info.inputs.size() && !looks_like_parameter) {
        if (is_identifier(arg.text)) {
          inputs_ids.push_back(channel_node(resolve_alias(arg.text, dialect), where));
        } else {
          const std::string id = fmt::format("{}.{}", node.id, info.inputs[inputs_ids.size()].name);
          compile_expression(id, arg.text, dialect, where, nullptr);
          inputs_ids.push_back(id);
        }
        continue;
      }
      in_params = true;
      if (positional >= info.params.size()) {
        throw GraphError(
            fmt::format("{}: too many arguments for operator '{}': it takes {} input(s) and {} "
                        "parameter(s); remove '{}'",
                        where.str(), call.op, info.inputs.size(), info.params.size(), arg.text));
      }
      const ParamSpec& spec = info.params[positional++];
      if (node.params.contains(spec.name)) {
        throw GraphError(fmt::format("{}: parameter '{}' of operator '{}' is given twice",
                                     where.str(), spec.name, call.op));
      }
      node.params[spec.name] = parameter_value(spec, arg, call.op, where, node.constants_used);
    }
    std::size_t required = 0;
    for (const auto& input : info.inputs) required += input.optional ? 0 : 1;
    if (inputs_ids.size() < required) {
      std::string names;
      for (const auto& input : info.inputs) {
        if (!input.optional) names += (names.empty() ? "'" : ", '") + input.name + "'";
      }
      throw GraphError(
          fmt::format("{}: operator '{}' needs the input(s) {}, got {}; pass them "
                      "first, then the parameters",
                      node.where.str(), call.op, names, inputs_ids.size()));
    }
    inputs_ids.resize(info.inputs.size());
    node.children = inputs_ids;
    std::string label = call.op + "(";
    std::string signature = "operator:" + call.op;
    for (const auto& [name, value] : node.params) {
      signature += fmt::format(";{}={}", name, to_string(value));
    }
    for (std::size_t i = 0; i < call.arguments.size(); ++i) {
      label += (i ? ", " : "") +
               (call.arguments[i].name.empty() ? "" : call.arguments[i].name + "=") +
               call.arguments[i].text;
    }
    node.label = label + ")";
    node.signature = signature;
    const std::string id = node.id;
    add_node(std::move(node));
    return id;
  }

  void check_cycles() const {
    std::map<std::string, int, std::less<>> state;  // 1 = on the path, 2 = done
    std::vector<std::string> path;
    std::function<void(const std::string&)> visit = [&](const std::string& id) {
      state[id] = 1;
      path.push_back(id);
      for (const auto& child : nodes.at(id).children) {
        if (child.empty()) continue;
        if (state[child] == 1) {
          std::vector<std::string> cycle;
          auto it = std::find(path.begin(), path.end(), child);
          for (; it != path.end(); ++it) {
            if (nodes.at(*it).kind == Kind::kChannel) cycle.push_back(*it);
          }
          const Node& first = nodes.at(cycle.empty() ? child : cycle.front());
          const SourceLocation& where = first.def != nullptr ? first.def->where : first.where;
          throw GraphError(fmt::format("{}: {}", where.str(), GraphError::Cycle(cycle).what()));
        }
        if (state[child] == 0) visit(child);
      }
      path.pop_back();
      state[id] = 2;
    };
    for (const auto& id : order) {
      if (state[id] == 0) visit(id);
    }
  }

  void build() {
    nodes.clear();
    order.clear();
    std::map<std::string, const ChannelDef*, std::less<>> seen;
    for (const auto& def : defs) {
      if (const auto it = seen.find(def.name); it != seen.end()) {
        throw GraphError(
            fmt::format("{}: channel '{}' is defined twice: at {} and at {}; rename or remove one",
                        def.where.str(), def.name, it->second->where.str(), def.where.str()));
      }
      if (inputs.contains(def.name)) {
        throw GraphError(
            fmt::format("{}: channel '{}' is already in the log{}; give the "
                        "definition another name",
                        def.where.str(), def.name,
                        inputs.metadata().source_path.empty()
                            ? ""
                            : fmt::format(" '{}'", inputs.metadata().source_path)));
      }
      seen.emplace(def.name, &def);
    }
    for (const auto& channel : inputs.channels()) {
      Node node;
      node.kind = Kind::kInput;
      node.id = channel->name();
      node.label = channel->unit();
      node.signature = fmt::format("input#{}", input_serials[channel->name()]);
      add_node(std::move(node));
    }
    for (const auto& def : defs) {
      compile_expression(def.name, def.expression, def.dialect, def.expression_at, &def);
    }
    check_cycles();
  }

  // A block-kernel expression node whose value is planned but not computed yet: the planned
  // nodes of one evaluation are computed together, block by block (flush), so a chain of
  // channels reads its intermediate values from cache instead of memory.
  struct Planned {
    std::string id;
    std::string key;
    std::uint64_t serial = 0;
    TimeBasePtr time;
    ChannelInfo info;
    std::vector<std::string> twins;  // nodes sharing the value (see shared_value)
  };

  // One evaluate() or channel() call: each node's value with its serial (null while the node is
  // planned) and the planned nodes, so nothing of a failed call is left for the next.
  struct Evaluation {
    std::map<std::string, std::pair<ChannelPtr, std::uint64_t>> values;
    std::vector<Planned> planned;
    std::map<std::string, std::size_t, std::less<>> planned_as;  // node id (or twin) -> planned
  };

  // The value of a node with the serial of that value, computing what changed; a block-kernel
  // expression is only planned (null value) until flush() computes it.
  std::pair<ChannelPtr, std::uint64_t> value(const std::string& id, Evaluation& run) {
    if (const auto it = run.values.find(id); it != run.values.end()) return it->second;
    const Node& node = nodes.at(id);
    if (node.kind == Kind::kInput) {
      if (!inputs.contains(id)) {
        throw GraphError(
            fmt::format("{}: channel '{}' is not in a log; give a log to evaluate "
                        "the graph",
                        node.where.str(), id));
      }
      auto result = std::make_pair(inputs.find(id), input_serials[id]);
      run.values[id] = result;
      return result;
    }
    std::string key = node.signature;
    bool waits_for_plan = false;
    for (const auto& child : node.children) {
      if (child.empty()) {
        key += "|-";
        continue;
      }
      const auto [channel, serial] = value(child, run);
      waits_for_plan |= channel == nullptr;
      key += fmt::format("|{}", serial);
    }
    Cached& cached = cache[id];
    if (cached.value && cached.key == key) {
      run.values[id] = {cached.value, cached.serial};
      return run.values[id];
    }
    if (const Cached* twin = shared_value(id, node, key)) {
      cached = *twin;
      run.values[id] = {cached.value, cached.serial};
      return run.values[id];
    }
    if (const auto twin = planned_twin(id, node, key, run)) {
      run.planned[*twin].twins.push_back(id);
      run.planned_as[id] = *twin;
      run.values[id] = {nullptr, run.planned[*twin].serial};
      return run.values[id];
    }
    if (runs_block_wise(node)) return plan(id, node, std::move(key), run);
    if (waits_for_plan) flush(run);
    std::vector<ChannelPtr> children;
    for (const auto& child : node.children) {
      children.push_back(child.empty() ? nullptr : run.values.at(child).first);
    }
    ChannelPtr result = compute(node, children);
    ++evaluations;
    cache[id] = Cached{key, result, next_serial++};
    computed_under[key] = id;
    run.values[id] = {result, cache[id].serial};
    return run.values[id];
  }

  bool runs_block_wise(const Node& node) const {
    return (node.kind == Kind::kChannel || node.kind == Kind::kExpression) &&
           options.path != EvaluationPath::kMuparser && node.expression->has_block_kernels();
  }

  // A planned node whose value this one shares (see shared_value).
  std::optional<std::size_t> planned_twin(const std::string& id, const Node& node,
                                          const std::string& key, const Evaluation& run) const {
    const std::string* other = twin_id(id, node, key);
    if (other == nullptr) return std::nullopt;
    const auto at = run.planned_as.find(*other);
    if (at == run.planned_as.end() || run.planned[at->second].key != key) return std::nullopt;
    return at->second;
  }

  // Name, unit and time base of a child's value, computed or planned.
  struct ValueInfo {
    std::string name;
    std::string unit;
    TimeBasePtr time;
  };
  ValueInfo value_info(const std::string& child, const Evaluation& run) const {
    if (const ChannelPtr& channel = run.values.at(child).first) {
      return {channel->name(), channel->unit(), channel->time_base()};
    }
    const Planned& p = run.planned[run.planned_as.at(child)];
    return {p.info.name, p.info.unit, p.time};
  }

  std::pair<ChannelPtr, std::uint64_t> plan(const std::string& id, const Node& node,
                                            std::string key, Evaluation& run) {
    std::vector<ValueInfo> children;
    for (const auto& child : node.children) children.push_back(value_info(child, run));
    Planned p;
    p.id = id;
    p.time = expression_time_base(node, children);
    p.info = expression_info(node, children);
    p.key = std::move(key);
    p.serial = next_serial++;
    computed_under[p.key] = id;
    run.planned_as[id] = run.planned.size();
    run.values[id] = {nullptr, p.serial};
    run.planned.push_back(std::move(p));
    return run.values[id];
  }

  // Computes the planned nodes: one pass over the samples per time base.
  void flush(Evaluation& run) {
    std::vector<Planned> group = std::exchange(run.planned, {});
    const auto index = std::exchange(run.planned_as, {});
    std::vector<std::size_t> task_of(group.size());  // planned node -> its task in its pass
    std::vector<bool> done(group.size(), false);
    for (std::size_t first = 0; first < group.size(); ++first) {
      if (done[first]) continue;
      const TimeBasePtr time = group[first].time;
      std::vector<std::size_t> members;  // in plan order, so a node follows what it reads
      std::vector<ExpressionTask> tasks;
      for (std::size_t k = first; k < group.size(); ++k) {
        if (done[k] || group[k].time != time) continue;
        const Node& node = nodes.at(group[k].id);
        ExpressionTask task{node.expression.get(), {}};
        for (const auto& child : node.children) {
          if (const ChannelPtr& channel = run.values.at(child).first) {
            task.inputs.push_back({channel->values(), std::nullopt});
          } else {
            task.inputs.push_back({{}, task_of[index.at(child)]});
          }
        }
        task_of[k] = tasks.size();
        tasks.push_back(std::move(task));
        members.push_back(k);
        done[k] = true;
      }
      std::vector<std::vector<double>> values = evaluate_together(tasks, time->size());
      for (std::size_t t = 0; t < members.size(); ++t) {
        Planned& p = group[members[t]];
        const Cached entry{p.key, Channel::create(std::move(p.info), time, std::move(values[t])),
                           p.serial};
        ++evaluations;
        p.twins.push_back(p.id);
        for (const auto& node_id : p.twins) {
          cache[node_id] = entry;
          run.values[node_id] = {entry.value, entry.serial};
        }
      }
    }
  }

  // The other node whose value was computed or planned under `key`: an operator call,
  // conversion or argument expression written in several channels is computed once. Channel
  // nodes are not shared: each carries its own name and provenance.
  const std::string* twin_id(const std::string& id, const Node& node,
                             const std::string& key) const {
    if (node.kind == Kind::kChannel) return nullptr;
    const auto it = computed_under.find(key);
    return it == computed_under.end() || it->second == id ? nullptr : &it->second;
  }

  // A value another node already computed from the same operation on the same input values
  // (checked: that node may have been recomputed since).
  const Cached* shared_value(const std::string& id, const Node& node, const std::string& key) {
    const std::string* other = twin_id(id, node, key);
    if (other == nullptr) return nullptr;
    const Cached& entry = cache.at(*other);
    return entry.value && entry.key == key ? &entry : nullptr;
  }

  ChannelPtr compute(const Node& node, const std::vector<ChannelPtr>& children) {
    switch (node.kind) {
      case Kind::kConversion:
        return convert(node, children.at(0));
      case Kind::kOperator:
        return call_operator(node, children);
      default:
        return evaluate_expression(node, children);
    }
  }

  ChannelPtr convert(const Node& node, const ChannelPtr& channel) {
    ChannelInfo info = channel->info();
    info.name = node.id;
    info.unit = node.unit;
    if (channel->unit().empty() || !parse_unit(channel->unit())) {
      warn(fmt::format(
          "{}: channel '{}' has {} unit; taking it as already in '{}'", node.where.str(),
          channel->name(),
          channel->unit().empty() ? "no" : fmt::format("the unknown '{}'", channel->unit()),
          node.unit));
      return channel->with_info(std::move(info));
    }
    UnitConversion conversion;
    try {
      conversion = unit_conversion(channel->unit(), node.unit);
    } catch (const OperatorError& e) {
      throw GraphError(fmt::format("{}: cannot read channel '{}' as '{}': {}", node.where.str(),
                                   channel->name(), node.unit, e.what()));
    }
    std::vector<double> values;
    values.reserve(channel->size());
    advise_huge_pages(values);
    for (const double v : channel->values()) values.push_back(conversion.apply(v));
    return Channel::create(std::move(info), channel->time_base(), std::move(values));
  }

  ChannelPtr call_operator(const Node& node, const std::vector<ChannelPtr>& children) {
    OperatorResult result;
    try {
      result = registry->call(node.op, children, node.params);
    } catch (const OperatorError& e) {
      throw OperatorError(fmt::format("{}: {}", node.where.str(), e.what()));
    }
    if (result.channels.empty() || !result.channels.front()) {
      throw OperatorError(
          fmt::format("{}: operator '{}' returned no channel", node.where.str(), node.op));
    }
    return result.channels.front();
  }

  // Leaf channels (inputs and other definitions) a node reads, through operators and
  // sub-expressions.
  void collect_inputs(const Node& node, std::vector<std::string>& names,
                      std::vector<std::string>& parameters, bool top) const {
    if (!top && (node.kind == Kind::kInput || node.kind == Kind::kChannel)) {
      if (std::find(names.begin(), names.end(), node.id) == names.end()) names.push_back(node.id);
      return;
    }
    for (const auto& name : node.constants_used) {
      const std::string entry = fmt::format("{}={}", name, constant_values.at(name));
      if (std::find(parameters.begin(), parameters.end(), entry) == parameters.end()) {
        parameters.push_back(entry);
      }
    }
    if (node.kind == Kind::kOperator) {
      for (const auto& [name, value] : node.params) {
        parameters.push_back(fmt::format("{}.{}={}", node.op, name, to_string(value)));
      }
    }
    for (const auto& child : node.children) {
      if (!child.empty()) collect_inputs(nodes.at(child), names, parameters, false);
    }
  }

  // The time base of an expression node's value: its inputs' (which must agree), or the log's.
  TimeBasePtr expression_time_base(const Node& node, const std::vector<ValueInfo>& children) const {
    const std::string what = node.def != nullptr ? node.def->name : node.id;
    TimeBasePtr time;
    for (const auto& child : children) {
      if (!time) {
        time = child.time;
      } else if (child.time != time) {
        throw GraphError(fmt::format(
            "{}: channel '{}' reads channels on different time bases: '{}' ({}) and '{}' ({}); "
            "resample one onto the other first (operator 'resample'), or split the definition",
            node.where.str(), what, children.front().name,
            describe_time_base(children.front().time), child.name, describe_time_base(child.time)));
      }
    }
    if (!time) {
      if (inputs.empty()) {
        throw GraphError(
            fmt::format("{}: channel '{}' reads no channel and the log has none; "
                        "its time base is unknown",
                        node.where.str(), what));
      }
      time = inputs.channels().front()->time_base();
    }
    return time;
  }

  // The name, unit and provenance of an expression node's value, after the unit checks.
  ChannelInfo expression_info(const Node& node, const std::vector<ValueInfo>& children) {
    const Expression& expression = *node.expression;
    const std::string what = node.def != nullptr ? node.def->name : node.id;
    std::vector<std::string> units;
    for (const auto& child : children) units.push_back(child.unit);
    const UnitCheck check = expression.check_units(units);
    for (const auto& problem : check.problems) warn(problem);
    if (node.def != nullptr && !node.def->unit.empty() && check.dimension) {
      const auto declared = parse_unit(node.def->unit);
      Dimension a = declared->dimension;
      Dimension b = *check.dimension;
      a.exponents[3] = 0;
      b.exponents[3] = 0;
      if (a != b) {
        warn(
            fmt::format("{}: channel '{}' declares '{}' ({}) but its formula gives {}; fix the "
                        "unit or the formula",
                        node.def->where.str(), what, node.def->unit, describe(declared->dimension),
                        describe(*check.dimension)));
      }
    }
    ChannelInfo info;
    info.name = what;
    if (node.def != nullptr) {
      info.unit = node.def->unit;
      info.description = node.def->description;
      info.convention = node.def->convention;
      std::vector<std::string> names;
      std::vector<std::string> parameters;
      collect_inputs(node, names, parameters, true);
      auto join = [](const std::vector<std::string>& list) {
        std::string out;
        for (const auto& item : list) out += (out.empty() ? "" : ", ") + item;
        return out;
      };
      info.attributes["definition"] = node.def->expression;
      info.attributes["inputs"] = join(names);
      info.attributes["parameters"] = join(parameters);
      info.attributes["file"] = node.def->where.str();
      info.attributes["dialect"] = std::string(to_string(node.def->dialect));
    }
    return info;
  }

  // An expression evaluated on its own (the muparser path, or bytecode without block kernels).
  ChannelPtr evaluate_expression(const Node& node, const std::vector<ChannelPtr>& children) {
    std::vector<ValueInfo> infos;
    std::vector<std::span<const double>> arrays;
    for (const auto& child : children) {
      infos.push_back({child->name(), child->unit(), child->time_base()});
      arrays.push_back(child->values());
    }
    const TimeBasePtr time = expression_time_base(node, infos);
    ChannelInfo info = expression_info(node, infos);
    std::vector<double> values = node.expression->evaluate(arrays, time->size(), options.path);
    return Channel::create(std::move(info), time, std::move(values));
  }
};

std::pair<std::string, double> parse_constant_assignment(std::string_view text) {
  const auto eq = text.find('=');
  const std::string name(text.substr(0, eq));
  const auto value =
      eq == std::string_view::npos ? std::nullopt : parse_number(text.substr(eq + 1));
  if (!is_identifier(name) || !value) {
    throw UsageError(
        fmt::format("--const '{}' is not name=value; write e.g. --const dx=1.25", text));
  }
  return {name, *value};
}

EvaluationPath evaluation_path_from_string(std::string_view text) {
  if (text == "auto") return EvaluationPath::kAuto;
  if (text == "kernels") return EvaluationPath::kBlockKernels;
  if (text == "muparser") return EvaluationPath::kMuparser;
  throw UsageError(
      fmt::format("unknown evaluation path '{}'; use auto, kernels or muparser", text));
}

Graph::Graph(const Registry& registry, Dataset inputs, std::vector<ChannelFile> files,
             GraphOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.registry = &registry;
  m.inputs = std::move(inputs);
  for (const auto& channel : m.inputs.channels())
    m.input_serials[channel->name()] = m.next_serial++;
  m.options = std::move(options);
  std::map<std::string, const ConstantDef*> constants_seen;
  std::map<std::string, const AliasDef*> aliases_seen;
  for (const auto& file : files) {
    for (const auto& constant : file.constants) m.constants.push_back(constant);
    for (const auto& alias : file.aliases) {
      if (const auto it = aliases_seen.find(alias.alias);
          it != aliases_seen.end() && it->second->channel != alias.channel) {
        throw GraphError(
            fmt::format("{}: alias '{}' means '{}' here but '{}' at {}; use one meaning per alias",
                        alias.where.str(), alias.alias, alias.channel, it->second->channel,
                        it->second->where.str()));
      }
      aliases_seen[alias.alias] = &alias;
      m.aliases[alias.alias] = alias.channel;
    }
    for (const auto& def : file.channels) m.defs.push_back(def);
  }
  for (const auto& constant : m.constants) {
    // Files that agree on a constant (the same value and unit, e.g. the point of interest dx,
    // dy of both shipped radius files) share it; --const then sets it for all of them.
    if (const auto it = constants_seen.find(constant.name); it != constants_seen.end()) {
      const ConstantDef& first = *it->second;
      if (first.value == constant.value && first.unit == constant.unit) continue;
      throw GraphError(fmt::format(
          "{}: constant '{}' is defined twice with different values: {}{} here and {}{} at {}; "
          "give both the same value, or rename one",
          constant.where.str(), constant.name, constant.value,
          constant.unit.empty() ? "" : " " + constant.unit, first.value,
          first.unit.empty() ? "" : " " + first.unit, first.where.str()));
    }
    constants_seen[constant.name] = &constant;
    m.constant_values[constant.name] = constant.value;
  }
  std::vector<std::string> known;
  for (const auto& [name, value] : m.constant_values) known.push_back(name);
  for (const auto& [name, value] : m.options.constants) {
    if (!m.constant_values.contains(name)) {
      throw GraphError(fmt::format(
          "unknown constant '{}' in --const{}; the channel files define "
          "{}",
          name, did_you_mean(nearest_names(name, known)),
          known.empty() ? "no constants" : fmt::format("'{}'", fmt::join(known, "', '"))));
    }
    m.constant_values[name] = value;
  }
  m.build();
}

Graph::~Graph() = default;
Graph::Graph(Graph&&) noexcept = default;
Graph& Graph::operator=(Graph&&) noexcept = default;

std::vector<std::string> Graph::definitions() const {
  std::vector<std::string> out;
  for (const auto& def : impl_->defs) out.push_back(def.name);
  return out;
}

const Dataset& Graph::inputs() const noexcept { return impl_->inputs; }

const ChannelDef& Graph::definition(std::string_view name) const {
  if (const ChannelDef* def = impl_->find_def(name)) return *def;
  throw GraphError(fmt::format("no definition of channel '{}'{}", name,
                               did_you_mean(nearest_names(name, definitions()))));
}

std::vector<GraphNode> Graph::nodes() const {
  std::vector<GraphNode> out;
  for (const auto& id : impl_->order) {
    const auto& node = impl_->nodes.at(id);
    out.push_back({node.id, node.kind, node.label, node.children, node.where});
  }
  return out;
}

ChannelPtr Graph::channel(std::string_view name) {
  Impl& m = *impl_;
  if (!m.nodes.contains(name) || (m.nodes.find(name)->second.kind != Kind::kInput &&
                                  m.nodes.find(name)->second.kind != Kind::kChannel)) {
    throw GraphError(fmt::format(
        "unknown channel '{}'{}; the log and the channel files define "
        "{} channels",
        name, did_you_mean(nearest_names(name, m.known_names())), m.inputs.size() + m.defs.size()));
  }
  Impl::Evaluation run;
  const std::string id(name);
  if (!m.value(id, run).first) m.flush(run);
  return run.values.at(id).first;
}

Dataset Graph::evaluate(const std::vector<std::string>& outputs) {
  Impl& m = *impl_;
  const std::vector<std::string> wanted = outputs.empty() ? definitions() : outputs;
  Dataset out(m.inputs.metadata());
  for (const auto& channel : m.inputs.channels()) out.add(channel);
  Impl::Evaluation run;
  std::vector<std::string> evaluated;
  for (const auto& name : wanted) {
    if (m.inputs.contains(name)) continue;
    if (m.find_def(name) == nullptr) {
      throw GraphError(
          fmt::format("unknown output channel '{}'{}; 'mathchan graph -c FILE' "
                      "lists the definitions",
                      name, did_you_mean(nearest_names(name, definitions()))));
    }
    (void)m.value(name, run);
    evaluated.push_back(name);
  }
  m.flush(run);
  for (const auto& name : evaluated) out.add(run.values.at(name).first);
  return out;
}

void Graph::set_input(ChannelPtr channel) {
  Impl& m = *impl_;
  const std::string name = channel->name();
  const Dataset before = m.inputs;
  const auto serials = m.input_serials;
  m.inputs.put(std::move(channel));
  m.input_serials[name] = m.next_serial++;
  try {
    m.build();
  } catch (...) {
    m.inputs = before;
    m.input_serials = serials;
    m.build();
    throw;
  }
}

void Graph::set_definition(const std::string& name, const std::string& expression,
                           const std::string& unit) {
  Impl& m = *impl_;
  const std::vector<ChannelDef> before = m.defs;
  auto it = std::find_if(m.defs.begin(), m.defs.end(),
                         [&](const ChannelDef& d) { return d.name == name; });
  if (it == m.defs.end()) {
    ChannelDef def;
    def.name = name;
    def.unit = unit;
    def.where = {fmt::format("definition of '{}'", name), 1, 1};
    def.expression_at = def.where;
    m.defs.push_back(def);
    it = m.defs.end() - 1;
  }
  it->expression = expression;
  if (!unit.empty()) it->unit = unit;
  try {
    m.build();
  } catch (...) {
    m.defs = before;
    m.build();
    throw;
  }
}

void Graph::set_constant(const std::string& name, double value) {
  Impl& m = *impl_;
  if (!m.constant_values.contains(name)) {
    std::vector<std::string> known;
    for (const auto& [n, v] : m.constant_values) known.push_back(n);
    throw GraphError(
        fmt::format("unknown constant '{}'{}", name, did_you_mean(nearest_names(name, known))));
  }
  m.constant_values[name] = value;
  m.build();
}

const std::vector<std::string>& Graph::warnings() const noexcept { return impl_->warnings; }
std::size_t Graph::evaluations() const noexcept { return impl_->evaluations; }

std::string Graph::dot() const {
  std::string out = "digraph mathchan {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  for (const auto& id : impl_->order) {
    const auto& node = impl_->nodes.at(id);
    std::string shape;
    std::string label;
    switch (node.kind) {
      case Kind::kInput:
        shape = "shape=ellipse";
        label = node.label.empty() ? id : fmt::format("{}\\n[{}]", id, node.label);
        break;
      case Kind::kChannel:
        shape = "shape=box, style=bold";
        label = fmt::format("{}{}\\n{}", id,
                            node.def->unit.empty() ? "" : fmt::format(" [{}]", node.def->unit),
                            dot_escape(node.label));
        break;
      case Kind::kExpression:
        shape = "shape=box, style=dashed";
        label = dot_escape(node.label);
        break;
      case Kind::kConversion:
        shape = "shape=note";
        label = fmt::format("as {}", node.label);
        break;
      case Kind::kOperator:
        shape = "shape=hexagon";
        label = dot_escape(node.label);
        break;
    }
    out += fmt::format("  \"{}\" [{}, label=\"{}\"];\n", dot_escape(id), shape, label);
  }
  for (const auto& id : impl_->order) {
    for (const auto& child : impl_->nodes.at(id).children) {
      if (!child.empty())
        out += fmt::format("  \"{}\" -> \"{}\";\n", dot_escape(child), dot_escape(id));
    }
  }
  out += "}\n";
  return out;
}

}  // namespace mathchan
