#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lua/script_host.hpp"
#include "mathchan/measure.hpp"
#include "mathchan/units.hpp"

namespace mathchan::lua {

namespace {

constexpr const char* kChannelType = "mathchan.Channel";
constexpr const char* kWindowType = "mathchan.Window";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The userdata: the channel and the bytes it counts against the memory limit.
struct ChannelBox {
  ChannelPtr channel;
  std::size_t bytes = 0;
};

int channel_gc(lua_State* L) {
  auto* box = static_cast<ChannelBox*>(luaL_checkudata(L, 1, kChannelType));
  ScriptHost& h = host(L);
  h.channel_bytes -= std::min(h.channel_bytes, box->bytes);
  box->~ChannelBox();
  return 0;
}

std::string describe_channel(const Channel& c) {
  std::string text = fmt::format("channel '{}'", c.name());
  if (!c.unit().empty()) text += fmt::format(" [{}]", c.unit());
  text += fmt::format(", {} samples", c.size());
  if (c.size() > 0) {
    text += fmt::format(", {:.3f} to {:.3f} s", c.time_base()->front(), c.time_base()->back());
  }
  return text;
}

int channel_tostring(lua_State* L) {
  const std::string text = describe_channel(*check_channel(L, 1));
  lua_pushlstring(L, text.data(), text.size());
  return 1;
}

int channel_len(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(check_channel(L, 1)->size()));
  return 1;
}

// The only way a script builds a derived channel from samples: checks invariants once.
ChannelPtr derived(const Channel& like, std::string name, std::string unit,
                   std::vector<double> values) {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  info.attributes["source"] = "script";
  return Channel::create(std::move(info), like.time_base(), std::move(values));
}

void require_aligned(const Channel& a, const Channel& b, std::string_view what) {
  if (!a.aligned_with(b)) {
    throw GraphError(fmt::format(
        "cannot {} channels '{}' and '{}': they are on different time bases; resample one onto "
        "the other first (mathchan.apply('resample', ...))",
        what, a.name(), b.name()));
  }
}

// Splits "m/s" into ("m", "s"); "1/s" into ("", "s").
std::pair<std::string, std::string> split_unit(const std::string& unit) {
  const auto slash = unit.find('/');
  std::string num = slash == std::string::npos ? unit : unit.substr(0, slash);
  std::string den = slash == std::string::npos ? "" : unit.substr(slash + 1);
  if (num == "1") num.clear();
  return {num, den};
}

std::string join_factors(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + "*" + b;
}

// Unit of a*b (divide = false) or a/b (divide = true) as a text parse_unit understands;
// "" when either side is unknown.
std::string combine_units(const std::string& a, const std::string& b, bool divide) {
  if (a.empty() && b.empty()) return "";
  if ((!a.empty() && !parse_unit(a)) || (!b.empty() && !parse_unit(b))) return "";
  const auto [an, ad] = split_unit(a);
  const auto [bn, bd] = split_unit(b);
  const std::string num = divide ? join_factors(an, bd) : join_factors(an, bn);
  const std::string den = divide ? join_factors(ad, bn) : join_factors(ad, bd);
  if (den.empty()) return num;
  return (num.empty() ? "1" : num) + "/" + den;
}

enum class Arith { kAdd, kSub, kMul, kDiv, kPow };

const char* symbol(Arith op) {
  switch (op) {
    case Arith::kAdd:
      return "+";
    case Arith::kSub:
      return "-";
    case Arith::kMul:
      return "*";
    case Arith::kDiv:
      return "/";
    case Arith::kPow:
      return "^";
  }
  return "?";
}

double apply(Arith op, double a, double b) {
  switch (op) {
    case Arith::kAdd:
      return a + b;
    case Arith::kSub:
      return a - b;
    case Arith::kMul:
      return a * b;
    case Arith::kDiv:
      return a / b;
    case Arith::kPow:
      return std::pow(a, b);
  }
  return kNaN;
}

std::string number_text(double v) { return fmt::format("{}", v); }

template <Arith Op>
int channel_arith(lua_State* L) {
  const ChannelPtr* a = test_channel(L, 1);
  const ChannelPtr* b = test_channel(L, 2);
  const Channel& like = a != nullptr ? **a : **b;
  const std::size_t n = like.size();
  std::vector<double> out(n);
  std::string unit;
  std::string name;
  if (a != nullptr && b != nullptr) {
    require_aligned(**a, **b, fmt::format("combine ('{}')", symbol(Op)));
    ChannelPtr right = *b;
    if (Op == Arith::kAdd || Op == Arith::kSub) {
      const std::string& ua = (*a)->unit();
      const std::string& ub = (*b)->unit();
      unit = ua.empty() ? ub : ua;
      if (!ua.empty() && !ub.empty() && ua != ub) {
        if (!units_compatible(ua, ub)) {
          throw OperatorError(fmt::format(
              "cannot {} channel '{}' [{}] and channel '{}' [{}]: the units do not match",
              Op == Arith::kAdd ? "add" : "subtract", (*a)->name(), ua, (*b)->name(), ub));
        }
        const UnitConversion conversion = unit_conversion(ub, ua);
        std::vector<double> converted((*b)->values().begin(), (*b)->values().end());
        for (double& v : converted) v = conversion.apply(v);
        ChannelInfo info = (*b)->info();
        info.unit = ua;
        right = Channel::create(std::move(info), (*b)->time_base(), std::move(converted));
      }
    } else if (Op == Arith::kMul || Op == Arith::kDiv) {
      unit = combine_units((*a)->unit(), (*b)->unit(), Op == Arith::kDiv);
    }
    for (std::size_t i = 0; i < n; ++i) out[i] = apply(Op, (**a)[i], (*right)[i]);
    name = fmt::format("{}{}{}", (*a)->name(), symbol(Op), (*b)->name());
  } else if (a != nullptr) {
    const double k = luaL_checknumber(L, 2);
    for (std::size_t i = 0; i < n; ++i) out[i] = apply(Op, (**a)[i], k);
    unit = (Op == Arith::kPow) ? "" : (*a)->unit();
    if (Op == Arith::kPow && !(*a)->unit().empty() && k == std::round(k) && k != 0.0) {
      unit = fmt::format("{}^{}", (*a)->unit(), static_cast<long long>(k));
      if (!parse_unit(unit)) unit.clear();
    }
    name = fmt::format("{}{}{}", (*a)->name(), symbol(Op), number_text(k));
  } else {
    const double k = luaL_checknumber(L, 1);
    for (std::size_t i = 0; i < n; ++i) out[i] = apply(Op, k, (**b)[i]);
    if (Op == Arith::kAdd || Op == Arith::kSub || Op == Arith::kMul) unit = (*b)->unit();
    if (Op == Arith::kDiv) unit = combine_units("", (*b)->unit(), true);
    name = fmt::format("{}{}{}", number_text(k), symbol(Op), (*b)->name());
  }
  push_channel(L, derived(like, std::move(name), std::move(unit), std::move(out)));
  return 1;
}

int channel_unm(lua_State* L) {
  const ChannelPtr& a = check_channel(L, 1);
  std::vector<double> out(a->values().begin(), a->values().end());
  for (double& v : out) v = -v;
  push_channel(L, derived(*a, "-" + a->name(), a->unit(), std::move(out)));
  return 1;
}

// ch:at(t): linear interpolation between the neighbouring samples.
int channel_at(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  const double t = luaL_checknumber(L, 2);
  const TimeBase& time = *c->time_base();
  if (c->size() == 0 || !(t >= time.front() && t <= time.back())) {
    throw OperatorError(
        fmt::format("time {} s is outside {}; ask only for times inside the channel's range", t,
                    describe_channel(*c)));
  }
  std::size_t i = time.lower_index(t);
  double value = (*c)[i];
  if (time[i] != t && i > 0) {
    const double w = (t - time[i - 1]) / (time[i] - time[i - 1]);
    value = (*c)[i - 1] + w * ((*c)[i] - (*c)[i - 1]);
  }
  lua_pushnumber(L, value);
  return 1;
}

void push_array(lua_State* L, std::span<const double> values) {
  lua_createtable(L, static_cast<int>(std::min<std::size_t>(values.size(), 1u << 30)), 0);
  lua_Integer k = 1;
  for (const double v : values) {
    lua_pushnumber(L, v);
    lua_rawseti(L, -2, k++);
  }
}

int channel_values(lua_State* L) {
  push_array(L, check_channel(L, 1)->values());
  return 1;
}

int channel_time(lua_State* L) {
  push_array(L, check_channel(L, 1)->time_base()->seconds());
  return 1;
}

// ch:slice(from, to) or ch:slice(window)
int channel_slice(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  TimeWindow w;
  if (lua_isnumber(L, 2)) {
    w.from = luaL_checknumber(L, 2);
    w.to = luaL_checknumber(L, 3);
  } else {
    w = check_window(L, 2);
  }
  push_channel(L, slice(host(L), c, w.from, w.to));
  return 1;
}

int channel_convert(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  const std::string unit = luaL_checkstring(L, 2);
  if (c->unit().empty()) {
    throw OperatorError(
        fmt::format("channel '{}' has no unit to convert from; give it one with "
                    "ch:with{{unit = '...'}}",
                    c->name()));
  }
  const UnitConversion conversion = unit_conversion(c->unit(), unit);
  std::vector<double> out(c->values().begin(), c->values().end());
  for (double& v : out) v = conversion.apply(v);
  ChannelInfo info = c->info();
  info.unit = unit;
  push_channel(L, Channel::create(std::move(info), c->time_base(), std::move(out)));
  return 1;
}

// ch:with{name=, unit=, convention=, description=}: the same samples under other metadata.
int channel_with(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  ChannelInfo info = c->info();
  for (const char* key : {"name", "unit", "convention", "description"}) {
    lua_getfield(L, 2, key);
    if (!lua_isnil(L, -1)) {
      const std::string value = luaL_checkstring(L, -1);
      if (std::string_view(key) == "name") {
        info.name = value;
      } else if (std::string_view(key) == "unit") {
        info.unit = value;
      } else if (std::string_view(key) == "convention") {
        info.convention = sign_convention_from_string(value);
      } else {
        info.description = value;
      }
    }
    lua_pop(L, 1);
  }
  push_channel(L, c->with_info(std::move(info)));
  return 1;
}

// ch:map(function(v) ... end [, {name=, unit=}]): a Lua function applied to every sample.
int channel_map(lua_State* L) {
  const ChannelPtr c = check_channel(L, 1);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  std::string name = c->name() + "_mapped";
  std::string unit;
  if (lua_istable(L, 3)) {
    lua_getfield(L, 3, "name");
    if (!lua_isnil(L, -1)) name = luaL_checkstring(L, -1);
    lua_getfield(L, 3, "unit");
    if (!lua_isnil(L, -1)) unit = luaL_checkstring(L, -1);
    lua_pop(L, 2);
  }
  std::vector<double> out(c->size());
  for (std::size_t i = 0; i < c->size(); ++i) {
    lua_pushvalue(L, 2);
    lua_pushnumber(L, (*c)[i]);
    lua_call(L, 1, 1);
    out[i] = lua_isnil(L, -1) ? kNaN : luaL_checknumber(L, -1);
    lua_pop(L, 1);
  }
  push_channel(L, derived(*c, std::move(name), std::move(unit), std::move(out)));
  return 1;
}

int channel_abs(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  std::vector<double> out(c->values().begin(), c->values().end());
  for (double& v : out) v = std::abs(v);
  push_channel(L, derived(*c, "abs(" + c->name() + ")", c->unit(), std::move(out)));
  return 1;
}

enum class Compare { kGt, kGe, kLt, kLe };

// ch:gt(x) and friends: 1 where the comparison holds, 0 where not (also for NaN samples).
template <Compare Op>
int channel_compare(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  const ChannelPtr* other = test_channel(L, 2);
  const double k = other != nullptr ? 0.0 : luaL_checknumber(L, 2);
  if (other != nullptr) require_aligned(*c, **other, "compare");
  std::vector<double> out(c->size());
  for (std::size_t i = 0; i < c->size(); ++i) {
    const double a = (*c)[i];
    const double b = other != nullptr ? (**other)[i] : k;
    bool holds = false;
    switch (Op) {
      case Compare::kGt:
        holds = a > b;
        break;
      case Compare::kGe:
        holds = a >= b;
        break;
      case Compare::kLt:
        holds = a < b;
        break;
      case Compare::kLe:
        holds = a <= b;
        break;
    }
    out[i] = holds ? 1.0 : 0.0;
  }
  push_channel(L, derived(*c, c->name() + "_condition", "", std::move(out)));
  return 1;
}

// ch:between(lo, hi): 1 where lo <= v <= hi.
int channel_between(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  const double lo = luaL_checknumber(L, 2);
  const double hi = luaL_checknumber(L, 3);
  std::vector<double> out(c->size());
  for (std::size_t i = 0; i < c->size(); ++i) {
    out[i] = ((*c)[i] >= lo && (*c)[i] <= hi) ? 1.0 : 0.0;
  }
  push_channel(L, derived(*c, c->name() + "_condition", "", std::move(out)));
  return 1;
}

void set_number(lua_State* L, const char* key, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, key);
}

