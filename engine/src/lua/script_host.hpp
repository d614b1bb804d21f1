#pragma once

// Internal to the engine: the state one script run shares with its Lua C functions.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <lua.hpp>

#include "mathchan/error.hpp"
#include "mathchan/registry.hpp"
#include "mathchan/script.hpp"

namespace mathchan::lua {

/// Everything a Lua C function of one run may reach. Lives longer than its lua_State.
struct ScriptHost {
  const Registry& registry;
  ScriptLimits limits;
  const ScriptOptions* options = nullptr;  ///< null while only describing the script
  ScriptInfo info;
  ScriptReport report;
  bool params_declared = false;

  std::vector<std::filesystem::path> readable;  ///< canonical paths named on the command line
  std::vector<std::filesystem::path> writable;
  std::vector<std::string> input_paths;  ///< never overwritten by a script's output

  std::uint64_t instructions = 0;
  bool instructions_exceeded = false;
  std::size_t lua_bytes = 0;      ///< Lua heap
  std::size_t channel_bytes = 0;  ///< samples of channels the script made
  bool memory_exceeded = false;

  /// The last error an engine call raised inside the script, to keep its exit code.
  std::string pending_message;
  ExitCode pending_code = ExitCode::kScript;

  /// Slices of one time base over one index range share one TimeBase, so slices of aligned
  /// channels stay aligned.
  std::map<std::tuple<const TimeBase*, std::size_t, std::size_t>, std::weak_ptr<const TimeBase>>
      slices;

  explicit ScriptHost(const Registry& r) : registry(r) {}
};

/// The host stored in the state's extra space.
[[nodiscard]] ScriptHost& host(lua_State* L);

/// Raises a Lua error "chunk:line: message" and remembers `code` for the caller of run_script.
[[noreturn]] void raise(lua_State* L, const std::string& message, ExitCode code);

/// The one guard every C function goes through: an std::exception thrown by `Fn` becomes a Lua
/// error raised after the catch block (Lua's own errors pass through untouched).
template <lua_CFunction Fn>
int guarded(lua_State* L) {
  std::string message;
  ExitCode code = ExitCode::kScript;
  try {
    return Fn(L);
  } catch (const Error& e) {
    message = e.what();
    code = e.exit_code();
  } catch (const std::exception& e) {
    message = e.what();
  }
  raise(L, message, code);
}

/// Counts `bytes` of channel samples against the memory limit; throws ScriptError when over.
void account_channel_bytes(lua_State* L, std::size_t bytes);

/// Registers the Channel metatable and its methods.
void open_channel_type(lua_State* L);
/// Pushes a channel as userdata; a channel the script made (`counted`) counts against the memory
/// limit (ScriptError when over), one read from a log does not.
void push_channel(lua_State* L, ChannelPtr channel, bool counted = true);
/// The channel at `index`, or a Lua argument error.
[[nodiscard]] const ChannelPtr& check_channel(lua_State* L, int index);
/// The channel at `index`, or null when it is not a channel.
[[nodiscard]] const ChannelPtr* test_channel(lua_State* L, int index);

/// A time window read from a table {from=, to=} (or a channel: its own time range).
struct TimeWindow {
  double from = 0.0;
  double to = 0.0;
};
[[nodiscard]] TimeWindow check_window(lua_State* L, int index);
/// Pushes a window table {from=, to=, duration=} with the Window metatable.
void push_window(lua_State* L, double from, double to);
/// The samples of `channel` with from <= t <= to, on a time base shared by equal slices.
[[nodiscard]] ChannelPtr slice(ScriptHost& host, const ChannelPtr& channel, double from, double to);

/// Wraps the library functions that can run long inside C (pattern matching, string.rep,
/// table.move) so their worst-case work counts against the instruction budget, makes
/// setmetatable refuse finalizers and xpcall skip its handler for the budget error (Lua runs
/// both with the count hook off).
void limit_library_functions(lua_State* L);

/// Opens the `mathchan` module (as a global table).
void open_mathchan_module(lua_State* L);

/// True when the error object at `index` is the marker mathchan.params raises to stop a script
/// that is only being described.
[[nodiscard]] bool is_stop_after_params(lua_State* L, int index);

/// Nil, a number, a boolean (0/1) or a text as a ParamValue; throws on other types.
[[nodiscard]] ParamValue to_param_value(lua_State* L, int index, const std::string& what);

}  // namespace mathchan::lua
