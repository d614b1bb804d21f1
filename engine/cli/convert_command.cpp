#include <memory>
#include <ostream>

#include <fmt/format.h>

#include "command.hpp"
#include "commands.hpp"
#include "diagnostics.hpp"
#include "mathchan/log_io.hpp"

namespace mathchan::cli {

Command convert_command() {
  return {"convert", "Convert a log between .vbo and .csv (format from the extension)",
          [](CLI::App& app, Context& context) -> Action {
            auto input = std::make_shared<std::string>();
            auto output = std::make_shared<std::string>();
            auto no_units = std::make_shared<bool>(false);
            app.add_option("IN", *input, "Log to read (.vbo, .csv)")->required();
            app.add_option("OUT", *output, "File to write (.vbo, .csv); never one of the inputs")
                ->required();
            app.add_flag("--no-unit-row", *no_units, "CSV output: no second row with the units");
            return [input, output, no_units, &context]() {
              const Dataset dataset = read_input_log(context, *input);
              WriteOptions options;
              options.csv_unit_row = !*no_units;
              options.inputs = {*input};
              if (!context.quiet) {
                for (const auto& w : dataset.metadata().warnings) {
                  context.err << labelled_message("warning", w);
                }
              }
              write_output(
                  context, *output,
                  fmt::format(
                      "log, {}, {}", count_text(dataset.size(), "channel"),
                      count_text(dataset.empty() ? 0 : dataset.channels()[0]->size(), "sample")),
                  [&] { write_log(dataset, *output, options); });
              return 0;
            };
          }};
}

}  // namespace mathchan::cli
