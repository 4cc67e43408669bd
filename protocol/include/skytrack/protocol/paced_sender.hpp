#pragma once
// MAVLink messages onto a slow link through the priority rate limiter (link::RateLimitedSender),
// stamped as they leave: a message is queued as a frame with neither sequence number nor signature and
// gets both at the moment the limiter lets it go.
//
// Why: queued frames overtake each other by priority (a heartbeat or an ack passes template chunks
// queued before it). Signed when queued, every overtaken frame reaches the receiver with an older
// timestamp than one it already accepted from the same stream, and a strict receiver (MAVLink signing:
// timestamp > the stream's last) refuses it as a replay — issue 11: a 150-chunk upload took 54.6 s
// with 1384 resends. Stamped when leaving, timestamps and sequence numbers rise in the order on the wire.
//
// One sequence counter per source component (sequence numbers are per sender and link), created on the
// first message from it; every source shares the link's one Signer, whose timestamps rise across them.
#include <cstdint>
#include <functional>
#include <map>
#include <span>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/shared/link_sender.hpp>
#include <skytrack/shared/rate_limiter.hpp>
#include <skytrack/shared/transport.hpp>

namespace skytrack::protocol {

class Signer;

class PacedSender {
 public:
  // `signer` nullptr: frames leave unsigned. The signature's 13 bytes are counted against the rate
  // (config.added_at_send_bytes is set here). `loop`, `out` and `signer` must outlive the sender.
  PacedSender(link::EventLoop& loop, link::Transport& out, link::RateLimiterConfig config, std::uint8_t sysid,
              Signer* signer);
  PacedSender(const PacedSender&) = delete;
  PacedSender& operator=(const PacedSender&) = delete;

  // Queues `message` from our component `compid`; it leaves when the limiter allows (maybe at once).
  [[nodiscard]] expected<link::EnqueueResult, link::EnqueueError> send(std::uint8_t compid, const Message& message,
                                                                       link::Priority priority);
  template <class M>
  [[nodiscard]] expected<link::EnqueueResult, link::EnqueueError> send(std::uint8_t compid, const M& message,
                                                                       link::Priority priority) {
    return send(compid, Message{message}, priority);
  }
  // Room for one more frame of the largest size in that queue.
  [[nodiscard]] bool can_accept(link::Priority priority) const {
    return sender_.can_accept(priority, max_frame_len);
  }

  // Every frame as it left, stamped (for a tlog and for counting).
  void set_on_sent(std::function<void(std::span<const std::uint8_t> frame, link::Priority)> callback) {
    on_sent_ = std::move(callback);
  }
  void set_on_error(std::function<void(const link::LinkError&)> callback) { sender_.set_on_error(std::move(callback)); }
  void set_on_bulk_space(std::function<void()> callback) { sender_.set_on_bulk_space(std::move(callback)); }

  [[nodiscard]] const link::RateLimiter& limiter() const { return sender_.limiter(); }
  [[nodiscard]] std::uint64_t frames_sent() const { return frames_sent_; }
  [[nodiscard]] std::uint64_t write_errors() const { return sender_.write_errors(); }
  [[nodiscard]] bool signing() const { return signer_ != nullptr; }

 private:
  static link::RateLimiterConfig with_signature(link::RateLimiterConfig config, const Signer* signer);
  void on_leave(std::vector<std::uint8_t>& frame, link::Priority priority);

  std::uint8_t sysid_;
  Signer* signer_;
  link::RateLimitedSender sender_;
  std::map<std::uint8_t, Encoder> encoders_;  // by source component
  std::function<void(std::span<const std::uint8_t>, link::Priority)> on_sent_;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace skytrack::protocol
