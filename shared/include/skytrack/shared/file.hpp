#pragma once
// Reading a whole small file (a config, a mission, a key, a signing state) at start-up, as a value:
// every failure names the path and the reason, nothing throws. A directory, a FIFO or a device is
// refused before it is opened (std::ifstream opens a directory and then throws from underflow, which
// is how a key path naming a directory used to abort the payload), and the size is bounded before
// anything is read.
#include <cstddef>
#include <filesystem>
#include <string>

#include "skytrack/shared/expected.hpp"

namespace skytrack {

struct FileError {
  std::string path;    // as given
  std::string reason;  // "is a directory, not a file", "Permission denied", ...
  // "PATH: REASON"
  [[nodiscard]] std::string message() const { return path + ": " + reason; }
};

// 1 MiB: more than any config, mission or key this project reads.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{1} << 20;

// The file's bytes. Refused: missing ("no such file"), not a regular file, unreadable (strerror), over
// `max_bytes` ("is N bytes, more than the limit of M").
[[nodiscard]] expected<std::string, FileError> read_file(const std::filesystem::path& path,
                                                        std::size_t max_bytes = kMaxTextFileBytes);

// The first `max_bytes` of a regular file (all of it when shorter), refused like read_file but never for
// its size: for reading a header (image dimensions) without reading the image.
[[nodiscard]] expected<std::string, FileError> read_file_head(const std::filesystem::path& path,
                                                             std::size_t max_bytes);

// Why `path` cannot be created or replaced as a regular file (its folder missing or not writable, the
// path a directory, the file not writable), or an empty string when it can. For start-up checks of
// files written later (a signing state saved at exit must not fail silently then).
[[nodiscard]] std::string why_not_writable(const std::filesystem::path& path);

}  // namespace skytrack
