#include "mathchan/expression.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <mutex>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <muParser.h>

#include "block_program.hpp"
#include "expression_functions.hpp"
#include "huge_pages.hpp"

namespace mathchan {

namespace {

constexpr double kStandardGravity = 9.80665;

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

std::string trim(std::string_view text, std::size_t& offset) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin])) != 0) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1])) != 0) --end;
  offset += begin;
  return std::string(text.substr(begin, end - begin));
}

bool is_builtin_constant(std::string_view name) {
  return name == "G" || name == "PI" || name == "_pi" || name == "_e";
}

// The text as written, rewritten into what muparser compiles: dialect functions renamed,
// aliases resolved, unit requests and operator calls replaced by variables. `origin` maps every
// character of `text` back to an offset in the source.
struct Rewritten {
  std::string text;
  std::vector<std::size_t> origin;
  std::vector<ChannelReference> references;
  std::vector<OperatorCall> calls;
  std::set<std::string> constants;
};

class Rewriter {
 public:
  Rewriter(const std::string& source, const ExpressionOptions& options,
           std::function<SourceLocation(std::size_t)> locate)
      : src_(source), options_(options), locate_(std::move(locate)) {
    for (const auto& def : detail::standard_functions()) functions_.insert(std::string(def.name));
    if (options_.dialect == Dialect::kVbox) {
      for (const auto& def : detail::vbox_functions()) functions_.insert(std::string(def.name));
    }
  }

  Rewritten run() {
    std::size_t i = 0;
    while (i < src_.size()) {
      const char c = src_[i];
      if (is_digit(c) || (c == '.' && i + 1 < src_.size() && is_digit(src_[i + 1]))) {
        i = number(i);
      } else if (is_ident_start(c)) {
        i = identifier(i);
      } else if ((c == '&' || c == '|') && i + 1 < src_.size() && src_[i + 1] == c) {
        // Spaced so that muparser never reads "&&" as our bitwise "&" followed by more.
        emit(" ", i);
        emit(std::string(2, c), i);
        emit(" ", i);
        i += 2;
      } else if (c == '[') {
        throw error(i, "a unit request '[...]' must follow a channel name",
                    "write it as channel[unit], e.g. Speed[m/s]");
      } else if (c == '"') {
        throw error(i, "text in quotes is only allowed as an operator parameter",
                    "remove the quotes or pass the text to an operator");
      } else {
        emit(std::string(1, c), i);
        ++i;
      }
    }
    return std::move(out_);
  }

 private:
  ExpressionError error(std::size_t offset, std::string_view what, std::string_view fix) const {
    return ExpressionError(
        fmt::format("{}: {} in '{}'; {}", locate_(offset).str(), what, src_, fix));
  }

  void emit(const std::string& text, std::size_t origin) {
    out_.text += text;
    out_.origin.insert(out_.origin.end(), text.size(), origin);
  }

  std::size_t number(std::size_t i) {
    const std::size_t start = i;
    while (i < src_.size() && (is_digit(src_[i]) || src_[i] == '.')) ++i;
    if (i < src_.size() && (src_[i] == 'e' || src_[i] == 'E')) {
      std::size_t j = i + 1;
      if (j < src_.size() && (src_[j] == '+' || src_[j] == '-')) ++j;
      if (j < src_.size() && is_digit(src_[j])) {
        i = j;
        while (i < src_.size() && is_digit(src_[i])) ++i;
      }
    }
    for (std::size_t k = start; k < i; ++k) emit(std::string(1, src_[k]), k);
    return i;
  }

  std::string resolve_alias(const std::string& name) const {
    if (const auto it = options_.aliases.find(name); it != options_.aliases.end()) {
      return it->second;
    }
    if (options_.dialect == Dialect::kVbox) {
      const std::string folded = lower(name);
      for (const auto& [alias, channel] : options_.aliases) {
        if (lower(alias) == folded) return channel;
      }
    }
    return name;
  }

