#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lua/script_host.hpp"
#include "mathchan/atomic_file.hpp"
#include "mathchan/channel_file.hpp"
#include "mathchan/graph.hpp"
#include "mathchan/units.hpp"
#include "mathchan/version.hpp"

namespace mathchan::lua {

namespace {

constexpr const char* kLogType = "mathchan.Log";

using DatasetPtr = std::shared_ptr<Dataset>;

// Text helpers.

std::string field_string(lua_State* L, int table, const char* key, std::string fallback = "") {
  lua_getfield(L, table, key);
  std::string value = std::move(fallback);
  if (!lua_isnil(L, -1)) {
    if (lua_type(L, -1) != LUA_TSTRING) {
      throw ScriptError(
          fmt::format("field '{}' must be a text, got a {}", key, luaL_typename(L, -1)));
    }
    value = lua_tostring(L, -1);
  }
  lua_pop(L, 1);
  return value;
}

std::optional<double> field_number(lua_State* L, int table, const char* key) {
  lua_getfield(L, table, key);
  std::optional<double> value;
  if (!lua_isnil(L, -1)) {
    if (lua_type(L, -1) != LUA_TNUMBER) {
      throw ScriptError(
          fmt::format("field '{}' must be a number, got a {}", key, luaL_typename(L, -1)));
    }
    value = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  return value;
}

std::string format_number(double v) { return fmt::format("{:.6g}", v); }

// File access: only paths named on the command line.

std::filesystem::path canonical(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal() : p;
}

bool named(const std::vector<std::filesystem::path>& allowed, const std::string& path) {
  const auto p = canonical(path);
  return std::find(allowed.begin(), allowed.end(), p) != allowed.end();
}

void require_readable(ScriptHost& h, const std::string& path) {
  if (!named(h.readable, path)) {
    throw ScriptError(fmt::format(
        "the script may not read '{}': it was not named on the command line; pass it as a LOG "
        "argument or with --set of an 'input' parameter",
        path));
  }
}

void require_writable(ScriptHost& h, const std::string& path) {
  if (!named(h.writable, path)) {
    throw ScriptError(fmt::format(
        "the script may not write '{}': it was not named on the command line; name it with "
        "--set of an 'output' parameter",
        path));
  }
}

// A channel file the script loads may include files in its own folder or below it, and files
// named on the command line; nothing else.
IncludeCheck include_check(const ScriptHost& h, const std::string& path) {
  return [&h, folder = canonical(path).parent_path()](const std::string& include,
                                                      const std::string& from) {
    const auto relative = canonical(include).lexically_relative(folder);
    const bool inside = !relative.empty() && *relative.begin() != "..";
    if (inside || named(h.readable, include)) return;
    throw ScriptError(fmt::format(
        "the script may not read '{}' (included from '{}'): a channel file loaded by a script "
        "may include only files in its own folder or below it, or files named on the command "
        "line; move the file there or pass it with --set of an 'input' parameter",
        include, from));
  };
}

// Logs.

int log_gc(lua_State* L) {
  static_cast<DatasetPtr*>(luaL_checkudata(L, 1, kLogType))->~DatasetPtr();
  return 0;
}

Dataset& check_log(lua_State* L, int index) {
  return **static_cast<DatasetPtr*>(luaL_checkudata(L, index, kLogType));
}

void push_log(lua_State* L, Dataset dataset) {
  auto owned = std::make_shared<Dataset>(std::move(dataset));
  host(L).report.logs.push_back(owned);
  void* memory = lua_newuserdatauv(L, sizeof(DatasetPtr), 0);
  new (memory) DatasetPtr(std::move(owned));
  luaL_setmetatable(L, kLogType);
}

int log_channel(lua_State* L) {
  const Dataset& log = check_log(L, 1);
  const std::string name = luaL_checkstring(L, 2);
  push_channel(L, log.at(name), false);
  return 1;
}

int log_has(lua_State* L) {
  lua_pushboolean(L, check_log(L, 1).contains(luaL_checkstring(L, 2)) ? 1 : 0);
  return 1;
}

void push_strings(lua_State* L, const std::vector<std::string>& items) {
  lua_createtable(L, static_cast<int>(items.size()), 0);
  lua_Integer k = 1;
  for (const auto& item : items) {
    lua_pushlstring(L, item.data(), item.size());
    lua_rawseti(L, -2, k++);
  }
}

int log_names(lua_State* L) {
  push_strings(L, check_log(L, 1).names());
  return 1;
}

// log:add(channel [, name]): adds (or replaces) a channel, e.g. before write_log.
int log_add(lua_State* L) {
  Dataset& log = check_log(L, 1);
  ChannelPtr c = check_channel(L, 2);
  if (!lua_isnoneornil(L, 3)) {
    ChannelInfo info = c->info();
    info.name = luaL_checkstring(L, 3);
    c = c->with_info(std::move(info));
  }
  log.put(c);
  push_channel(L, c, false);
  return 1;
}

// log:define(name, expression [, {unit=, dialect=}]): an expression channel (docs/channel-files.md)
// evaluated through the channel graph and added to the log.
int log_define(lua_State* L) {
  Dataset& log = check_log(L, 1);
  const std::string name = luaL_checkstring(L, 2);
  const std::string expression = luaL_checkstring(L, 3);
  std::string unit;
  std::string dialect = "standard";
  if (lua_istable(L, 4)) {
    unit = field_string(L, 4, "unit");
    dialect = field_string(L, 4, "dialect", dialect);
  }
  const std::string text =
      fmt::format("dialect {}\nchannel {}{} = {}\n", to_string(dialect_from_string(dialect)), name,
                  unit.empty() ? "" : "[" + unit + "]", expression);
  std::vector<ChannelFile> files{parse_channel_file(text, "expression '" + name + "'")};
  Dataset inputs = log;
  if (inputs.contains(name)) {
    Dataset without(inputs.metadata());
    for (const auto& c : inputs.channels()) {
      if (c->name() != name) without.add(c);
    }
    inputs = std::move(without);
  }
  Graph graph(host(L).registry, std::move(inputs), std::move(files));
  ChannelPtr c = graph.channel(name);
  log.put(c);
  push_channel(L, c);
  return 1;
}

// log:load_channels(path [, {constant = value, ...}]): evaluates every definition of a channel
// file named on the command line (and its includes), adds them to the log and returns them by
// name.
int log_load_channels(lua_State* L) {
  Dataset& log = check_log(L, 1);
  const std::string path = luaL_checkstring(L, 2);
  require_readable(host(L), path);
  GraphOptions options;
  if (lua_istable(L, 3)) {
    lua_pushnil(L);
    while (lua_next(L, 3) != 0) {
      if (lua_type(L, -2) != LUA_TSTRING || lua_type(L, -1) != LUA_TNUMBER) {
        throw ScriptError(
            "constants for load_channels must be names with numbers, e.g. {dx = 3.8}");
      }
      options.constants[lua_tostring(L, -2)] = lua_tonumber(L, -1);
      lua_pop(L, 1);
    }
  }
  Graph graph(host(L).registry, log, load_channel_files({path}, include_check(host(L), path)),
              options);
  const std::vector<std::string> names = graph.definitions();
  const Dataset evaluated = graph.evaluate(names);
  lua_createtable(L, 0, static_cast<int>(names.size()));
  for (const auto& name : names) {
    const ChannelPtr c = evaluated.at(name);
    log.put(c);
    push_channel(L, c);
    lua_setfield(L, -2, name.c_str());
  }
  return 1;
}

int log_warnings(lua_State* L) {
  push_strings(L, check_log(L, 1).metadata().warnings);
  return 1;
}

int log_comments(lua_State* L) {
  push_strings(L, check_log(L, 1).metadata().comments);
  return 1;
}

int log_tostring(lua_State* L) {
  const Dataset& log = check_log(L, 1);
  const std::string text =
      fmt::format("log '{}' ({} channels)", log.metadata().source_path, log.size());
  lua_pushlstring(L, text.data(), text.size());
  return 1;
}

int log_index(lua_State* L) {
  const Dataset& log = check_log(L, 1);
  const std::string key = luaL_checkstring(L, 2);
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(1)) != LUA_TNIL) return 1;
  lua_pop(L, 1);
  const FileMetadata& meta = log.metadata();
  if (key == "path") {
    lua_pushstring(L, meta.source_path.c_str());
  } else if (key == "format") {
    lua_pushstring(L, meta.format.c_str());
  } else if (key == "producer") {
    lua_pushstring(L, meta.producer.c_str());
  } else {
    throw ScriptError(fmt::format(
        "a log has no field or method '{}'; use log:channel('{}') for a channel", key, key));
  }
  return 1;
}

void open_log_type(lua_State* L) {
  luaL_newmetatable(L, kLogType);
  lua_pushcfunction(L, log_gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, guarded<log_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pushstring(L, kLogType);
  lua_setfield(L, -2, "__metatable");
  const luaL_Reg methods[] = {
      {"channel", guarded<log_channel>},
      {"has", guarded<log_has>},
      {"names", guarded<log_names>},
      {"add", guarded<log_add>},
      {"warnings", guarded<log_warnings>},
      {"comments", guarded<log_comments>},
      {"define", guarded<log_define>},
      {"load_channels", guarded<log_load_channels>},
      {nullptr, nullptr},
  };
  luaL_newlib(L, methods);
  lua_pushcclosure(L, guarded<log_index>, 1);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
}

// mathchan.open(path | index): reads a log named on the command line.
int mathchan_open(lua_State* L) {
  ScriptHost& h = host(L);
  if (h.options == nullptr) throw ScriptError("logs cannot be opened while describing a script");
  std::string path;
  if (lua_isinteger(L, 1)) {
    const lua_Integer i = lua_tointeger(L, 1);
    const auto& logs = h.options->logs;
    if (i < 1 || static_cast<std::size_t>(i) > logs.size()) {
      throw UsageError(
          fmt::format("the script asks for log {} but {} log(s) were named on the command line; "
                      "run it as 'mathchan run {} LOG...'",
                      i, logs.size(), h.report.script));
    }
    path = logs[static_cast<std::size_t>(i - 1)];
  } else {
    path = luaL_checkstring(L, 1);
    require_readable(h, path);
  }
  if (!h.options->open_log) throw ScriptError("this build of mathchan cannot read logs");
  push_log(L, h.options->open_log(path));
  return 1;
}

// Channels from Lua tables.

std::vector<double> check_numbers(lua_State* L, int index, const char* what) {
  luaL_checktype(L, index, LUA_TTABLE);
  const lua_Integer n = luaL_len(L, index);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max<lua_Integer>(n, 0)));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_geti(L, index, i);
    if (lua_type(L, -1) != LUA_TNUMBER) {
      throw ScriptError(fmt::format("'{}' must hold only numbers; element {} is a {}", what, i,
                                    luaL_typename(L, -1)));
    }
    out.push_back(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  return out;
}

// mathchan.channel{name=, time= (table of seconds, or a channel to share its time base),
// values=, unit=, convention=}
int mathchan_channel(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  ChannelInfo info;
  info.name = field_string(L, 1, "name");
  info.unit = field_string(L, 1, "unit");
  info.description = field_string(L, 1, "description");
  info.attributes["source"] = "script";
  const std::string convention = field_string(L, 1, "convention");
  if (!convention.empty()) info.convention = sign_convention_from_string(convention);
  lua_getfield(L, 1, "values");
  std::vector<double> values = check_numbers(L, lua_gettop(L), "values");
  lua_pop(L, 1);
  lua_getfield(L, 1, "time");
  TimeBasePtr time;
  if (const ChannelPtr* like = test_channel(L, -1)) {
    time = (*like)->time_base();
  } else if (lua_istable(L, -1)) {
    time = TimeBase::create(check_numbers(L, lua_gettop(L), "time"), std::nullopt,
                            "time of channel '" + info.name + "'");
  } else {
    throw ScriptError(
        "mathchan.channel needs 'time': a table of seconds or a channel whose time base to share");
  }
  lua_pop(L, 1);
  push_channel(L, Channel::create(std::move(info), std::move(time), std::move(values)));
  return 1;
}

// Operators.

std::map<std::string, ParamValue, std::less<>> check_params(lua_State* L, int index,
                                                            const std::string& op) {
  std::map<std::string, ParamValue, std::less<>> params;
  if (lua_isnoneornil(L, index)) return params;
  luaL_checktype(L, index, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) {
      throw ScriptError(
          fmt::format("parameters of operator '{}' must be named, e.g. {{cutoff = 2}}", op));
    }
    const std::string key = lua_tostring(L, -2);
    params[key] = to_param_value(L, lua_gettop(L), fmt::format("parameter '{}' of '{}'", key, op));
    lua_pop(L, 1);
  }
  return params;
}