// The channel at 1 over the window at 2 (all of it when none is given).
MeasureRow measure_in_window(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  const double inf = std::numeric_limits<double>::infinity();
  const TimeWindow w = lua_isnoneornil(L, 2) ? TimeWindow{-inf, inf} : check_window(L, 2);
  return measure_channel(*c, w.from, w.to);
}

// ch:stats([window]): the VBOX Measure row {start, finish, difference, min, max, average, std,
// count, duration} over the finite samples.
int channel_stats(lua_State* L) {
  const MeasureRow s = measure_in_window(L);
  lua_createtable(L, 0, 9);
  set_number(L, "start", s.start);
  set_number(L, "finish", s.end);
  set_number(L, "difference", s.difference);
  set_number(L, "min", s.minimum);
  set_number(L, "max", s.maximum);
  set_number(L, "average", s.average);
  set_number(L, "std", s.sigma);
  lua_pushinteger(L, static_cast<lua_Integer>(s.count));
  lua_setfield(L, -2, "count");
  set_number(L, "duration", s.duration);
  return 1;
}

template <double MeasureRow::*Field>
int channel_stat(lua_State* L) {
  const MeasureRow s = measure_in_window(L);
  const ChannelPtr& c = check_channel(L, 1);
  if (s.count == 0) {
    const TimeBase& time = *c->time_base();
    if (!lua_isnoneornil(L, 2) && !time.empty()) {
      const TimeWindow w = check_window(L, 2);
      std::size_t end = time.lower_index(w.to);
      if (end < time.size() && time[end] == w.to) ++end;
      if (time.lower_index(w.from) >= end) {
        throw OperatorError(fmt::format(
            "no samples of channel '{}' between {} s and {} s; choose a window inside {:.3f} to "
            "{:.3f} s",
            c->name(), w.from, w.to, time.front(), time.back()));
      }
    }
    throw OperatorError(fmt::format(
        "channel '{}' has no finite samples in the window; choose a window with data", c->name()));
  }
  lua_pushnumber(L, s.*Field);
  return 1;
}

