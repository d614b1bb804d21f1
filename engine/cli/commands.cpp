#include "commands.hpp"

namespace mathchan::cli {

namespace {

// Every command's help names the options mathchan takes before or after COMMAND.
Command with_global_options_footer(Command command) {
  auto define = std::move(command.define);
  command.define = [define = std::move(define)](CLI::App& app, Context& context) {
    Action action = define(app, context);
    const std::string own = app.get_footer();
    app.footer((own.empty() ? "" : own + "\n") +
               "Before or after COMMAND: -q, --quiet (only results and errors), -v, --verbose "
               "(also how long each log took), --plugin-dir DIR. Colour only on a terminal, "
               "never with NO_COLOR set.");
    return action;
  };
  return command;
}

}  // namespace

std::vector<Command> all_commands() {
  std::vector<Command> commands{
      operators_command(), run_command(),  info_command(),   convert_command(), simulate_command(),
      measure_command(),   plot_command(), report_command(), eval_command(),    graph_command(),
  };
  for (auto& command : commands) command = with_global_options_footer(std::move(command));
  return commands;
}

}  // namespace mathchan::cli
