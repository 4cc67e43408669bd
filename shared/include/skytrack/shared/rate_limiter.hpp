#pragma once
// A token-bucket rate limiter with strict priorities for the slow pass-through (DESIGN.md: commands
// and acks first, then setpoints, then bulk transfers). Pure logic: time is passed in.
//
// Tokens are bits. They refill at bits_per_second up to bucket_depth_bytes * bits_per_byte. A frame
// of n bytes costs (n + added_at_send_bytes) * bits_per_byte bits: 10 bits per byte on a UART (start
// + 8 data + stop), and added_at_send_bytes for what the sender appends as the frame leaves (a MAVLink
// signature, made at that moment). The head frame of the highest non-empty queue leaves when the
// bucket holds its cost (or a full bucket, for frames larger than the bucket); lower priorities wait
// behind it, so a command is never starved by bulk data.
//
// Queues are bounded, with a policy per priority:
//   command   bounded in frames; when full the new frame is refused (queue_full) and counted
//   transfer  bounded in bytes; when full the new frame is refused: back-pressure (selections and
//             template chunks at the ground station; can_accept() tells whether it would fit)
//   setpoint  bounded in frames; when full the OLDEST is dropped: only the newest setpoint matters
//   bulk      bounded in bytes; when full the new frame is refused: back-pressure, the transfer
//             retries later (can_accept() tells whether it would fit)
//
// Guaranteed shares (min_share, a fraction of bits_per_second per priority): strict priority alone
// starves the lowest class for as long as a higher one has data — at 2400 bit/s a template upload holds
// the link for half a minute, and the ground station's heartbeats, queued below it, would stop for that
// long (the payload declares the station gone after 3 s). So a class with a share earns credit at its
// share of the rate (up to share_burst_bytes, whatever the bucket's depth) and spends a frame's whole
// cost from it. The next frame is the head of the highest priority that is
// within its share — a class with share 0 always is: it goes in plain priority order, as the highest
// class and every class of a peer without shares do — else, when every waiting class is beyond its
// share, the head of the highest priority, which borrows what the link would leave unused (not charged
// to its credit). The chosen head waits for the common bucket and nothing below it takes those tokens.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::link {

enum class Priority : std::uint8_t { command = 0, transfer = 1, setpoint = 2, bulk = 3 };
inline constexpr std::size_t kPriorityCount = 4;
[[nodiscard]] constexpr std::size_t index(Priority p) { return static_cast<std::size_t>(p); }
[[nodiscard]] const char* to_string(Priority p);

struct RateLimiterConfig {
  double bits_per_second = 57600.0;        // > 0
  std::uint32_t bits_per_byte = 10;        // 8 for a packet link, 10 for a UART (8N1)
  std::size_t bucket_depth_bytes = 280;    // burst allowance; 280 = one signed MAVLink 2 frame
  std::size_t command_queue_frames = 64;   // commands and acks
  std::size_t transfer_queue_bytes = 8192; // selections and template chunks (the ground station's)
  std::size_t setpoint_queue_frames = 2;   // joystick / pitch-yaw setpoints
  std::size_t bulk_queue_bytes = 8192;     // template and other chunked uploads; the ground station's rest
  std::size_t added_at_send_bytes = 0;     // bytes each frame gains as it leaves (13: signed at send)
  std::array<double, kPriorityCount> min_share{};  // guaranteed fraction of the rate, by priority; sum <= 1
  std::size_t share_burst_bytes = 280;     // credit a class with a share may save up (one signed frame)

  [[nodiscard]] FieldErrors validate() const;
};

enum class EnqueueResult { queued, queued_dropped_oldest };
enum class EnqueueError { queue_full, empty_frame };
[[nodiscard]] const char* to_string(EnqueueError e);

struct QueuedFrame {
  Priority priority = Priority::bulk;
  std::vector<std::uint8_t> bytes;
};

struct RateLimiterStats {
  std::uint64_t sent_frames[kPriorityCount] = {};
  std::uint64_t sent_bytes[kPriorityCount] = {};
  std::uint64_t refused[kPriorityCount] = {};         // queue_full on enqueue
  std::uint64_t dropped_oldest[kPriorityCount] = {};  // setpoints replaced by newer ones
};

class RateLimiter {
 public:
  // The bucket starts full at `start`.
  RateLimiter(const RateLimiterConfig& config, MonoTime start);

  [[nodiscard]] expected<EnqueueResult, EnqueueError> enqueue(Priority priority,
                                                              std::span<const std::uint8_t> frame);
  [[nodiscard]] bool can_accept(Priority priority, std::size_t frame_bytes) const;

  // The next frame allowed to leave at `now`, highest priority first; nullopt when none may yet.
  [[nodiscard]] std::optional<QueuedFrame> pop(MonoTime now);
  // When the head frame will be allowed to leave (<= now if it already may); nullopt when empty.
  [[nodiscard]] std::optional<MonoTime> next_ready(MonoTime now);

  [[nodiscard]] bool empty() const;
  [[nodiscard]] std::size_t queued_frames(Priority p) const { return queues_[index(p)].size(); }
  [[nodiscard]] std::size_t queued_bytes(Priority p) const { return queued_bytes_[index(p)]; }
  [[nodiscard]] double tokens_bits(MonoTime now);
  [[nodiscard]] const RateLimiterStats& stats() const { return stats_; }
  [[nodiscard]] const RateLimiterConfig& config() const { return config_; }

 private:
  void refill(MonoTime now);
  // The priority whose head frame leaves next (see "Guaranteed shares"); nullopt when all are empty.
  [[nodiscard]] std::optional<std::size_t> next_class() const;
  [[nodiscard]] bool within_share(std::size_t i) const;  // queue i not empty
  [[nodiscard]] double needed_bits(std::size_t bytes) const;
  [[nodiscard]] double cost_bits(std::size_t bytes) const;

  RateLimiterConfig config_;
  double depth_bits_;
  double tokens_bits_;
  double credit_depth_bits_;
  std::array<double, kPriorityCount> credit_bits_{};  // per priority with a share, up to credit_depth_bits_
  MonoTime last_refill_;
  std::deque<std::vector<std::uint8_t>> queues_[kPriorityCount];
  std::size_t queued_bytes_[kPriorityCount] = {};
  RateLimiterStats stats_;
};

}  // namespace skytrack::link
