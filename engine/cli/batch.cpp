#include "batch.hpp"

#include <exception>
#include <ostream>

#include <fmt/format.h>

#include "diagnostics.hpp"
#include "mathchan/error.hpp"
#include "parallel.hpp"
#include "terminal.hpp"

namespace mathchan::cli {

namespace {

// The reader threads of the batch whose work runs on this thread (0: the reader's default).
thread_local unsigned t_reader_threads = 0;

}  // namespace

ReadOptions batch_read_options(const ReadOptions& base) {
  ReadOptions options = base;
  options.threads = t_reader_threads;
  return options;
}

BatchErrors run_batch(const Context& context, const std::vector<std::string>& labels, unsigned jobs,
                      const std::function<void(std::size_t)>& work) {
  BatchErrors errors(labels.size());
  ProgressBar progress(context.err, labels.size(), stderr_is_terminal() && !context.quiet);
  const unsigned threads = job_count(jobs);
  const unsigned readers = reader_threads(threads, labels.size());
  for_each_index(labels.size(), threads, [&](std::size_t i) {
    const unsigned outside = t_reader_threads;
    t_reader_threads = readers;
    struct Restore {
      unsigned value;
      ~Restore() { t_reader_threads = value; }
    } restore{outside};
    const NotesAbove notes(progress);
    const Stopwatch watch;
    try {
      work(i);
    } catch (const Error& e) {
      errors[i] = BatchError{static_cast<int>(e.exit_code()), e.what()};
    } catch (const std::exception& e) {
      errors[i] = BatchError{static_cast<int>(ExitCode::kInternal),
                             fmt::format("internal error: {}; please report it", e.what())};
    }
    note(context, fmt::format("{}: {} in {:.3f} s", labels[i], errors[i] ? "failed" : "done",
                              watch.seconds()));
    progress.advance(labels[i]);
  });
  progress.finish();
  return errors;
}

void print_batch_errors(std::ostream& err, const std::vector<std::string>& labels,
                        const BatchErrors& errors) {
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (!errors[i]) continue;
    const std::string& message = errors[i]->message;
    err << labelled_message("error", message.find(labels[i]) == std::string::npos
                                         ? fmt::format("{}: {}", labels[i], message)
                                         : message);
  }
}

void print_log_warnings(const Context& context, const std::string& file,
                        const std::vector<std::string>& warnings) {
  if (context.quiet) return;
  for (const auto& warning : warnings) {
    context.err << labelled_message("warning", warning.find(file) == std::string::npos
                                                   ? fmt::format("{}: {}", file, warning)
                                                   : warning);
  }
}

std::string first_line(const std::string& message) { return message.substr(0, message.find('\n')); }

int batch_exit_code(const BatchErrors& errors, bool any_check_failed) {
  for (const auto& error : errors) {
    if (error) return error->exit_code;
  }
  return static_cast<int>(any_check_failed ? ExitCode::kCheckFailed : ExitCode::kOk);
}

nlohmann::json batch_summary_json(const BatchCounts& counts) {
  const char* verdict = counts.errors > 0 ? "error" : counts.failed > 0 ? "fail" : "pass";
  return {{"runs", counts.passed + counts.failed + counts.errors},
          {"passed", counts.passed},
          {"failed", counts.failed},
          {"errors", counts.errors},
          {"verdict", verdict}};
}

nlohmann::json batch_error_json(const BatchError& error) {
  return {{"exit_code", error.exit_code}, {"message", error.message}};
}

void add_jobs_option(CLI::App& app, unsigned& jobs) {
  app.add_option("--jobs", jobs, "Logs processed at once (default: every core)")->type_name("N");
}

CLI::Option* add_channel_file_option(CLI::App& app, std::vector<std::string>& files,
                                     const std::string& description) {
  return app.add_option("-c,--channel-file", files, description)
      ->type_name("FILE.ch")
      ->allow_extra_args(false);
}

}  // namespace mathchan::cli
