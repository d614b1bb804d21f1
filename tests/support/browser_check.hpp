#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace mathchan::test {

/// Opens `report` in headless Chromium (driven through the DevTools protocol by
/// tests/browser/check_report.cjs) and returns what it saw: consoleErrors, pageErrors, requests,
/// canvases, inkedPixels, logs (plots, window, source, measure per log), verdicts, checkResults,
/// hashes, text; with `from` < `to` also `selected` (the Measure table after selecting that
/// window in the first log). Writes a screenshot to `screenshot`. Throws std::runtime_error with
/// the browser's output when the page cannot be driven.
[[nodiscard]] nlohmann::json check_report_in_browser(const std::string& report,
                                                     const std::string& screenshot,
                                                     double from = 0.0, double to = 0.0);

}  // namespace mathchan::test
