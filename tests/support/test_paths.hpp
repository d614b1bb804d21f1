#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace mathchan::test {

/// The shared/ folder beside the checkout (real logs, reference numbers), when present.
[[nodiscard]] std::optional<std::string> shared_dir();
/// The checkout's own root folder.
[[nodiscard]] std::string source_dir();
/// Folder where the build puts the plugin modules (mathchan-<group>.so).
[[nodiscard]] std::string plugin_build_dir();
/// A fresh, empty temporary folder for one test.
[[nodiscard]] std::string make_temp_dir();
/// The case named `name` from shared/reference/numerics.json, or nullopt if the file is absent.
/// Throws when the file is present but has no such case, so a renamed case fails loudly.
[[nodiscard]] std::optional<nlohmann::json> numerics_case(const std::string& name);
/// The top-level numerics.json object (signal t and x), or nullopt if absent.
[[nodiscard]] std::optional<nlohmann::json> numerics();

}  // namespace mathchan::test

/// Skips the current test, saying why, when shared/ is not beside the checkout.
#define MATHCHAN_REQUIRE_SHARED(value)                                                      \
  if (!(value)) {                                                                           \
    GTEST_SKIP() << "shared/ (real logs and reference numbers) is not beside the checkout"; \
  }
