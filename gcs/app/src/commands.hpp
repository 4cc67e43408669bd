#pragma once
// The subcommands that need no live link.
#include <filesystem>
#include <optional>
#include <string>

namespace skytrack::gcs {

// Writes a new random 32-byte key (hex, mode 0600). Refuses to replace a file unless `force`.
int keygen(const std::filesystem::path& out, bool force);

struct ReplayOptions {
  std::filesystem::path tlog;
  std::optional<std::filesystem::path> csv;     // telemetry CSV to this file instead of stdout
  std::optional<std::filesystem::path> frames;  // re-render reassembled frames with overlays into this folder
  bool summary = false;                         // per-message counts instead of CSV
};
int replay(const ReplayOptions& options);

}  // namespace skytrack::gcs
