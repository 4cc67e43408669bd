#pragma once
// The session folder (DESIGN.md "Files a session leaves"):
//   session.tlog   every MAVLink frame both ways: [u64 big-endian µs since 1970][frame bytes], repeated
//                  (pymavlink/MAVProxy/QGC layout, protocol::TlogWriter); signatures are stripped
//   frames/        NNNNNNNN.jpg as received, NNNNNNNN.png with the overlay drawn
//   telemetry.csv  one TelemetryRow per tracker status
//   events.log     one line per event, "2026-12-14T05:40:01.123Z text"
//
// Never throws and never stops the caller: a folder that cannot be created or a full disk is kept as
// one error (take_error() returns it once), later writes fail quietly and are counted.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "skytrack/gcs/session/overlay.hpp"
#include "skytrack/gcs/session/telemetry_row.hpp"
#include "skytrack/protocol/tlog.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

struct SessionOptions {
  bool write_frames = true;      // JPEGs as received
  bool write_overlays = true;    // PNGs with the overlay
};

class SessionWriter {
 public:
  // Creates `folder` (and frames/) if needed. A failure is not fatal: see take_error().
  SessionWriter(std::filesystem::path folder, SessionOptions options = {});
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  // A whole MAVLink frame as sent or received, at wall time `t`.
  void record_mavlink(std::span<const std::uint8_t> frame, WallTime t);
  // A reassembled JPEG for frame `frame_id`; the PNG gets `overlay` drawn.
  void record_image(std::uint32_t frame_id, std::span<const std::uint8_t> jpeg, const FrameOverlay& overlay);
  void record_telemetry(const TelemetryRow& row);
  void record_event(std::string_view text, WallTime t);
  void flush();

  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }
  // The first failure, once (then empty); the caller logs it where an operator sees it.
  [[nodiscard]] std::optional<std::string> take_error();
  [[nodiscard]] std::uint64_t failed_writes() const { return failed_writes_; }
  [[nodiscard]] std::uint64_t tlog_records() const { return tlog_records_; }

  // "2026-12-14T05:40:01.123Z"
  [[nodiscard]] static std::string iso_time(WallTime t);
  // root / "20261214-054001-console": a new folder name for a session started at `t`.
  [[nodiscard]] static std::filesystem::path new_folder(const std::filesystem::path& root, WallTime t,
                                                        std::string_view kind);

 private:
  struct File;
  void fail(const std::string& what);
  bool write(File& f, const void* data, std::size_t size);

  std::filesystem::path folder_;
  SessionOptions options_;
  std::optional<protocol::TlogWriter> tlog_;  // protocol's writer: strips signatures, keeps the layout
  bool tlog_broken_ = false;
  std::unique_ptr<File> csv_, events_;
  std::optional<std::string> error_;
  bool error_reported_ = false;
  std::uint64_t failed_writes_ = 0;
  std::uint64_t tlog_records_ = 0;
};

}  // namespace skytrack::gcs
