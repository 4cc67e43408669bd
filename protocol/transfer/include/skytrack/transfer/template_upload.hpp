#pragma once
// Chunked template upload over the slow pass-through, with selective-repeat acknowledgement.
//
//   ground (TemplateSender)                         payload (TemplateReceiver)
//   BEGIN(id, w, h, format, bytes, crc32, n) ───▶   allocates, answers ACK(IN_PROGRESS, all missing)
//   CHUNK(id, 0..n-1) ──────────────────────────▶   stores; ACK every `ack_every` chunks, after the last
//                                                   one, and when chunks stop arriving while some are missing
//                    ◀──────────────────────────    ACK(id, received_count, base_index, missing bitmap)
//   resends only the chunks the ACK says are missing (and old enough not to be still in flight);
//   no ACK for a while → resends BEGIN, which doubles as "tell me what you have" (backing off during an outage)
//                    ◀──────────────────────────    ACK(COMPLETE | CRC_MISMATCH | REJECTED_*), repeated for
//                                                   any later BEGIN/CHUNK of that transfer (the final ACK may be lost);
//                                                   "that transfer" = same id AND content (size, CRC, layout)
//
// Both sides are pure state machines: messages in, messages out, time passed in. The sender is pulled:
// the link asks next(now) whenever its bulk queue has emptied, so nothing queues up in front of a slow link
// and the time a message leaves next() is the time it goes on the wire (round trips are measured from it).
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

#include "skytrack/protocol/messages.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/image_header.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::transfer {

namespace msg = skytrack::protocol::msg;

[[nodiscard]] std::optional<int> bytes_per_pixel(std::uint8_t format);

// A template patch as it crosses the link: row-major, no padding.
struct TemplateImage {
  std::uint16_t width = 0;
  std::uint16_t height = 0;
  protocol::SkytrackPixelFormat format = protocol::SkytrackPixelFormat::GREY8;
  std::vector<std::uint8_t> bytes;
};

// The final outcome of a transfer, as both ends see it (SKYTRACK_TRANSFER_STATUS values, plus local ones).
enum class UploadState : std::uint8_t { InProgress, Complete, Rejected, TimedOut };
[[nodiscard]] std::string_view to_string(UploadState);

// Where a patch was cut (SKYTRACK_TEMPLATE_BEGIN's extension fields): a payload frame and a box in the
// camera's pixels. The ground station's fallback sends it when the payload no longer has that frame.
struct Placement {
  std::uint32_t frame_id = 0;
  std::uint16_t x = 0, y = 0, width = 0, height = 0;
};

struct SenderConfig {
  std::uint8_t target_system = 1;
  std::uint8_t target_component = 100;
  std::uint8_t flags = 1;                           // SKYTRACK_TEMPLATE_FLAGS (START_TRACKING by default)
  std::optional<Placement> placement;               // where the patch was cut, if it was
  std::uint8_t chunk_size = 200;                    // data bytes per chunk, 1..200
  std::chrono::milliseconds initial_rtt{800};       // before the first ACK measures it
  std::chrono::milliseconds max_probe_interval{2000};  // backoff cap while no ACK arrives (an outage):
                                                    // a 45-byte BEGIN every 2 s is 0.4 % of 57600 bit/s
  std::chrono::milliseconds give_up_after{120000};     // no ACK at all for this long → TimedOut
  [[nodiscard]] FieldErrors validate() const;  // every bad field (empty = valid)
};

struct UploadProgress {
  std::uint16_t chunks_total = 0;
  std::uint16_t chunks_acked = 0;
  std::uint32_t chunks_sent = 0;      // including retransmissions
  std::uint32_t retransmissions = 0;
  std::uint32_t begins_sent = 0;
  std::uint32_t acks_received = 0;
  std::uint32_t bytes_sent = 0;       // payload bytes of BEGIN and CHUNK messages (framing excluded)
  std::chrono::milliseconds rtt{0};   // smoothed
};