int channel_index(lua_State* L) {
  const ChannelPtr& c = check_channel(L, 1);
  if (lua_type(L, 2) == LUA_TNUMBER) {
    lua_Integer i = 0;
    if (!lua_isinteger(L, 2)) return 0;
    i = lua_tointeger(L, 2);
    if (i < 1 || static_cast<std::size_t>(i) > c->size()) return 0;
    lua_pushnumber(L, (*c)[static_cast<std::size_t>(i - 1)]);
    return 1;
  }
  const std::string key = luaL_checkstring(L, 2);
  lua_pushvalue(L, 2);
  if (lua_rawget(L, lua_upvalueindex(1)) != LUA_TNIL) return 1;
  lua_pop(L, 1);
  const TimeBase& time = *c->time_base();
  if (key == "name") {
    lua_pushstring(L, c->name().c_str());
  } else if (key == "unit") {
    lua_pushstring(L, c->unit().c_str());
  } else if (key == "convention") {
    lua_pushstring(L, std::string(to_string(c->convention())).c_str());
  } else if (key == "description") {
    lua_pushstring(L, c->info().description.c_str());
  } else if (key == "original_name") {
    lua_pushstring(L, c->info().original_name.c_str());
  } else if (key == "from") {
    lua_pushnumber(L, time.empty() ? kNaN : time.front());
  } else if (key == "to") {
    lua_pushnumber(L, time.empty() ? kNaN : time.back());
  } else if (key == "duration") {
    lua_pushnumber(L, time.duration());
  } else if (key == "rate") {
    lua_pushnumber(L, time.median_rate_hz());
  } else {
    throw OperatorError(fmt::format(
        "a channel has no field or method '{}'; see docs/lua-api.md for what channels offer", key));
  }
  return 1;
}