// Inputs: one channel, or a table of channels in the operator's order and/or by input name.
std::vector<ChannelPtr> check_inputs(lua_State* L, int index, const Operator& op) {
  std::vector<ChannelPtr> inputs;
  if (const ChannelPtr* one = test_channel(L, index)) {
    inputs.push_back(*one);
    return inputs;
  }
  if (lua_isnoneornil(L, index)) return inputs;
  luaL_checktype(L, index, LUA_TTABLE);
  const auto& specs = op.info.inputs;
  inputs.resize(specs.size());
  std::size_t last = 0;
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    std::size_t slot = specs.size();
    if (lua_isinteger(L, -2)) {
      const lua_Integer i = lua_tointeger(L, -2);
      if (i >= 1 && static_cast<std::size_t>(i) <= specs.size()) {
        slot = static_cast<std::size_t>(i - 1);
      } else {
        throw OperatorError::WrongInputCount(op.info.name, specs.size(),
                                             static_cast<std::size_t>(std::max<lua_Integer>(i, 0)));
      }
    } else if (lua_type(L, -2) == LUA_TSTRING) {
      const std::string name = lua_tostring(L, -2);
      std::vector<std::string> names;
      for (std::size_t i = 0; i < specs.size(); ++i) {
        names.push_back(specs[i].name);
        if (specs[i].name == name) slot = i;
      }
      if (slot == specs.size()) {
        throw OperatorError(fmt::format("operator '{}' has no input '{}'{}", op.info.name, name,
                                        did_you_mean(nearest_names(name, names))));
      }
    }
    if (slot < specs.size()) {
      const ChannelPtr* c = test_channel(L, -1);
      if (c == nullptr) {
        throw OperatorError(fmt::format("input '{}' of operator '{}' must be a channel, got a {}",
                                        specs[slot].name, op.info.name, luaL_typename(L, -1)));
      }
      inputs[slot] = *c;
      last = std::max(last, slot + 1);
    }
    lua_pop(L, 1);
  }
  std::size_t required = 0;
  for (const auto& spec : specs) required += spec.optional ? 0 : 1;
  inputs.resize(std::max(last, required));
  return inputs;
}

