#pragma once
// Where tests find things. Each can be overridden by an environment variable of the same name
// (SKYTRACK_SHARED_DIR, SKYTRACK_BIN_DIR, SKYTRACK_SOURCE_DIR), e.g. to run an installed build.
#include <filesystem>
#include <optional>
#include <string>

namespace skytrack::test {

[[nodiscard]] std::filesystem::path shared_dir();  // ../shared beside the checkout
[[nodiscard]] std::filesystem::path bin_dir();     // build/bin: the project's programs
[[nodiscard]] std::filesystem::path source_dir();  // the checkout
[[nodiscard]] std::filesystem::path program(const std::string& name);  // bin_dir() / name
// An executable of that name on $PATH (e.g. "node" for the conformance peers), or nullopt.
[[nodiscard]] std::optional<std::filesystem::path> find_on_path(const std::string& name);

// The whole content of a file (bytes as they are); empty when it cannot be read.
[[nodiscard]] std::string slurp(const std::filesystem::path& file);

// ../shared/data/<relative>, or nullopt when it is absent (the caller then GTEST_SKIP()s with a message).
[[nodiscard]] std::optional<std::filesystem::path> shared_data(const std::string& relative);

// A fresh, empty directory under the system temp dir, removed by the returned guard.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "skytrack-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace skytrack::test

// Skips the current test, saying what is missing, when ../shared/data/<rel> is absent.
#define SKYTRACK_REQUIRE_DATA(var, rel)                                                    \
  const auto var##_opt = ::skytrack::test::shared_data(rel);                               \
  if (!var##_opt) GTEST_SKIP() << "skipped: " << (rel) << " not found under ../shared/data"; \
  const std::filesystem::path var = *var##_opt