int window_tostring(lua_State* L) {
  const TimeWindow w = check_window(L, 1);
  const std::string text = fmt::format("window {:.3f} to {:.3f} s", w.from, w.to);
  lua_pushlstring(L, text.data(), text.size());
  return 1;
}

}  // namespace

void account_channel_bytes(lua_State* L, std::size_t bytes) {
  ScriptHost& h = host(L);
  if (h.lua_bytes + h.channel_bytes + bytes > h.limits.max_memory_bytes) {
    h.memory_exceeded = true;
    throw ScriptError(
        fmt::format("the script exceeded its memory limit of {} MiB; raise it with --max-memory",
                    h.limits.max_memory_bytes >> 20));
  }
}

void push_channel(lua_State* L, ChannelPtr channel, bool counted) {
  const std::size_t bytes = counted ? channel->size() * sizeof(double) : 0;
  account_channel_bytes(L, bytes);
  void* memory = lua_newuserdatauv(L, sizeof(ChannelBox), 0);
  new (memory) ChannelBox{std::move(channel), bytes};
  host(L).channel_bytes += bytes;
  luaL_setmetatable(L, kChannelType);
}

const ChannelPtr* test_channel(lua_State* L, int index) {
  const auto* box = static_cast<const ChannelBox*>(luaL_testudata(L, index, kChannelType));
  return box == nullptr ? nullptr : &box->channel;
}

