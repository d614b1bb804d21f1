#pragma once

#include <string_view>

// The report's scripts and styles, embedded into the binary at build time
// (engine/report/embed_assets.cmake), so a report opens offline.
namespace mathchan::report_assets {

std::string_view uplot_js() noexcept;
std::string_view uplot_css() noexcept;
std::string_view report_js() noexcept;
std::string_view report_css() noexcept;

}  // namespace mathchan::report_assets
