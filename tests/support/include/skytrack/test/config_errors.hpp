#pragma once
// A check for the one config mechanism's refusals (config::ConfigErrors, "file:line: field: why" each):
// the test names the errors, or parts of them, it expects in the text the user is shown.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "skytrack/shared/config.hpp"

namespace skytrack::test {

// `loaded` was refused, and its error text holds each of `wanted`.
template <typename T>
[[nodiscard]] ::testing::AssertionResult refused_naming(const expected<T, config::ConfigErrors>& loaded,
                                                        const std::vector<std::string>& wanted) {
  if (loaded.has_value()) return ::testing::AssertionFailure() << "accepted";
  const std::string text = config::to_string(loaded.error());
  for (const auto& w : wanted) {
    if (text.find(w) == std::string::npos) return ::testing::AssertionFailure() << "'" << w << "' is not in:\n" << text;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace skytrack::test