const ChannelPtr& check_channel(lua_State* L, int index) {
  return static_cast<const ChannelBox*>(luaL_checkudata(L, index, kChannelType))->channel;
}

TimeWindow check_window(lua_State* L, int index) {
  if (const ChannelPtr* c = test_channel(L, index)) {
    const TimeBase& time = *(*c)->time_base();
    if (time.empty()) throw OperatorError("an empty channel has no time range to use as a window");
    return {time.front(), time.back()};
  }
  if (!lua_istable(L, index)) {
    luaL_typeerror(L, index, "window (a table {from = t0, to = t1})");
  }
  TimeWindow w;
  lua_getfield(L, index, "from");
  lua_getfield(L, index, "to");
  if (!lua_isnumber(L, -2) || !lua_isnumber(L, -1)) {
    throw OperatorError(
        "a window needs numbers 'from' and 'to' (seconds); e.g. {from = 5, to = 12}");
  }
  w.from = lua_tonumber(L, -2);
  w.to = lua_tonumber(L, -1);
  lua_pop(L, 2);
  if (!(w.from <= w.to)) {
    throw OperatorError(fmt::format(
        "window from {} s to {} s ends before it starts; swap 'from' and 'to'", w.from, w.to));
  }
  return w;
}

void push_window(lua_State* L, double from, double to) {
  lua_createtable(L, 0, 3);
  set_number(L, "from", from);
  set_number(L, "to", to);
  set_number(L, "duration", to - from);
  luaL_setmetatable(L, kWindowType);
}