  const std::string& reference(const std::string& channel, const std::string& unit,
                               std::size_t offset) {
    for (const auto& ref : out_.references) {
      if (ref.channel == channel && ref.unit == unit) return ref.variable;
    }
    std::string variable = channel;
    if (!unit.empty()) variable = fmt::format("_mc_unit{}_{}", out_.references.size(), channel);
    out_.references.push_back({channel, unit, std::move(variable), offset});
    return out_.references.back().variable;
  }

  std::size_t identifier(std::size_t i) {
    const std::size_t start = i;
    while (i < src_.size() && is_ident_char(src_[i])) ++i;
    const std::string name = src_.substr(start, i - start);
    std::size_t j = i;
    while (j < src_.size() && std::isspace(static_cast<unsigned char>(src_[j])) != 0) ++j;
    const char next = j < src_.size() ? src_[j] : '\0';
    if (next == '(') return call(name, start, j);
    if (next == '[') {
      const std::size_t close = src_.find(']', j);
      if (close == std::string::npos) {
        throw error(j, fmt::format("unit request of '{}' has no closing ']'", name),
                    "close it, e.g. Speed[m/s]");
      }
      std::size_t unit_offset = j + 1;
      const std::string unit =
          trim(std::string_view(src_).substr(j + 1, close - j - 1), unit_offset);
      if (!parse_unit(unit)) {
        throw error(unit_offset, fmt::format("unknown unit '{}'", unit),
                    "use a unit such as m/s, km/h, deg, rad/s, g (docs/channel-files.md)");
      }
      emit(reference(resolve_alias(name), unit, start), start);
      return close + 1;
    }
    if (options_.constants.contains(name) || is_builtin_constant(name)) {
      if (!is_builtin_constant(name)) out_.constants.insert(name);
      emit(name, start);
      return i;
    }
    emit(reference(resolve_alias(name), "", start), start);
    return i;
  }

  std::size_t call(const std::string& name, std::size_t start, std::size_t open) {
    const std::string folded = options_.dialect == Dialect::kVbox ? lower(name) : name;
    if (options_.is_operator && options_.is_operator(folded)) {
      return operator_call(folded, start, open);
    }
    if (!functions_.contains(folded)) {
      std::vector<std::string> known(functions_.begin(), functions_.end());
      throw error(
          start,
          fmt::format("unknown function '{}'{}", name, did_you_mean(nearest_names(name, known))),
          "see docs/channel-files.md for the functions of each dialect");
    }
    emit(folded, start);
    return start + name.size();
  }

  std::size_t operator_call(const std::string& op, std::size_t start, std::size_t open) {
    OperatorCall call{op, fmt::format("_mc_call{}", out_.calls.size()), {}, start};
    int depth = 0;
    bool in_text = false;
    std::size_t arg_start = open + 1;
    std::size_t i = open;
    auto finish_argument = [&](std::size_t end) {
      std::size_t offset = arg_start;
      std::string text = trim(std::string_view(src_).substr(arg_start, end - arg_start), offset);
      if (text.empty()) {
        if (end == open + 1 && call.arguments.empty()) return;  // op()
        throw error(offset, fmt::format("empty argument of operator '{}'", op),
                    "remove the extra comma or fill in the argument");
      }
      CallArgument arg{"", text, offset};
      // `name=value`: an '=' at bracket depth 0 that is not part of ==, <=, >=, !=.
      std::size_t eq = std::string::npos;
      int inner = 0;
      for (std::size_t k = 0; k < text.size(); ++k) {
        const char ch = text[k];
        if (ch == '(') ++inner;
        if (ch == ')') --inner;
        if (ch == '=' && inner == 0 && (k + 1 >= text.size() || text[k + 1] != '=') &&
            (k == 0 || std::string_view("=<>!").find(text[k - 1]) == std::string_view::npos)) {
          eq = k;
          break;
        }
      }
      if (eq != std::string::npos) {
        std::size_t name_offset = offset;
        std::string key = trim(std::string_view(text).substr(0, eq), name_offset);
        std::size_t value_offset = offset + eq + 1;
        std::string value = trim(std::string_view(text).substr(eq + 1), value_offset);
        const bool valid = !key.empty() && is_ident_start(key[0]) &&
                           std::all_of(key.begin(), key.end(), is_ident_char);
        if (!valid || value.empty()) {
          throw error(offset,
                      fmt::format("argument '{}' of operator '{}' is not name=value", text, op),
                      "write parameters as name=value, e.g. window=5");
        }
        arg = CallArgument{key, value, value_offset};
      }
      call.arguments.push_back(std::move(arg));
    };
    for (; i < src_.size(); ++i) {
      const char ch = src_[i];
      if (in_text) {
        if (ch == '"') in_text = false;
        continue;
      }
      if (ch == '"') {
        in_text = true;
      } else if (ch == '(') {
        ++depth;
      } else if (ch == ')') {
        if (--depth == 0) break;
      } else if (ch == ',' && depth == 1) {
        finish_argument(i);
        arg_start = i + 1;
      }
    }
    if (i >= src_.size()) {
      throw error(open, fmt::format("the '(' of operator '{}' is never closed", op),
                  "add the missing ')'");
    }
    finish_argument(i);
    emit(call.variable, start);
    out_.calls.push_back(std::move(call));
    return i + 1;
  }

