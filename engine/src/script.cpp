#include "mathchan/script.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "lua/script_host.hpp"

namespace mathchan {

std::string_view to_string(ScriptParamType type) noexcept {
  switch (type) {
    case ScriptParamType::kNumber:
      return "number";
    case ScriptParamType::kString:
      return "string";
    case ScriptParamType::kBoolean:
      return "boolean";
    case ScriptParamType::kInput:
      return "input";
    case ScriptParamType::kOutput:
      return "output";
  }
  return "number";
}

double ScriptCheck::margin() const noexcept {
  if (comparison == "<=" || comparison == "<") return limit - value;
  if (comparison == ">=" || comparison == ">") return value - limit;
  return std::nan("");
}

bool ScriptReport::passed() const noexcept {
  for (const auto& check : checks) {
    if (!check.pass) return false;
  }
  return true;
}

namespace lua {

ScriptHost& host(lua_State* L) { return **static_cast<ScriptHost**>(lua_getextraspace(L)); }

void raise(lua_State* L, const std::string& message, ExitCode code) {
  luaL_where(L, 1);
  lua_pushlstring(L, message.data(), message.size());
  lua_concat(L, 2);
  ScriptHost& h = host(L);
  h.pending_message = lua_tostring(L, -1);
  h.pending_code = code;
  lua_error(L);
  std::abort();  // lua_error does not return
}

}  // namespace lua

namespace {

using lua::ScriptHost;

constexpr int kHookStep = 1000;

// The memory limit: Lua's heap plus the channels the script made.
void* limited_alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* h = static_cast<ScriptHost*>(ud);
  const std::size_t old = ptr == nullptr ? 0 : osize;
  if (nsize == 0) {
    std::free(ptr);
    h->lua_bytes -= std::min(h->lua_bytes, old);
    return nullptr;
  }
  if (nsize > old && h->lua_bytes + h->channel_bytes + (nsize - old) > h->limits.max_memory_bytes) {
    h->memory_exceeded = true;
    return nullptr;
  }
  void* out = std::realloc(ptr, nsize);
  if (out == nullptr) return nullptr;
  h->lua_bytes = h->lua_bytes - old + nsize;
  return out;
}

// The instruction budget. Once spent, the hook fires on every instruction so that a script
// catching the error with pcall is stopped at its next instruction outside the pcall.
void count_hook(lua_State* L, lua_Debug* /*unused*/) {
  ScriptHost& h = lua::host(L);
  h.instructions += h.instructions_exceeded ? 1 : kHookStep;
  if (h.instructions > h.limits.max_instructions) {
    if (!h.instructions_exceeded) {
      h.instructions_exceeded = true;
      lua_sethook(L, count_hook, LUA_MASKCOUNT, 1);
    }
    luaL_where(L, 0);
    lua_pushfstring(L,
                    "the script exceeded its instruction budget of %I instructions (an endless "
                    "loop?); raise it with --max-instructions",
                    static_cast<lua_Integer>(h.limits.max_instructions));
    lua_concat(L, 2);
    lua_error(L);
  }
}

// Adds a traceback to string errors; other error objects pass unchanged.
int message_handler(lua_State* L) {
  if (lua_type(L, 1) != LUA_TSTRING) return 1;
  luaL_traceback(L, L, lua_tostring(L, 1), 1);
  return 1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError::CannotOpen(path, "no such file or not readable");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string header_of(const std::string& source) {
  std::istringstream in(source);
  std::string line;
  std::string header;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first && line.starts_with("#")) {
      first = false;
      continue;
    }
    first = false;
    if (!line.starts_with("--")) break;
    std::string text = line.substr(2);
    if (text.starts_with(" ")) text.erase(0, 1);
    header += text + "\n";
  }
  return header;
}

// Opens only the libraries a shared script may use and removes what reaches outside.
void open_sandbox(lua_State* L) {
  luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_TABLIBNAME, luaopen_table, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_STRLIBNAME, luaopen_string, 1);
  lua_pushnil(L);
  lua_setfield(L, -2, "dump");
  lua_pop(L, 1);
  luaL_requiref(L, LUA_MATHLIBNAME, luaopen_math, 1);
  lua_pop(L, 1);
  luaL_requiref(L, LUA_UTF8LIBNAME, luaopen_utf8, 1);
  lua_pop(L, 1);
  for (const char* name : {"dofile", "loadfile", "load", "require", "collectgarbage"}) {
    lua_pushnil(L);
    lua_setglobal(L, name);
  }
}