ChannelPtr slice(ScriptHost& h, const ChannelPtr& channel, double from, double to) {
  const TimeBase& time = *channel->time_base();
  const std::size_t begin = time.lower_index(from);
  std::size_t end = time.lower_index(to);
  if (end < time.size() && time[end] == to) ++end;
  if (begin >= end) {
    throw OperatorError(fmt::format(
        "no samples of channel '{}' between {} s and {} s; choose a window inside {:.3f} to "
        "{:.3f} s",
        channel->name(), from, to, time.empty() ? 0.0 : time.front(),
        time.empty() ? 0.0 : time.back()));
  }
  const auto key = std::make_tuple(&time, begin, end);
  TimeBasePtr sliced;
  if (const auto it = h.slices.find(key); it != h.slices.end()) sliced = it->second.lock();
  if (!sliced) {
    std::vector<double> seconds(time.seconds().begin() + static_cast<std::ptrdiff_t>(begin),
                                time.seconds().begin() + static_cast<std::ptrdiff_t>(end));
    sliced = TimeBase::create(std::move(seconds), time.utc_start());
    h.slices[key] = sliced;
  }
  std::vector<double> values(channel->values().begin() + static_cast<std::ptrdiff_t>(begin),
                             channel->values().begin() + static_cast<std::ptrdiff_t>(end));
  return Channel::create(channel->info(), std::move(sliced), std::move(values));
}

void open_channel_type(lua_State* L) {
  luaL_newmetatable(L, kChannelType);
  const luaL_Reg meta[] = {
      {"__gc", channel_gc},
      {"__tostring", guarded<channel_tostring>},
      {"__len", guarded<channel_len>},
      {"__add", guarded<channel_arith<Arith::kAdd>>},
      {"__sub", guarded<channel_arith<Arith::kSub>>},
      {"__mul", guarded<channel_arith<Arith::kMul>>},
      {"__div", guarded<channel_arith<Arith::kDiv>>},
      {"__pow", guarded<channel_arith<Arith::kPow>>},
      {"__unm", guarded<channel_unm>},
      {nullptr, nullptr},
  };
  luaL_setfuncs(L, meta, 0);
  lua_pushstring(L, kChannelType);
  lua_setfield(L, -2, "__metatable");
  const luaL_Reg methods[] = {
      {"at", guarded<channel_at>},
      {"values", guarded<channel_values>},
      {"time", guarded<channel_time>},
      {"slice", guarded<channel_slice>},
      {"convert", guarded<channel_convert>},
      {"with", guarded<channel_with>},
      {"map", guarded<channel_map>},
      {"abs", guarded<channel_abs>},
      {"gt", guarded<channel_compare<Compare::kGt>>},
      {"ge", guarded<channel_compare<Compare::kGe>>},
      {"lt", guarded<channel_compare<Compare::kLt>>},
      {"le", guarded<channel_compare<Compare::kLe>>},
      {"between", guarded<channel_between>},
      {"stats", guarded<channel_stats>},
      {"mean", guarded<channel_stat<&MeasureRow::average>>},
      {"min", guarded<channel_stat<&MeasureRow::minimum>>},
      {"max", guarded<channel_stat<&MeasureRow::maximum>>},
      {"std", guarded<channel_stat<&MeasureRow::sigma>>},
      {"first", guarded<channel_stat<&MeasureRow::start>>},
      {"last", guarded<channel_stat<&MeasureRow::end>>},
      {nullptr, nullptr},
  };
  luaL_newlib(L, methods);
  lua_pushcclosure(L, guarded<channel_index>, 1);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);

  luaL_newmetatable(L, kWindowType);
  lua_pushcfunction(L, guarded<window_tostring>);
  lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
}

}  // namespace mathchan::lua
