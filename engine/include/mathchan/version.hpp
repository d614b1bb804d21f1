#pragma once

#include <string_view>

#include "mathchan/export.hpp"

namespace mathchan {

/// "MAJOR.MINOR.PATCH" of this build.
[[nodiscard]] MATHCHAN_API std::string_view version() noexcept;

}  // namespace mathchan