using SenderMessage = std::variant<msg::SkytrackTemplateBegin, msg::SkytrackTemplateChunk>;

class TemplateSender {
 public:
  // The image must be non-empty and its size must match width * height * bytes per pixel (checked by
  // make_sender below, which is the way to build one from untrusted input).
  TemplateSender(TemplateImage image, std::uint16_t transfer_id, SenderConfig config, MonoTime now);

  // The next message due now, if any: BEGIN (first, and as a probe), else the lowest chunk that was
  // never sent or is known missing and old enough. nullopt = nothing to send before next_wakeup().
  [[nodiscard]] std::optional<SenderMessage> next(MonoTime now);
  // Absorbs an ACK for this transfer (others are ignored).
  void on_ack(const msg::SkytrackTemplateAck& ack, MonoTime now);

  [[nodiscard]] UploadState state() const { return state_; }
  // For Rejected: the receiver's SKYTRACK_TRANSFER_STATUS value.
  [[nodiscard]] protocol::SkytrackTransferStatus remote_status() const { return remote_status_; }
  [[nodiscard]] const UploadProgress& progress() const { return progress_; }
  [[nodiscard]] std::uint16_t transfer_id() const { return transfer_id_; }
  // When next() may have something without new input (a retransmission timer or probe).
  [[nodiscard]] MonoTime next_wakeup() const;

 private:
  struct Chunk {
    bool acked = false;
    bool reported_missing = false;
    std::optional<MonoTime> last_sent;
  };
  [[nodiscard]] msg::SkytrackTemplateBegin make_begin() const;
  [[nodiscard]] msg::SkytrackTemplateChunk make_chunk(std::uint16_t index) const;
  [[nodiscard]] std::chrono::nanoseconds rto() const;
  [[nodiscard]] bool chunk_due(const Chunk& c, MonoTime now) const;

  TemplateImage image_;
  std::uint16_t transfer_id_;
  SenderConfig config_;
  std::uint32_t crc_;
  std::vector<Chunk> chunks_;
  UploadState state_ = UploadState::InProgress;
  protocol::SkytrackTransferStatus remote_status_ = protocol::SkytrackTransferStatus::IN_PROGRESS;
  UploadProgress progress_;
  MonoTime started_;
  MonoTime last_ack_;
  std::optional<MonoTime> last_begin_;
  std::optional<MonoTime> first_begin_;
  MonoTime last_send_{};
  bool begin_acked_ = false;
  std::chrono::nanoseconds probe_interval_;
  std::chrono::nanoseconds srtt_;
};

enum class SenderError : std::uint8_t { EmptyImage, SizeMismatch, TooLarge, BadFormat, BadConfig };
[[nodiscard]] std::string_view to_string(SenderError);
[[nodiscard]] skytrack::expected<TemplateSender, SenderError> make_sender(TemplateImage image, std::uint16_t transfer_id,
                                                                          SenderConfig config, MonoTime now);

struct ReceiverConfig {
  std::uint8_t own_system = 1;            // who we answer as (ACK target ids point back at the sender)
  std::uint8_t own_component = 100;
  std::uint16_t min_side_px = 4;
  std::uint16_t max_side_px = 512;
  std::uint32_t max_bytes = 256U * 256U * 3U;
  std::uint16_t ack_every = 16;                      // chunks between ACKs while receiving
  std::chrono::milliseconds gap_ack_after{150};      // missing chunks and nothing new for this long → ACK
  std::chrono::milliseconds hole_ack_interval{100};  // a chunk arriving past a hole → ACK, at most this often
  std::chrono::milliseconds abandon_after{60000};    // an unfinished transfer idle this long is dropped
};

// What a template image file may claim in its header before it is decoded (checked with check_image_file):
// no more than a receiver with the default limits takes, one byte per pixel.
[[nodiscard]] inline ImageLimit template_image_limit() {
  const ReceiverConfig r;
  return ImageLimit{r.max_side_px, r.max_side_px, r.max_bytes};
}

