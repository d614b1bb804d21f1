#include "support/browser_check.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "support/run_cli.hpp"

namespace mathchan::test {

nlohmann::json check_report_in_browser(const std::string& report, const std::string& screenshot,
                                       double from, double to) {
  std::vector<std::string> args{MATHCHAN_SOURCE_DIR "/tests/browser/check_report.cjs", report,
                                screenshot};
  if (from < to) {
    args.push_back(fmt::format("{}", from));
    args.push_back(fmt::format("{}", to));
  }
  const auto r =
      run_program(MATHCHAN_NODE, args,
                  {"MATHCHAN_NODE_MODULES=" MATHCHAN_SOURCE_DIR "/engine/report/node_modules",
                   "MATHCHAN_CHROMIUM=" MATHCHAN_CHROMIUM});
  if (r.exit_code != 0) {
    throw std::runtime_error("the browser check failed (exit " + std::to_string(r.exit_code) +
                             "): " + r.err);
  }
  return nlohmann::json::parse(r.out);
}

}  // namespace mathchan::test