  const std::string& src_;
  const ExpressionOptions& options_;
  std::function<SourceLocation(std::size_t)> locate_;
  std::set<std::string> functions_;
  Rewritten out_;
};

// "Unexpected token "&b " found at position 2." -> "unexpected token "&b "".
std::string muparser_message(const mu::ParserError& e) {
  std::string message = e.GetMsg();
  for (const char* cut : {" found at position", " at position"}) {
    if (const auto at = message.find(cut); at != std::string::npos) message.resize(at);
  }
  while (!message.empty() && (message.back() == '.' || message.back() == ' ')) message.pop_back();
  if (!message.empty()) {
    message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
  }
  return message;
}

}  // namespace

std::string_view to_string(Dialect dialect) noexcept {
  return dialect == Dialect::kVbox ? "vbox" : "standard";
}

Dialect dialect_from_string(std::string_view text) {
  const std::string folded = lower(text);
  if (folded == "standard") return Dialect::kStandard;
  if (folded == "vbox") return Dialect::kVbox;
  throw UsageError(fmt::format("unknown dialect '{}'; use 'standard' or 'vbox'", text));
}

std::vector<std::string> expression_functions(Dialect dialect) {
  std::set<std::string> names;
  for (const auto& def : detail::standard_functions()) names.insert(std::string(def.name));
  if (dialect == Dialect::kVbox) {
    for (const auto& def : detail::vbox_functions()) names.insert(std::string(def.name));
  }
  return {names.begin(), names.end()};
}

struct Expression::Impl {
  std::string text;
  ExpressionOptions options;
  Rewritten rewritten;
  std::vector<std::string> variables;
  std::vector<double> slots;
  detail::BlockProgram program;
  mutable std::mutex mutex;
  mutable mu::Parser parser;

  SourceLocation locate(std::size_t offset) const {
    SourceLocation where = options.location;
    if (where.line == 0) where.line = 1;
    where.column = (where.column == 0 ? 1 : where.column) + offset;
    if (where.file.empty()) where.file = "expression";
    return where;
  }

  ExpressionError wrap(const mu::ParserError& e) const {
    const int pos = e.GetPos();
    std::size_t offset = 0;
    if (pos >= 0 && static_cast<std::size_t>(pos) < rewritten.origin.size()) {
      offset = rewritten.origin[static_cast<std::size_t>(pos)];
    } else if (pos >= 0) {
      offset = text.size();
    }
    return ExpressionError(fmt::format("{}: {} in '{}'; check the expression at that column",
                                       locate(offset).str(), muparser_message(e), text));
  }

