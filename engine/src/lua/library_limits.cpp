#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "lua/script_host.hpp"

// The count hook never fires inside a C function, and Lua runs finalizers (and the message
// handler of an error a hook raised) with hooks off. So the library functions that can work for
// long on small inputs are wrapped: a check charges their worst case to the instruction budget
// before they run; finalizers are refused; xpcall's handler is skipped for the budget error. A
// wrapper calls the original C function within its own call frame, so the original's messages
// name the function and the script line exactly as before.

namespace mathchan::lua {

namespace {

std::string short_text(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (const char c : text.substr(0, kMax)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f) {
      out += fmt::format("\\x{:02x}", byte);
    } else {
      out += c;
    }
  }
  if (text.size() > kMax) out += "...";
  return out;
}

std::uint64_t budget_left(lua_State* L) {
  const ScriptHost& h = host(L);
  return h.instructions >= h.limits.max_instructions ? 0
                                                     : h.limits.max_instructions - h.instructions;
}

// Charges `steps` to the instruction budget, or refuses the call without doing the work.
void charge(lua_State* L, double steps, const std::string& what, std::string_view advice) {
  ScriptHost& h = host(L);
  const std::uint64_t left = budget_left(L);
  if (steps > static_cast<double>(left)) {
    raise(L,
          fmt::format("{} could take up to {:.3g} steps, more than the {} left of the "
                      "script's instruction budget; {}, or raise the budget with "
                      "--max-instructions",
                      what, steps, left, advice),
          ExitCode::kScript);
  }
  h.instructions += static_cast<std::uint64_t>(steps);
}

constexpr std::size_t kMalformed = std::string_view::npos;

// Lua's match_class: does byte `c` belong to the class "%cl"?
bool in_class(int c, int cl) {
  bool in = false;
  switch (std::tolower(cl)) {
    case 'a':
      in = std::isalpha(c) != 0;
      break;
    case 'c':
      in = std::iscntrl(c) != 0;
      break;
    case 'd':
      in = std::isdigit(c) != 0;
      break;
    case 'g':
      in = std::isgraph(c) != 0;
      break;
    case 'l':
      in = std::islower(c) != 0;
      break;
    case 'p':
      in = std::ispunct(c) != 0;
      break;
    case 's':
      in = std::isspace(c) != 0;
      break;
    case 'u':
      in = std::isupper(c) != 0;
      break;
    case 'w':
      in = std::isalnum(c) != 0;
      break;
    case 'x':
      in = std::isxdigit(c) != 0;
      break;
    default:
      return cl == c;
  }
  return std::isupper(cl) != 0 ? !in : in;
}

// Lua's singlematch for the single-character class `item` ('.', a byte, "%x" or "[set]").
bool matches(int c, std::string_view item) {
  const auto at = [&](std::size_t i) { return static_cast<unsigned char>(item[i]); };
  switch (item.front()) {
    case '.':
      return true;
    case '%':
      return in_class(c, at(1));
    case '[': {
      const std::size_t end = item.size() - 1;  // the closing ']'
      std::size_t i = 0;
      bool sign = true;
      if (at(1) == '^') {
        sign = false;
        i = 1;
      }
      while (++i < end) {
        if (at(i) == '%') {
          ++i;
          if (in_class(c, at(i))) return sign;
        } else if (at(i + 1) == '-' && i + 2 < end) {
          i += 2;
          if (at(i - 2) <= c && c <= at(i)) return sign;
        } else if (at(i) == c) {
          return sign;
        }
      }
      return !sign;
    }
    default:
      return at(0) == c;
  }
}

// Lua's classEnd: the index after the single-character class starting at `i`.
std::size_t class_end(std::string_view pattern, std::size_t i) {
  const char c = pattern[i++];
  if (c == '%') return i < pattern.size() ? i + 1 : kMalformed;
  if (c != '[') return i;
  if (i < pattern.size() && pattern[i] == '^') ++i;
  do {
    if (i >= pattern.size()) return kMalformed;
    if (pattern[i++] == '%' && i < pattern.size()) ++i;
  } while (i < pattern.size() ? pattern[i] != ']' : true);
  return i + 1;
}

// The longest run of bytes of `subject` that all match `item`.
double longest_run(std::string_view subject, std::string_view item) {
  std::size_t best = 0;
  std::size_t run = 0;
  for (const char c : subject) {
    run = matches(static_cast<unsigned char>(c), item) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return static_cast<double>(best);
}

// The most steps Lua's matcher can take for `pattern` over `subject`: every start position,
// times the lengths each quantifier can try (at most the longest run of bytes its class
// matches, plus one), times the scan of each '%b' and back-reference, times the pattern length.
// Finding the runs reads the subject once per quantifier while that stays below `scan_limit`
// bytes; later quantifiers count as able to try every length.
double pattern_work(std::string_view pattern, std::string_view subject, bool plain, bool may_anchor,
                    double scan_limit) {
  const double len = static_cast<double>(subject.size()) + 1.0;
  const double pattern_len = static_cast<double>(pattern.size()) + 1.0;
  if (plain) return len * pattern_len;
  std::size_t i = 0;
  double starts = len;
  if (may_anchor && !pattern.empty() && pattern.front() == '^') {
    starts = 1.0;
    ++i;
  }
  double branches = 1.0;
  double scanned = 0.0;
  while (i < pattern.size()) {
    const char c = pattern[i];
    if (c == '(' || c == ')') {
      ++i;
      continue;
    }
    if (c == '%' && i + 1 < pattern.size()) {
      const char next = pattern[i + 1];
      if (next == 'b' || (next >= '0' && next <= '9')) {  // scans up to the whole subject
        branches *= len;
        i += next == 'b' ? 4 : 2;
        continue;
      }
      if (next == 'f') {
        i += 2;
        if (i < pattern.size()) i = class_end(pattern, i);
        if (i == kMalformed) break;
        continue;
      }
    }
    const std::size_t end = class_end(pattern, i);
    if (end == kMalformed) break;  // the original reports it
    const std::string_view item = pattern.substr(i, end - i);
    i = end;
    if (i >= pattern.size()) break;
    const char q = pattern[i];
    if (q == '?') {
      ++i;
      branches *= 2.0;
    } else if (q == '*' || q == '+' || q == '-') {
      ++i;
      // A quantifier followed only by closing captures succeeds at its first try.
      if (pattern.find_first_not_of(')', i) == std::string_view::npos) continue;
      if (scanned + len <= scan_limit) {
        scanned += len;
        branches *= longest_run(subject, item) + 1.0;
      } else {
        branches *= len;
      }
    }
  }
  return starts * branches * pattern_len + scanned;
}

// find / match / gmatch / gsub (subject, pattern, ...); upvalue 1 is the function's name.
int check_match(lua_State* L) {
  const int n_args = lua_gettop(L);
  const auto is_text = [&](int i) {
    return lua_type(L, i) == LUA_TSTRING || lua_type(L, i) == LUA_TNUMBER;
  };
  if (n_args < 2 || !is_text(1) || !is_text(2)) return n_args;  // the original says what is wrong
  std::size_t n = 0;
  std::size_t m = 0;
  const char* s = lua_tolstring(L, 1, &n);
  const char* p = lua_tolstring(L, 2, &m);
  const std::string_view subject(s, n);
  const std::string_view pattern(p, m);
  const std::string_view name = lua_tostring(L, lua_upvalueindex(2));
  bool plain = pattern.find_first_of("^$*+?.([%-") == std::string_view::npos;
  if (name == "find" && n_args >= 4) plain = plain || lua_toboolean(L, 4) != 0;
  // gmatch takes a leading '^' literally.
  const double work =
      pattern_work(pattern, subject, plain, name != "gmatch", static_cast<double>(budget_left(L)));
  charge(L, work,
         fmt::format("string.{} with the pattern '{}' on a text of {} bytes", name,
                     short_text(pattern), n),
         "use a simpler pattern (fewer '*', '+', '-', '?', '%b' and back-references) or a "
         "shorter text");
  return n_args;
}

// rep(s, n [, sep]): many copies of an empty text and an empty separator loop without
// allocating anything, so the memory limit never stops them.
int check_rep(lua_State* L) {
  const int n_args = lua_gettop(L);
  int is_count = 0;
  const lua_Integer count = lua_tointegerx(L, 2, &is_count);
  if (is_count == 0 || count <= 1 || lua_type(L, 1) != LUA_TSTRING) return n_args;
  if (lua_rawlen(L, 1) > 0) return n_args;
  if (n_args >= 3 && (lua_type(L, 3) != LUA_TSTRING || lua_rawlen(L, 3) > 0)) return n_args;
  lua_settop(L, 1);
  lua_pushinteger(L, 1);
  return 2;
}

// table.move(a1, f, e, t [, a2]) loops over e - f + 1 indices, which need not hold anything.
int check_move(lua_State* L) {
  const int n_args = lua_gettop(L);
  int is_first = 0;
  int is_last = 0;
  const lua_Integer first = lua_tointegerx(L, 2, &is_first);
  const lua_Integer last = lua_tointegerx(L, 3, &is_last);
  if (is_first != 0 && is_last != 0 && last >= first) {
    const double count = static_cast<double>(last) - static_cast<double>(first) + 1.0;
    charge(L, count, fmt::format("table.move of {:.0f} elements", count), "move fewer elements");
  }
  return n_args;
}

// setmetatable(t, mt): Lua runs a finalizer with the count hook off, so one that loops would
// hang the garbage collector or the end of the run.
int check_setmetatable(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    if (lua_rawget(L, 2) != LUA_TNIL) {
      raise(L,
            "finalizers ('__gc' in a metatable) are not available to scripts; release "
            "resources explicitly or with a to-be-closed variable ('local x <close> = ...')",
            ExitCode::kScript);
    }
    lua_pop(L, 1);
  }
  return lua_gettop(L);
}

// The message handler of xpcall runs before the error unwinds. After the budget error, which
// the count hook raises, hooks are still off at that point: a handler that loops would never be
// stopped, so it is skipped and the error passes unchanged.
int budget_aware_handler(lua_State* L) {
  if (host(L).instructions_exceeded) return 1;
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

// xpcall(f, handler, ...)
int check_xpcall(lua_State* L) {
  if (lua_type(L, 2) == LUA_TFUNCTION) {
    lua_pushvalue(L, 2);
    lua_pushcclosure(L, budget_aware_handler, 1);
    lua_replace(L, 2);
  }
  return lua_gettop(L);
}

// Upvalue 1: the original C function (which uses no upvalues); upvalue 2: its name.
template <lua_CFunction Check>
int bounded(lua_State* L) {
  const int results = Check(L);
  lua_settop(L, results);
  return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

void wrap(lua_State* L, const char* library, const char* name, lua_CFunction wrapper) {
  lua_getglobal(L, library);
  lua_getfield(L, -1, name);
  lua_pushstring(L, name);
  lua_pushcclosure(L, wrapper, 2);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

}  // namespace

void limit_library_functions(lua_State* L) {
  for (const char* name : {"find", "match", "gmatch", "gsub"}) {
    wrap(L, LUA_STRLIBNAME, name, bounded<check_match>);
  }
  wrap(L, LUA_STRLIBNAME, "rep", bounded<check_rep>);
  wrap(L, LUA_TABLIBNAME, "move", bounded<check_move>);
  wrap(L, LUA_GNAME, "setmetatable", bounded<check_setmetatable>);
  wrap(L, LUA_GNAME, "xpcall", bounded<check_xpcall>);
}

}  // namespace mathchan::lua