class Sandbox {
 public:
  Sandbox(ScriptHost& h) : host_(h) {
    L_ = lua_newstate(limited_alloc, &host_);
    if (L_ == nullptr) throw ScriptError("cannot create the Lua state: out of memory");
    *static_cast<ScriptHost**>(lua_getextraspace(L_)) = &host_;
    lua_sethook(L_, count_hook, LUA_MASKCOUNT, kHookStep);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;
  ~Sandbox() { lua_close(L_); }

  // Loads and runs the script; returns normally when it finished or stopped after declaring
  // its parameters, throws otherwise.
  void run(const std::string& source) {
    lua_State* L = L_;
    lua_pushcfunction(L, message_handler);
    const int handler = lua_gettop(L);
    const int setup = lua_cpcall_setup();
    if (setup != LUA_OK) fail(setup);
    std::string text = source;
    if (text.starts_with("#")) text.replace(0, text.find('\n'), "");  // keep line numbers
    const std::string chunk = "@" + host_.info.chunk_name;
    const int loaded = luaL_loadbufferx(L, text.data(), text.size(), chunk.c_str(), "t");
    if (loaded != LUA_OK) {
      std::string message = lua_tostring(L, -1);
      // Lua itself runs a binary chunk behind a "#" line, so that is refused the same way.
      if (message.find("binary chunk") != std::string::npos ||
          (text.starts_with("\n" LUA_SIGNATURE) && source.starts_with("#"))) {
        throw ScriptError(fmt::format(
            "{}: precompiled (binary) chunks are refused; share the script as Lua source text",
            host_.info.chunk_name));
      }
      if (loaded == LUA_ERRMEM) fail(loaded);
      throw ScriptError(message + "; fix the syntax and run again");
    }
    const int status = lua_pcall(L, 0, 0, handler);
    if (status == LUA_OK) return;
    if (lua::is_stop_after_params(L, -1)) return;
    fail(status);
  }

 private:
  static int setup_libraries(lua_State* L) {
    open_sandbox(L);
    lua::limit_library_functions(L);
    lua::open_mathchan_module(L);
    return 0;
  }

  int lua_cpcall_setup() {
    lua_pushcfunction(L_, setup_libraries);
    return lua_pcall(L_, 0, 0, 0);
  }

  [[noreturn]] void fail(int status) {
    if (status == LUA_ERRMEM ||
        (host_.memory_exceeded && status != LUA_OK && lua_type(L_, -1) == LUA_TSTRING &&
         std::string(lua_tostring(L_, -1)) == "not enough memory")) {
      throw ScriptError(fmt::format(
          "{}: the script exceeded its memory limit of {} MiB (a runaway table or string?); "
          "raise it with --max-memory",
          host_.info.chunk_name, host_.limits.max_memory_bytes >> 20));
    }
    std::string message = lua_type(L_, -1) == LUA_TSTRING
                              ? std::string(lua_tostring(L_, -1))
                              : fmt::format("{}: the script raised a {} value as its error",
                                            host_.info.chunk_name, luaL_typename(L_, -1));
    const std::string& pending = host_.pending_message;
    if (!pending.empty() && message.starts_with(pending)) {
      if (host_.pending_code == ExitCode::kUsage) throw UsageError(pending);
      throw Error(message, host_.pending_code);
    }
    throw ScriptError(message);
  }

  ScriptHost& host_;
  lua_State* L_ = nullptr;
};

void prepare(ScriptHost& h, const std::string& path) {
  h.info.path = path;
  h.info.chunk_name = "scripts/" + std::filesystem::path(path).filename().string();
  h.report.script = path;
}

}  // namespace

ScriptInfo describe_script(const std::string& path, const Registry& registry,
                           const ScriptLimits& limits) {
  const std::string source = read_text(path);
  ScriptHost h(registry);
  h.limits = limits;
  prepare(h, path);
  h.info.header = header_of(source);
  {
    Sandbox sandbox(h);
    sandbox.run(source);
  }
  return h.info;
}

ScriptReport run_script(const std::string& path, const Registry& registry,
                        const ScriptOptions& options) {
  const std::string source = read_text(path);
  ScriptHost h(registry);
  h.limits = options.limits;
  h.options = &options;
  prepare(h, path);
  h.info.header = header_of(source);
  h.report.inputs = options.logs;
  h.input_paths = options.logs;
  h.input_paths.push_back(path);
  for (const auto& log : options.logs) {
    std::error_code ec;
    auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(log), ec);
    h.readable.push_back(ec ? std::filesystem::absolute(log).lexically_normal() : p);
  }
  {
    Sandbox sandbox(h);
    sandbox.run(source);
  }
  if (!options.set.empty() && !h.params_declared) {
    throw UsageError(fmt::format("script '{}' declares no parameters, so --set '{}' cannot be used",
                                 h.info.chunk_name, options.set.begin()->first));
  }
  return std::move(h.report);
}

}  // namespace mathchan