  void define_functions() {
    auto define = [this](const detail::FunctionDef& def) {
      switch (def.argc) {
        case 1:
          parser.DefineFun(std::string(def.name), reinterpret_cast<double (*)(double)>(def.raw));
          break;
        case 2:
          parser.DefineFun(std::string(def.name),
                           reinterpret_cast<double (*)(double, double)>(def.raw));
          break;
        case 3:
          parser.DefineFun(std::string(def.name),
                           reinterpret_cast<double (*)(double, double, double)>(def.raw));
          break;
        default:
          parser.DefineFun(std::string(def.name),
                           reinterpret_cast<double (*)(const double*, int)>(def.raw));
          break;
      }
    };
    for (const auto& def : detail::standard_functions()) define(def);
    if (options.dialect == Dialect::kVbox) {
      for (const auto& def : detail::vbox_functions()) define(def);
    }
    for (const auto& def : detail::extra_operators()) {
      if (def.argc == 2) {
        const unsigned precedence = def.name == "%"   ? mu::prMUL_DIV
                                    : def.name == "&" ? mu::prLAND + 1
                                                      : mu::prLOR + 1;
        parser.DefineOprt(std::string(def.name),
                          reinterpret_cast<double (*)(double, double)>(def.raw), precedence,
                          mu::oaLEFT, true);
      } else {
        parser.DefineInfixOprt(std::string(def.name),
                               reinterpret_cast<double (*)(double)>(def.raw));
      }
    }
  }
};

