#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

/// Why one item of a batch could not be processed; the other items go on.
struct BatchError {
  int exit_code = 0;    ///< the error's ExitCode
  std::string message;  ///< the error's text
};

/// One entry per item, in input order: nullopt when the item was processed.
using BatchErrors = std::vector<std::optional<BatchError>>;

/// Runs `work(i)` for every item on `--jobs` threads (job_count; 0 = every core), with a
/// progress bar on `context.err` only when stderr is a terminal and `--quiet` is off; `labels`
/// name the items (file names) in the bar. With -v, notes how long each item took; `work`'s own
/// notes are written above the bar. An exception escaping `work(i)` becomes item i's
/// error and the other items still run. The caller keeps results by index, so nothing it prints
/// depends on the scheduling.
[[nodiscard]] BatchErrors run_batch(const Context& context, const std::vector<std::string>& labels,
                                    unsigned jobs, const std::function<void(std::size_t)>& work);

/// `base` (the command line's read options) for reading a log inside run_batch's `work`: the
/// reader's threads as reader_threads() gives them for that batch; base's outside a batch.
[[nodiscard]] ReadOptions batch_read_options(const ReadOptions& base);

/// Prints each error as "mathchan: error: FILE: message" in input order (the file is not
/// repeated when the message names it already), laid out by labelled_message().
void print_batch_errors(std::ostream& err, const std::vector<std::string>& labels,
                        const BatchErrors& errors);

/// Prints "mathchan: warning: FILE: warning" for each warning about one log (the file is not
/// repeated when the warning names it already), unless --quiet.
void print_log_warnings(const Context& context, const std::string& file,
                        const std::vector<std::string>& warnings);

/// The first line of an error's message, for a summary table.
[[nodiscard]] std::string first_line(const std::string& message);

/// A batch's exit code: the code of the first item (in input order) that failed with an error,
/// otherwise 1 when a check failed, otherwise 0.
[[nodiscard]] int batch_exit_code(const BatchErrors& errors, bool any_check_failed);

/// How many runs of a batch passed, failed a check or stopped with an error.
struct BatchCounts {
  std::size_t passed = 0;
  std::size_t failed = 0;
  std::size_t errors = 0;
};

/// `{"runs", "passed", "failed", "errors", "verdict"}`; the verdict is "error" when a run
/// errored, else "fail" when a check failed, else "pass".
[[nodiscard]] nlohmann::json batch_summary_json(const BatchCounts& counts);

/// `{"exit_code", "message"}` of one error.
[[nodiscard]] nlohmann::json batch_error_json(const BatchError& error);

/// Adds `--jobs N` (logs processed at once, 0 or absent = every core).
void add_jobs_option(CLI::App& app, unsigned& jobs);

/// Adds `-c, --channel-file FILE.ch`, repeatable, one file per flag.
CLI::Option* add_channel_file_option(CLI::App& app, std::vector<std::string>& files,
                                     const std::string& description);

}  // namespace mathchan::cli
