// The composition root: makes the Registry, registers the built-in operator groups, loads plugin
// folders and dispatches the sub-command.
#include <cctype>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "command.hpp"
#include "diagnostics.hpp"
#include "mathchan/error.hpp"
#include "mathchan/plugin.hpp"
#include "mathchan/version.hpp"
#include "read_options.hpp"
#include "signal/register_signal.hpp"
#include "vehicle/register_vehicle.hpp"

namespace {

using mathchan::ExitCode;

void register_builtins(mathchan::Registry& registry) {
  mathchan::register_signal(registry);
  mathchan::register_vehicle(registry);
}

std::vector<std::string> plugin_path_from_environment() {
  std::vector<std::string> folders;
  const char* value = std::getenv("MATHCHAN_PLUGIN_PATH");
  if (value == nullptr) return folders;
  std::stringstream stream(value);
  std::string folder;
  while (std::getline(stream, folder, ':')) {
    if (!folder.empty()) folders.push_back(folder);
  }
  return folders;
}

// CLI11's message in the form of the other errors: lower case, then where to read the usage.
std::string parse_error_message(const CLI::App& app, const CLI::ParseError& e) {
  std::string message = e.what();
  if (!message.empty()) {
    message[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(message[0])));
  }
  std::string help = "mathchan --help";
  for (const CLI::App* sub : app.get_subcommands())
    help = "mathchan " + sub->get_name() + " --help";
  return fmt::format("{}; '{}' lists the options", message, help);
}

int run(int argc, char** argv) {
  mathchan::Registry registry;
  mathchan::cli::Context context{registry, std::cout, std::cerr, false, false, {}};

  CLI::App app{
      fmt::format("mathchan {}: maths channels, operators and test workflows for "
                  "vehicle GPS/IMU logs",
                  mathchan::version())};
  app.name("mathchan");
  app.set_version_flag("--version", std::string(mathchan::version()));
  app.require_subcommand(1);
  app.fallthrough();
  std::vector<std::string> plugin_dirs;
  app.add_option("--plugin-dir", plugin_dirs, "Load operator plugins (*.so) from this folder")
      ->type_name("DIR");
  app.add_flag("-q,--quiet", context.quiet, "Print only results and errors");
  app.add_flag("-v,--verbose", context.verbose,
               "Say on stderr what was read, computed and written, and how long it took");
  mathchan::cli::ReadSettings read;
  mathchan::cli::add_read_options(app, read);
  app.footer("Run 'mathchan COMMAND --help' for a command's options. Exit codes: docs/cli.md.");

  std::vector<std::pair<CLI::App*, mathchan::cli::Action>> actions;
  for (auto& command : mathchan::cli::all_commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    actions.emplace_back(sub, command.define(*sub, context));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << mathchan::cli::labelled_message("error", parse_error_message(app, e));
    return static_cast<int>(ExitCode::kUsage);
  }

  context.read_options = mathchan::cli::read_options_from(read);
  register_builtins(registry);
  std::vector<std::string> folders = plugin_dirs;
  for (auto& folder : plugin_path_from_environment()) folders.push_back(std::move(folder));
  for (const auto& folder : folders) {
    const std::size_t before = registry.names().size();
    const mathchan::cli::Stopwatch watch;
    for (const auto& warning : mathchan::load_plugin_directory(folder, registry)) {
      std::cerr << mathchan::cli::labelled_message("warning", warning);
    }
    mathchan::cli::note(context, fmt::format("plugin folder '{}': {} in {:.3f} s", folder,
                                             mathchan::cli::count_text(
                                                 registry.names().size() - before, "operator"),
                                             watch.seconds()));
  }

  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    const mathchan::cli::Stopwatch watch;
    const int code = action();
    mathchan::cli::note(context, fmt::format("{} finished in {:.3f} s with exit code {}",
                                             sub->get_name(), watch.seconds(), code));
    return code;
  }
  return static_cast<int>(ExitCode::kUsage);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const mathchan::Error& e) {
    std::cerr << mathchan::cli::labelled_message("error", e.what());
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    std::cerr << mathchan::cli::labelled_message(
        "internal error",
        fmt::format("{}\nplease report this with the command line and input that caused it",
                    e.what()));
    return static_cast<int>(ExitCode::kInternal);
  }
}