Expression::Expression(std::string text, ExpressionOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.text = std::move(text);
  m.options = std::move(options);
  for (const auto& [name, value] : m.options.constants) {
    if (is_builtin_constant(name)) {
      throw ExpressionError(
          fmt::format("{}: constant '{}' is built in and cannot be redefined; "
                      "choose another name",
                      m.locate(0).str(), name));
    }
  }
  if (m.text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ExpressionError(
        fmt::format("{}: the expression is empty; write a formula", m.locate(0).str()));
  }
  m.rewritten = Rewriter(m.text, m.options, [&m](std::size_t o) { return m.locate(o); }).run();
  for (const auto& ref : m.rewritten.references) m.variables.push_back(ref.variable);
  for (const auto& call : m.rewritten.calls) m.variables.push_back(call.variable);

  try {
    m.define_functions();
    m.parser.DefineConst("G", kStandardGravity);
    m.parser.DefineConst("PI", std::numbers::pi);
    for (const auto& [name, value] : m.options.constants) m.parser.DefineConst(name, value);
    m.slots.assign(std::max<std::size_t>(m.variables.size(), 1), 0.0);
    for (std::size_t k = 0; k < m.variables.size(); ++k) {
      m.parser.DefineVar(m.variables[k], &m.slots[k]);
    }
    m.parser.SetExpr(m.rewritten.text);
    (void)m.parser.Eval();
    if (m.parser.GetNumResults() != 1) {
      throw ExpressionError(fmt::format(
          "{}: an expression has exactly one result, '{}' has {}; remove the extra commas",
          m.locate(0).str(), m.text, m.parser.GetNumResults()));
    }
    m.program = detail::BlockProgram::translate(m.parser.GetByteCode(), m.slots.data(),
                                                m.slots.size(), m.options.dialect);
  } catch (const mu::ParserError& e) {
    throw m.wrap(e);
  }
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

const std::string& Expression::text() const noexcept { return impl_->text; }
Dialect Expression::dialect() const noexcept { return impl_->options.dialect; }
const std::vector<ChannelReference>& Expression::references() const noexcept {
  return impl_->rewritten.references;
}
const std::vector<OperatorCall>& Expression::calls() const noexcept {
  return impl_->rewritten.calls;
}
const std::vector<std::string>& Expression::variables() const noexcept { return impl_->variables; }
const std::string& Expression::compiled_text() const noexcept { return impl_->rewritten.text; }

std::map<std::string, double> Expression::used_constants() const {
  std::map<std::string, double> out;
  for (const auto& name : impl_->rewritten.constants) {
    out[name] = impl_->options.constants.find(name)->second;
  }
  return out;
}

SourceLocation Expression::location_of(std::size_t offset) const { return impl_->locate(offset); }

bool Expression::has_block_kernels() const noexcept { return impl_->program.runnable(); }

UnitCheck Expression::check_units(const std::vector<std::string>& variable_units) const {
  if (variable_units.size() != impl_->variables.size()) {
    throw ExpressionError(fmt::format("'{}' has {} variables, got units for {}", impl_->text,
                                      impl_->variables.size(), variable_units.size()));
  }
  std::vector<std::string> labels;
  for (const auto& ref : impl_->rewritten.references) {
    labels.push_back(ref.unit.empty() ? ref.channel : fmt::format("{}[{}]", ref.channel, ref.unit));
  }
  for (const auto& call : impl_->rewritten.calls) labels.push_back(call.op + "(...)");
  UnitCheck check = impl_->program.check_units(variable_units, labels);
  for (auto& problem : check.problems) {
    problem = fmt::format("{}: {} in '{}'", impl_->locate(0).str(), problem, impl_->text);
  }
  return check;
}

std::vector<double> Expression::evaluate(std::span<const std::span<const double>> variables,
                                         std::size_t size, EvaluationPath path) const {
  const Impl& m = *impl_;
  if (variables.size() != m.variables.size()) {
    throw ExpressionError(fmt::format("'{}' needs {} input arrays, got {}", m.text,
                                      m.variables.size(), variables.size()));
  }
  for (std::size_t k = 0; k < variables.size(); ++k) {
    if (variables[k].size() != size) {
      throw ExpressionError(fmt::format("'{}': input '{}' has {} samples, expected {}", m.text,
                                        m.variables[k], variables[k].size(), size));
    }
  }
  std::vector<double> out;
  if (size == 0) return out;
  if (path == EvaluationPath::kAuto) {
    path = m.program.runnable() ? EvaluationPath::kBlockKernels : EvaluationPath::kMuparser;
  }
  if (path == EvaluationPath::kBlockKernels) {
    ExpressionTask task{this, {}};
    for (const auto& v : variables) task.inputs.push_back({v, std::nullopt});
    return std::move(evaluate_together({&task, 1}, size).front());
  }
  if (size > static_cast<std::size_t>(INT_MAX)) {
    throw ExpressionError(
        fmt::format("'{}': {} samples are more than muparser can take", m.text, size));
  }
  out.reserve(size);
  advise_huge_pages(out);
  out.resize(size);
  std::lock_guard lock(m.mutex);
  try {
    for (std::size_t k = 0; k < variables.size(); ++k) {
      m.parser.DefineVar(m.variables[k], const_cast<double*>(variables[k].data()));
    }
    m.parser.Eval(out.data(), static_cast<int>(size));
    for (std::size_t k = 0; k < m.variables.size(); ++k) {
      m.parser.DefineVar(m.variables[k], const_cast<double*>(&m.slots[k]));
    }
  } catch (const mu::ParserError& e) {
    throw m.wrap(e);
  }
  return out;
}

std::vector<std::vector<double>> evaluate_together(std::span<const ExpressionTask> tasks,
                                                   std::size_t size) {
  std::vector<std::vector<double>> results(tasks.size());
  std::vector<detail::BlockProgram::Job> jobs;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].expression == nullptr) {
      throw ExpressionError(fmt::format("task {} has no expression; give every task one", t));
    }
    const Expression& expression = *tasks[t].expression;
    const Expression::Impl& m = *expression.impl_;
    if (!m.program.runnable()) {
      throw ExpressionError(fmt::format(
          "'{}' uses a construct the block kernels do not run ({}); use the muparser path", m.text,
          m.program.unsupported()));
    }
    const auto& inputs = tasks[t].inputs;
    if (inputs.size() != m.variables.size()) {
      throw ExpressionError(fmt::format("'{}' needs {} input arrays, got {}", m.text,
                                        m.variables.size(), inputs.size()));
    }
    detail::BlockProgram::Job job{&m.program, {}, &results[t]};
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      if (inputs[k].task) {
        if (*inputs[k].task >= t) {
          throw ExpressionError(
              fmt::format("'{}': input '{}' is the result of task {}, which is not an earlier task",
                          m.text, m.variables[k], *inputs[k].task));
        }
        job.inputs.push_back({nullptr, *inputs[k].task});
        continue;
      }
      if (inputs[k].samples.size() != size) {
        throw ExpressionError(fmt::format("'{}': input '{}' has {} samples, expected {}", m.text,
                                          m.variables[k], inputs[k].samples.size(), size));
      }
      job.inputs.push_back({inputs[k].samples.data(), 0});
    }
    jobs.push_back(std::move(job));
  }
  if (size > 0) detail::BlockProgram::run_together(jobs, size);
  return results;
}

}  // namespace mathchan
