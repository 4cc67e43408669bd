#pragma once
// A template upload through a real skytrack-link process, as in flight: the ground side's TemplateSender
// is pulled through a 57600 bit/s protocol::PacedSender (the priority rate limiter both peers use) into
// UDP → skytrack-link (the pass-through, with faults) → the payload side's TemplateReceiver, whose ACKs
// come back the same way. Every frame is signed (as it leaves its sender) and verified on arrival by a
// strict verifier, as on the real uplink. Both sides also chatter as the real peers do, on the other
// priorities (heartbeats and setpoints from the ground; heartbeats and status from the payload), so
// frames overtake each other in the queues. Used by the loopback test and by the upload benchmark.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "skytrack/transfer/template_upload.hpp"

namespace skytrack::test {

struct UploadRun {
  transfer::TemplateImage image;
  std::vector<std::string> link_flags;   // extra skytrack-link flags: --loss-pct 20, --outage 1:6 …
  std::uint32_t seed = 1;
  double rate_bps = 57600;
  std::chrono::seconds limit{90};        // wall-clock bound on the whole run
  std::filesystem::path work_dir;        // for the link's logs
  // Period of each side's chatter (0 = none): the ground's HEARTBEAT (command priority) and joystick
  // setpoint (setpoint priority), the payload's two HEARTBEATs (setpoint) and tracking status (bulk).
  std::chrono::milliseconds chatter_period{100};
};

struct UploadOutcome {
  transfer::UploadState state = transfer::UploadState::InProgress;
  bool byte_identical = false;
  double seconds = 0;                    // BEGIN sent → COMPLETE ACK received
  transfer::UploadProgress progress;
  std::uint64_t wire_bytes_sent = 0;     // every uplink byte the ground sent, framing and signatures included
  std::uint64_t frames_rejected = 0;     // by the payload side's parser or verifier
  // Signed frames refused as replays (timestamp not above their stream's last), both directions:
  std::uint64_t replayed_copies = 0;     // byte-identical copies of a frame accepted before (link duplicates)
  std::uint64_t replay_refusals = 0;     // frames never accepted before: sent out of order, or reordered
  std::string link_output;               // skytrack-link's stdout+stderr (seed, counters)
};

[[nodiscard]] UploadOutcome run_upload(const UploadRun& run);

// The time the patch would take on a perfect link: its chunks and BEGIN, signed MAVLink 2 framing
// included, at the line rate with 10 bits per byte.
[[nodiscard]] double ideal_upload_seconds(const transfer::TemplateImage& image, double rate_bps);

[[nodiscard]] transfer::TemplateImage textured_patch(std::uint16_t width, std::uint16_t height, std::uint32_t seed);

}  // namespace skytrack::test