OperatorResult call_operator(lua_State* L) {
  const std::string name = luaL_checkstring(L, 1);
  const Registry& registry = host(L).registry;
  const Operator& op = registry.at(name);
  std::vector<ChannelPtr> inputs = check_inputs(L, 2, op);
  const auto params = check_params(L, 3, name);
  return registry.call(name, std::move(inputs), params);
}

// mathchan.call(name, inputs, params) -> {channel=, channels={...}, values={...}, units={...}}
int mathchan_call(lua_State* L) {
  OperatorResult result = call_operator(L);
  lua_createtable(L, 0, 4);
  lua_createtable(L, static_cast<int>(result.channels.size()), 0);
  lua_Integer k = 1;
  for (const auto& c : result.channels) {
    push_channel(L, c);
    lua_pushvalue(L, -1);
    lua_rawseti(L, -3, k++);
    lua_setfield(L, -2, c->name().c_str());
  }
  lua_setfield(L, -2, "channels");
  if (!result.channels.empty()) {
    push_channel(L, result.channels.front());
    lua_setfield(L, -2, "channel");
  }
  lua_createtable(L, 0, static_cast<int>(result.values.size()));
  lua_createtable(L, 0, static_cast<int>(result.values.size()));
  for (const auto& [key, scalar] : result.values) {
    lua_pushnumber(L, scalar.value);
    lua_setfield(L, -3, key.c_str());
    lua_pushstring(L, scalar.unit.c_str());
    lua_setfield(L, -2, key.c_str());
  }
  lua_setfield(L, -3, "units");
  lua_setfield(L, -2, "values");
  return 1;
}

