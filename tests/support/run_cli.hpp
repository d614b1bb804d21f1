#pragma once

#include <string>
#include <vector>

namespace mathchan::test {

/// What one run of the real mathchan executable produced.
struct CliResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs the built mathchan binary with `args` (no shell), optional environment additions
/// ("NAME=value") and standard input closed.
[[nodiscard]] CliResult run_cli(const std::vector<std::string>& args,
                                const std::vector<std::string>& env = {});

/// Runs any program (absolute path) the same way.
[[nodiscard]] CliResult run_program(const std::string& program,
                                    const std::vector<std::string>& args,
                                    const std::vector<std::string>& env = {});

/// Runs mathchan with stderr on a pseudo-terminal (and stdout too when `stdout_on_terminal`),
/// as a user at a terminal would. What the terminal showed is in `err` (newlines as "\r\n");
/// `out` holds stdout when it is not on the terminal.
/// The terminal is `columns` wide (0: the terminal does not say).
[[nodiscard]] CliResult run_cli_on_terminal(const std::vector<std::string>& args,
                                            bool stdout_on_terminal,
                                            const std::vector<std::string>& env = {},
                                            unsigned short columns = 0);

/// Path of the built mathchan binary.
[[nodiscard]] std::string cli_path();

}  // namespace mathchan::test
