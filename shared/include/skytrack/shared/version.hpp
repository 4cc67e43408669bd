#pragma once
#include <string_view>

namespace skytrack {
// "skytrack 0.1.0 (git abc1234)": printed by every program's --version and logged at start-up.
[[nodiscard]] std::string_view version_string();
}  // namespace skytrack