class TemplateReceiver {
 public:
  explicit TemplateReceiver(ReceiverConfig config = {});

  // Each returns the ACK to send now, if one is due. sender_system/component: who the ACK goes to.
  [[nodiscard]] std::optional<msg::SkytrackTemplateAck> on_begin(const msg::SkytrackTemplateBegin& begin,
                                                                 std::uint8_t sender_system,
                                                                 std::uint8_t sender_component, MonoTime now);
  [[nodiscard]] std::optional<msg::SkytrackTemplateAck> on_chunk(const msg::SkytrackTemplateChunk& chunk,
                                                                 MonoTime now);
  // Periodic: an ACK when chunks stopped arriving with some missing; drops abandoned transfers.
  [[nodiscard]] std::optional<msg::SkytrackTemplateAck> poll(MonoTime now);

  // A transfer whose bytes all arrived with a matching CRC, handed out once. The caller judges it
  // (e.g. a zero-variance patch) and answers with finish(), which is then repeated on request.
  [[nodiscard]] std::optional<TemplateImage> take_completed();
  [[nodiscard]] std::uint8_t completed_flags() const { return flags_; }
  // The BEGIN of the transfer take_completed() handed out (its placement fields, frame_id and box_*).
  [[nodiscard]] const msg::SkytrackTemplateBegin& completed_begin() const { return completed_begin_; }
  [[nodiscard]] msg::SkytrackTemplateAck finish(protocol::SkytrackTransferStatus final_status);

  struct Stats {
    std::uint32_t transfers_started = 0;
    std::uint32_t transfers_completed = 0;
    std::uint32_t transfers_rejected = 0;
    std::uint32_t crc_mismatches = 0;
    std::uint32_t chunks_received = 0;
    std::uint32_t chunks_duplicate = 0;
    std::uint32_t chunks_invalid = 0;   // wrong length, out of range, no such transfer
  };
  [[nodiscard]] const Stats& stats() const { return stats_; }
  [[nodiscard]] bool active() const { return active_.has_value(); }

 private:
  struct Active {
    msg::SkytrackTemplateBegin begin;
    std::uint8_t sender_system = 0;
    std::uint8_t sender_component = 0;
    std::vector<std::uint8_t> bytes;
    std::vector<bool> have;
    std::uint16_t received = 0;
    std::uint16_t since_ack = 0;
    std::ptrdiff_t highest_seen = -1;  // none yet
    MonoTime last_chunk;
    MonoTime last_ack;
    bool assembled = false;  // all bytes in, CRC good, waiting for finish()
  };
  // The last transfer that ended, so a sender that missed the final ACK gets it again. It is known by
  // its BEGIN (id and content): a BEGIN with the same id but another size or CRC — another ground-station
  // process that counted ids from the same start — is a new transfer, never answered from this one.
  struct Finished {
    msg::SkytrackTemplateBegin begin;
    protocol::SkytrackTransferStatus status = protocol::SkytrackTransferStatus::IN_PROGRESS;
    std::uint8_t sender_system = 0;
    std::uint8_t sender_component = 0;
  };
  [[nodiscard]] msg::SkytrackTemplateAck make_ack(const Active& a,
                                                  protocol::SkytrackTransferStatus status) const;
  [[nodiscard]] msg::SkytrackTemplateAck make_final_ack(const Finished& f) const;
  [[nodiscard]] std::optional<protocol::SkytrackTransferStatus> check_begin(
      const msg::SkytrackTemplateBegin& b) const;

  ReceiverConfig config_;
  std::optional<Active> active_;
  std::optional<Finished> finished_;
  std::optional<TemplateImage> completed_;
  std::uint8_t flags_ = 0;
  msg::SkytrackTemplateBegin completed_begin_{};
  Stats stats_;
};

}  // namespace skytrack::transfer