// mathchan.apply(name, inputs, params) -> the operator's main channel
int mathchan_apply(lua_State* L) {
  const std::string name = luaL_checkstring(L, 1);
  OperatorResult result = call_operator(L);
  if (result.channels.empty()) {
    throw OperatorError(fmt::format(
        "operator '{}' returns values, not a channel; use mathchan.call('{}', ...).values", name,
        name));
  }
  push_channel(L, result.channels.front());
  return 1;
}

int mathchan_operators(lua_State* L) {
  push_strings(L, host(L).registry.names());
  return 1;
}

// Windows.

int mathchan_window(lua_State* L) {
  const double from = luaL_checknumber(L, 1);
  const double to = luaL_checknumber(L, 2);
  if (!(from <= to)) {
    throw OperatorError(fmt::format(
        "window from {} s to {} s ends before it starts; swap the two times", from, to));
  }
  push_window(L, from, to);
  return 1;
}

// mathchan.where(condition [, {min_duration=}]) -> windows where the condition is non-zero
int mathchan_where(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  double min_duration = 0.0;
  if (lua_istable(L, 2)) min_duration = field_number(L, 2, "min_duration").value_or(0.0);
  const TimeBase& time = *c->time_base();
  lua_newtable(L);
  lua_Integer k = 1;
  std::size_t i = 0;
  while (i < c->size()) {
    const auto on = [&](std::size_t j) { return !std::isnan((*c)[j]) && (*c)[j] != 0.0; };
    if (!on(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < c->size() && on(j + 1)) ++j;
    if (time[j] - time[i] >= min_duration) {
      push_window(L, time[i], time[j]);
      lua_rawseti(L, -2, k++);
    }
    i = j + 1;
  }
  return 1;
}

// mathchan.laps(heading, window) -> the whole laps of a circle inside the window, in order: each
// lap ends where the unwrapped heading (deg) has turned another 360 degrees since the window's
// first finite sample (crossing times interpolated). Empty when not even one lap fits.
int mathchan_laps(lua_State* L) {
  const ChannelPtr& heading = check_channel(L, 1);
  const TimeWindow w = check_window(L, 2);
  double scale = 1.0;
  if (!heading->unit().empty() && heading->unit() != "deg") {
    scale = unit_conversion(heading->unit(), "deg").scale;
  }
  const TimeBase& time = *heading->time_base();
  lua_newtable(L);
  lua_Integer k = 1;
  bool started = false;
  double lap_start = 0.0;
  double start_angle = 0.0;
  double unwrapped = 0.0;
  double previous = 0.0;
  double previous_time = 0.0;
  double previous_turned = 0.0;
  int laps = 0;
  for (std::size_t i = time.lower_index(w.from); i < heading->size() && time[i] <= w.to; ++i) {
    const double value = (*heading)[i] * scale;
    if (std::isnan(value)) continue;
    if (!started) {
      started = true;
      lap_start = previous_time = time[i];
      start_angle = unwrapped = previous = value;
      continue;
    }
    const double step = std::remainder(value - previous, 360.0);
    unwrapped += step;
    previous = value;
    const double turned = std::abs(unwrapped - start_angle);
    const double target = 360.0 * (laps + 1);
    if (turned >= target) {
      const double f = (target - previous_turned) / (turned - previous_turned);
      const double end = previous_time + f * (time[i] - previous_time);
      push_window(L, lap_start, end);
      lua_rawseti(L, -2, k++);
      lap_start = end;
      ++laps;
    }
    previous_turned = turned;
    previous_time = time[i];
  }
  return 1;
}

// Results.

// mathchan.value(name, value [, unit [, description]]) or mathchan.value{name=, value=, unit=}
int mathchan_value(lua_State* L) {
  ScriptValue v;
  if (lua_istable(L, 1)) {
    v.name = field_string(L, 1, "name");
    const auto value = field_number(L, 1, "value");
    if (!value) throw ScriptError("mathchan.value needs a number 'value'");
    v.value = *value;
    v.unit = field_string(L, 1, "unit");
    v.description = field_string(L, 1, "description");
  } else {
    v.name = luaL_checkstring(L, 1);
    v.value = luaL_checknumber(L, 2);
    v.unit = luaL_optstring(L, 3, "");
    v.description = luaL_optstring(L, 4, "");
  }
  if (v.name.empty()) throw ScriptError("mathchan.value needs a 'name'");
  ScriptReport& report = host(L).report;
  for (const auto& other : report.values) {
    if (other.name == v.name) {
      throw ScriptError(
          fmt::format("value '{}' is reported twice; give each value its own name", v.name));
    }
  }
  lua_pushnumber(L, v.value);
  report.values.push_back(std::move(v));
  return 1;
}

// mathchan.check{name=, value=, limit=, unit=, clause=, compare="<=", pass=} -> pass
int mathchan_check(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  ScriptCheck check;
  check.name = field_string(L, 1, "name");
  if (check.name.empty()) throw ScriptError("mathchan.check needs a 'name'");
  check.clause = field_string(L, 1, "clause");
  check.unit = field_string(L, 1, "unit");
  const auto value = field_number(L, 1, "value");
  if (!value) {
    throw ScriptError(
        fmt::format("check '{}' needs a number 'value' (the measured quantity)", check.name));
  }
  check.value = *value;
  const auto limit = field_number(L, 1, "limit");
  check.limit = limit.value_or(std::nan(""));
  lua_getfield(L, 1, "pass");
  const bool has_pass = !lua_isnil(L, -1);
  const bool given_pass = lua_toboolean(L, -1) != 0;
  lua_pop(L, 1);
  check.comparison = field_string(L, 1, "compare", has_pass ? "" : "<=");
  if (!check.comparison.empty()) {
    const std::string& op = check.comparison;
    if (op != "<=" && op != "<" && op != ">=" && op != ">") {
      throw ScriptError(fmt::format(
          "check '{}': compare must be one of '<=', '<', '>=', '>', got '{}'", check.name, op));
    }
    if (!limit) {
      throw ScriptError(
          fmt::format("check '{}' needs a number 'limit' (or an explicit 'pass')", check.name));
    }
  }
  if (has_pass) {
    check.pass = given_pass;
  } else {
    const std::string& op = check.comparison;
    const double a = check.value;
    const double b = check.limit;
    check.pass = op == "<=" ? a <= b : op == "<" ? a < b : op == ">=" ? a >= b : a > b;
  }
  lua_pushboolean(L, check.pass ? 1 : 0);
  host(L).report.checks.push_back(std::move(check));
  return 1;
}

std::string cell_text(lua_State* L, int index) {
  if (lua_type(L, index) == LUA_TNUMBER) return format_number(lua_tonumber(L, index));
  size_t length = 0;
  const char* text = luaL_tolstring(L, index, &length);
  std::string out(text, length);
  lua_pop(L, 1);
  return out;
}

// mathchan.table{title=, columns={...}, rows={{...}, ...}}
int mathchan_table(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  ScriptTable table;
  table.title = field_string(L, 1, "title");
  lua_getfield(L, 1, "columns");
  luaL_checktype(L, -1, LUA_TTABLE);
  for (lua_Integer i = 1; i <= luaL_len(L, -1); ++i) {
    lua_geti(L, -1, i);
    table.columns.push_back(cell_text(L, lua_gettop(L)));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  lua_getfield(L, 1, "rows");
  if (!lua_isnil(L, -1)) {
    luaL_checktype(L, -1, LUA_TTABLE);
    for (lua_Integer r = 1; r <= luaL_len(L, -1); ++r) {
      lua_geti(L, -1, r);
      luaL_checktype(L, -1, LUA_TTABLE);
      std::vector<std::string> row;
      for (lua_Integer i = 1; i <= luaL_len(L, -1); ++i) {
        lua_geti(L, -1, i);
        row.push_back(cell_text(L, lua_gettop(L)));
        lua_pop(L, 1);
      }
      if (row.size() != table.columns.size()) {
        throw ScriptError(fmt::format("row {} of table '{}' has {} cells for {} columns", r,
                                      table.title, row.size(), table.columns.size()));
      }
      table.rows.push_back(std::move(row));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  host(L).report.tables.push_back(std::move(table));
  return 0;
}

// mathchan.plot{title=, y=channel or {channels}, x=channel, window=}
int mathchan_plot(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  ScriptPlot plot;
  plot.title = field_string(L, 1, "title");
  lua_getfield(L, 1, "y");
  if (const ChannelPtr* one = test_channel(L, -1)) {
    plot.y.push_back(*one);
  } else {
    luaL_checktype(L, -1, LUA_TTABLE);
    for (lua_Integer i = 1; i <= luaL_len(L, -1); ++i) {
      lua_geti(L, -1, i);
      plot.y.push_back(check_channel(L, -1));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  if (plot.y.empty()) throw ScriptError("mathchan.plot needs at least one channel in 'y'");
  lua_getfield(L, 1, "x");
  if (!lua_isnil(L, -1)) plot.x = check_channel(L, -1);
  lua_pop(L, 1);
  lua_getfield(L, 1, "window");
  if (!lua_isnil(L, -1)) {
    const TimeWindow w = check_window(L, lua_gettop(L));
    plot.from = w.from;
    plot.to = w.to;
  }
  lua_pop(L, 1);
  host(L).report.plots.push_back(std::move(plot));
  return 0;
}

// mathchan.measure({channels...}, window [, title]) -> rows; also reported as a table
int mathchan_measure(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const TimeWindow w = check_window(L, 2);
  const std::string title =
      luaL_optstring(L, 3, fmt::format("Measure {:.3f} to {:.3f} s", w.from, w.to).c_str());
  host(L).report.measure_window = std::make_pair(w.from, w.to);
  ScriptTable table;
  table.title = title;
  table.columns = {"channel", "unit",    "start", "end",   "difference", "max",
                   "min",     "average", "std",   "count", "duration"};
  lua_newtable(L);
  const int result = lua_gettop(L);
  for (lua_Integer i = 1; i <= luaL_len(L, 1); ++i) {
    lua_geti(L, 1, i);
    const ChannelPtr sliced = slice(host(L), check_channel(L, -1), w.from, w.to);
    lua_pop(L, 1);
    push_channel(L, sliced);
    lua_getfield(L, -1, "stats");
    lua_insert(L, -2);
    lua_call(L, 1, 1);
    const int stats = lua_gettop(L);
    std::vector<std::string> row{sliced->name(), sliced->unit()};
    for (const char* key :
         {"start", "finish", "difference", "max", "min", "average", "std", "count", "duration"}) {
      lua_getfield(L, stats, key);
      row.push_back(format_number(lua_tonumber(L, -1)));
      lua_pop(L, 1);
    }
    table.rows.push_back(std::move(row));
    lua_setfield(L, result, sliced->name().c_str());
  }
  host(L).report.tables.push_back(std::move(table));
  return 1;
}

// Outputs.

// mathchan.write_text(path, text): path must be an 'output' parameter given with --set
int mathchan_write_text(lua_State* L) {
  ScriptHost& h = host(L);
  const std::string path = luaL_checkstring(L, 1);
  size_t length = 0;
  const char* text = luaL_checklstring(L, 2, &length);
  require_writable(h, path);
  const std::string content(text, length);
  write_file_atomically(
      path, [&](std::ostream& out) { out << content; }, h.input_paths);
  return 0;
}

// mathchan.write_log(path, log | {channels...})
int mathchan_write_log(lua_State* L) {
  ScriptHost& h = host(L);
  const std::string path = luaL_checkstring(L, 1);
  require_writable(h, path);
  if (h.options == nullptr || !h.options->write_log) {
    throw ScriptError("this build of mathchan cannot write logs");
  }
  Dataset dataset;
  if (luaL_testudata(L, 2, kLogType) != nullptr) {
    dataset = check_log(L, 2);
  } else {
    luaL_checktype(L, 2, LUA_TTABLE);
    for (lua_Integer i = 1; i <= luaL_len(L, 2); ++i) {
      lua_geti(L, 2, i);
      dataset.add(check_channel(L, -1));
      lua_pop(L, 1);
    }
  }
  for (const auto& input : h.input_paths) {
    if (canonical(input) == canonical(path)) throw OutputError::WouldOverwriteInput(path);
  }
  dataset.metadata().source_path.clear();
  h.options->write_log(dataset, path);
  return 0;
}

// print(...): to the runner's output, values separated by tabs.
int script_print(lua_State* L) {
  std::string line;
  const int n = lua_gettop(L);
  for (int i = 1; i <= n; ++i) {
    size_t length = 0;
    const char* text = luaL_tolstring(L, i, &length);
    if (i > 1) line += '\t';
    line.append(text, length);
    lua_pop(L, 1);
  }
  ScriptHost& h = host(L);
  if (h.options != nullptr && h.options->print) h.options->print(line);
  return 0;
}

// Parameters.

ScriptParamType param_type(const std::string& text, const std::string& name) {
  for (const auto type :
       {ScriptParamType::kNumber, ScriptParamType::kString, ScriptParamType::kBoolean,
        ScriptParamType::kInput, ScriptParamType::kOutput}) {
    if (text == to_string(type)) return type;
  }
  throw ScriptError(fmt::format(
      "parameter '{}' has unknown type '{}'; use number, string, boolean, input or output", name,
      text));
}

std::optional<bool> parse_boolean(const std::string& text) {
  for (const char* yes : {"true", "yes", "on", "1"}) {
    if (text == yes) return true;
  }
  for (const char* no : {"false", "no", "off", "0"}) {
    if (text == no) return false;
  }
  return std::nullopt;
}

// Pushes the value of parameter `p` given as text; throws UsageError when it does not fit.
void push_param_value(lua_State* L, const ScriptParam& p, const std::string& text,
                      std::string_view origin) {
  switch (p.type) {
    case ScriptParamType::kNumber: {
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() || !std::isfinite(value)) {
        throw UsageError(fmt::format("parameter '{}' ({}) must be a number{}, got '{}'", p.name,
                                     origin, p.unit.empty() ? "" : " in " + p.unit, text));
      }
      lua_pushnumber(L, value);
      return;
    }
    case ScriptParamType::kBoolean: {
      const auto value = parse_boolean(text);
      if (!value) {
        throw UsageError(fmt::format("parameter '{}' ({}) must be true or false, got '{}'", p.name,
                                     origin, text));
      }
      lua_pushboolean(L, *value ? 1 : 0);
      return;
    }
    case ScriptParamType::kString:
    case ScriptParamType::kInput:
    case ScriptParamType::kOutput:
      lua_pushlstring(L, text.data(), text.size());
      return;
  }
}

std::string default_text(lua_State* L, int index, ScriptParamType type) {
  switch (lua_type(L, index)) {
    case LUA_TNUMBER:
      if (type != ScriptParamType::kNumber) break;
      return fmt::format("{}", lua_tonumber(L, index));
    case LUA_TBOOLEAN:
      if (type != ScriptParamType::kBoolean) break;
      return lua_toboolean(L, index) != 0 ? "true" : "false";
    case LUA_TSTRING:
      if (type == ScriptParamType::kNumber || type == ScriptParamType::kBoolean) break;
      return lua_tostring(L, index);
    default:
      break;
  }
  throw ScriptError(fmt::format("the default of a parameter of type '{}' cannot be a {}",
                                to_string(type), luaL_typename(L, index)));
}

struct StopAfterParams {};
const StopAfterParams kStopAfterParams{};

// mathchan.params{ {name=, default=, type=, unit=, description=}, ... } -> {name = value}
int mathchan_params(lua_State* L) {
  ScriptHost& h = host(L);
  luaL_checktype(L, 1, LUA_TTABLE);
  if (h.params_declared) {
    throw ScriptError("mathchan.params is called twice; declare all parameters in one call");
  }
  h.params_declared = true;
  std::vector<ScriptParam> params;
  for (lua_Integer i = 1; i <= luaL_len(L, 1); ++i) {
    lua_geti(L, 1, i);
    const int entry = lua_gettop(L);
    if (!lua_istable(L, entry)) {
      throw ScriptError(
          fmt::format("parameter {} must be a table {{name = ..., default = ..., unit = ..., "
                      "description = ...}}",
                      i));
    }
    ScriptParam p;
    p.name = field_string(L, entry, "name");
    if (p.name.empty()) throw ScriptError(fmt::format("parameter {} needs a 'name'", i));
    for (const auto& other : params) {
      if (other.name == p.name) {
        throw ScriptError(fmt::format("parameter '{}' is declared twice", p.name));
      }
    }
    p.unit = field_string(L, entry, "unit");
    p.description = field_string(L, entry, "description");
    const std::string type = field_string(L, entry, "type");
    lua_getfield(L, entry, "default");
    const int def = lua_gettop(L);
    if (!type.empty()) {
      p.type = param_type(type, p.name);
    } else if (lua_type(L, def) == LUA_TBOOLEAN) {
      p.type = ScriptParamType::kBoolean;
    } else if (lua_type(L, def) == LUA_TSTRING) {
      p.type = ScriptParamType::kString;
    } else if (lua_type(L, def) != LUA_TNUMBER) {
      throw ScriptError(fmt::format(
          "parameter '{}' needs a 'default' or a 'type' (number, string, boolean, input, "
          "output)",
          p.name));
    }
    if (!lua_isnil(L, def)) p.default_value = default_text(L, def, p.type);
    lua_pop(L, 2);
    params.push_back(std::move(p));
  }
  h.info.params = params;
  if (h.options == nullptr) {
    lua_pushlightuserdata(L, const_cast<StopAfterParams*>(&kStopAfterParams));
    return lua_error(L);
  }
  std::vector<std::string> names;
  for (const auto& p : params) names.push_back(p.name);
  for (const auto& [key, value] : h.options->set) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw UsageError(fmt::format(
          "script '{}' has no parameter '{}'{}; 'mathchan run {} --help' lists them",
          h.info.chunk_name, key, did_you_mean(nearest_names(key, names)), h.report.script));
    }
  }
  lua_createtable(L, 0, static_cast<int>(params.size()));
  for (const auto& p : params) {
    const auto given = h.options->set.find(p.name);
    if (given != h.options->set.end()) {
      push_param_value(L, p, given->second, "--set");
      if (p.type == ScriptParamType::kInput) {
        h.readable.push_back(canonical(given->second));
        h.input_paths.push_back(given->second);
      }
      if (p.type == ScriptParamType::kOutput) h.writable.push_back(canonical(given->second));
    } else if (p.default_value) {
      push_param_value(L, p, *p.default_value, "default");
    } else {
      continue;
    }
    const int top = lua_gettop(L);
    ParamValue recorded;
    if (lua_type(L, top) == LUA_TBOOLEAN) {
      recorded = std::string(lua_toboolean(L, top) != 0 ? "true" : "false");
    } else {
      recorded = to_param_value(L, top, p.name);
    }
    h.report.parameters.emplace_back(p.name, recorded);
    lua_setfield(L, -2, p.name.c_str());
  }
  return 1;
}

}  // namespace

bool is_stop_after_params(lua_State* L, int index) {
  return lua_touserdata(L, index) == &kStopAfterParams;
}

ParamValue to_param_value(lua_State* L, int index, const std::string& what) {
  switch (lua_type(L, index)) {
    case LUA_TNUMBER:
      return lua_tonumber(L, index);
    case LUA_TBOOLEAN:
      return lua_toboolean(L, index) != 0 ? 1.0 : 0.0;
    case LUA_TSTRING:
      return std::string(lua_tostring(L, index));
    default:
      throw ScriptError(fmt::format("{} must be a number, boolean or text, got a {}", what,
                                    luaL_typename(L, index)));
  }
}

void open_mathchan_module(lua_State* L) {
  open_channel_type(L);
  open_log_type(L);
  const luaL_Reg functions[] = {
      {"params", guarded<mathchan_params>},
      {"open", guarded<mathchan_open>},
      {"channel", guarded<mathchan_channel>},
      {"call", guarded<mathchan_call>},
      {"apply", guarded<mathchan_apply>},
      {"operators", guarded<mathchan_operators>},
      {"window", guarded<mathchan_window>},
      {"where", guarded<mathchan_where>},
      {"laps", guarded<mathchan_laps>},
      {"value", guarded<mathchan_value>},
      {"check", guarded<mathchan_check>},
      {"table", guarded<mathchan_table>},
      {"plot", guarded<mathchan_plot>},
      {"measure", guarded<mathchan_measure>},
      {"write_text", guarded<mathchan_write_text>},
      {"write_log", guarded<mathchan_write_log>},
      {nullptr, nullptr},
  };
  luaL_newlib(L, functions);
  ScriptHost& h = host(L);
  const std::vector<std::string> logs =
      h.options != nullptr ? h.options->logs : std::vector<std::string>{};
  push_strings(L, logs);
  lua_setfield(L, -2, "inputs");
  lua_pushstring(L, std::string(version()).c_str());
  lua_setfield(L, -2, "version");
  lua_pushstring(L, h.info.chunk_name.c_str());
  lua_setfield(L, -2, "script");
  lua_setglobal(L, "mathchan");
  lua_pushcfunction(L, guarded<script_print>);
  lua_setglobal(L, "print");
}

}  // namespace mathchan::lua
