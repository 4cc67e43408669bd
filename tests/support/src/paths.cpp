#include "skytrack/test/paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

namespace skytrack::test {
namespace {
std::filesystem::path from_env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return std::filesystem::path{(v != nullptr && *v != '\0') ? v : fallback};
}
}  // namespace

std::filesystem::path shared_dir() { return from_env("SKYTRACK_SHARED_DIR", SKYTRACK_DEFAULT_SHARED_DIR); }
std::filesystem::path bin_dir() { return from_env("SKYTRACK_BIN_DIR", SKYTRACK_DEFAULT_BIN_DIR); }
std::filesystem::path source_dir() { return from_env("SKYTRACK_SOURCE_DIR", SKYTRACK_DEFAULT_SOURCE_DIR); }
std::filesystem::path program(const std::string& name) { return bin_dir() / name; }

std::optional<std::filesystem::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    const auto candidate = std::filesystem::path{dir} / name;
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in{file, std::ios::binary};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<std::filesystem::path> shared_data(const std::string& relative) {
  auto p = shared_dir() / "data" / relative;
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return std::nullopt;
  return p;
}

TempDir::TempDir(const std::string& prefix) {
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = std::filesystem::temp_directory_path() /
                     (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000));
    std::error_code ec;
    if (std::filesystem::create_directory(candidate, ec)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("TempDir: cannot create a directory under " +
                           std::filesystem::temp_directory_path().string());
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace skytrack::test
