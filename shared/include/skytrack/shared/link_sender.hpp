#pragma once
// Event-loop glue over the pure pieces: RateLimitedSender drains a RateLimiter into a Transport at
// the limiter's pace; BatchingTransport packs several small frames into one UDP datagram (up to an
// MTU), flushed when full or after a short deadline. Both are owned next to the loop and transport
// they are given (which must outlive them).
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "skytrack/shared/event_loop.hpp"
#include "skytrack/shared/rate_limiter.hpp"
#include "skytrack/shared/transport.hpp"

namespace skytrack::link {

class RateLimitedSender {
 public:
  RateLimitedSender(EventLoop& loop, Transport& out, const RateLimiterConfig& config);
  ~RateLimitedSender();
  RateLimitedSender(const RateLimitedSender&) = delete;
  RateLimitedSender& operator=(const RateLimitedSender&) = delete;

  // Queues one whole frame and sends what the bucket allows now; the rest leaves from loop timers.
  [[nodiscard]] expected<EnqueueResult, EnqueueError> send(Priority priority, std::span<const std::uint8_t> frame);
  [[nodiscard]] bool can_accept(Priority priority, std::size_t frame_bytes) const {
    return limiter_.can_accept(priority, frame_bytes);
  }
  // on_error: a write failed (the frame is dropped). on_bulk_space: bulk or transfer frames have left, so
  // there is room for more (back-pressure release); it runs from the loop as posted work, never inside send().
  void set_on_error(std::function<void(const LinkError&)> callback) { on_error_ = std::move(callback); }
  void set_on_bulk_space(std::function<void()> callback) { on_bulk_space_ = std::move(callback); }
  // Runs on each frame at the moment the limiter lets it leave, just before it is written: the place
  // to give it what must follow the order on the wire rather than the order of send() calls (MAVLink
  // sequence numbers and signing timestamps; protocol::PacedSender). It may append up to
  // RateLimiterConfig::added_at_send_bytes, which the limiter has already counted.
  void set_on_leave(std::function<void(std::vector<std::uint8_t>& frame, Priority priority)> callback) {
    on_leave_ = std::move(callback);
  }

  [[nodiscard]] const RateLimiter& limiter() const { return limiter_; }
  [[nodiscard]] std::uint64_t write_errors() const { return write_errors_; }

 private:
  void pump();
  void pump_once();
  void notify_bulk_space();
  void schedule(MonoTime when);

  EventLoop& loop_;
  Transport& out_;
  RateLimiter limiter_;
  std::vector<std::uint8_t> pending_;  // a frame the transport took only part of (streams) or none of
  std::size_t pending_offset_ = 0;
  TimerId timer_{};
  bool pumping_ = false;    // pump() is running: a send() from a callback only asks for another pass
  bool pump_again_ = false;
  bool bulk_space_posted_ = false;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);  // posted work checks the sender still exists
  std::uint64_t write_errors_ = 0;
  std::function<void(const LinkError&)> on_error_;
  std::function<void()> on_bulk_space_;
  std::function<void(std::vector<std::uint8_t>&, Priority)> on_leave_;
};

struct BatchConfig {
  std::size_t max_datagram_bytes = 1200;                  // below the usual 1500-byte Ethernet MTU
  std::chrono::nanoseconds max_delay = std::chrono::milliseconds{5};  // oldest frame waits at most this

  [[nodiscard]] FieldErrors validate() const;
};

// Pure batching logic; frames are never split, a frame larger than the MTU goes alone.
class DatagramBatcher {
 public:
  explicit DatagramBatcher(const BatchConfig& config) : config_{config} {}
  // Adds one frame; returns the datagrams that must be sent now (0, 1 or 2).
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> add(std::span<const std::uint8_t> frame, MonoTime now);
  // The pending datagram if its deadline has passed (or always, for flush()).
  [[nodiscard]] std::optional<std::vector<std::uint8_t>> flush_if_due(MonoTime now);
  [[nodiscard]] std::optional<std::vector<std::uint8_t>> flush();
  [[nodiscard]] std::optional<MonoTime> deadline() const;
  [[nodiscard]] std::size_t pending_bytes() const { return current_.size(); }

 private:
  BatchConfig config_;
  std::vector<std::uint8_t> current_;
  MonoTime first_added_{};
};

// A datagram Transport whose write() takes one frame and batches it; reads pass straight through.
class BatchingTransport final : public Transport {
 public:
  BatchingTransport(EventLoop& loop, Transport& inner, const BatchConfig& config);
  ~BatchingTransport() override;

  [[nodiscard]] expected<std::size_t, LinkError> read(std::span<std::uint8_t> buffer) override {
    return inner_.read(buffer);
  }
  // Always accepts the whole frame; send errors of earlier batches are reported here.
  [[nodiscard]] expected<std::size_t, LinkError> write(std::span<const std::uint8_t> frame) override;
  [[nodiscard]] int fd() const override { return inner_.fd(); }
  void close() override;
  [[nodiscard]] bool is_datagram() const override { return true; }
  [[nodiscard]] std::string describe() const override { return inner_.describe() + " (batched)"; }
  [[nodiscard]] bool source_is_peer() const override { return inner_.source_is_peer(); }
  bool adopt_source() override { return inner_.adopt_source(); }

  void flush();
  [[nodiscard]] std::uint64_t datagrams_sent() const { return datagrams_sent_; }
  [[nodiscard]] std::uint64_t datagrams_lost() const { return datagrams_lost_; }

 private:
  void send_datagram(const std::vector<std::uint8_t>& datagram);
  void arm();

  EventLoop& loop_;
  Transport& inner_;
  DatagramBatcher batcher_;
  TimerId timer_{};
  std::uint64_t datagrams_sent_ = 0;
  std::uint64_t datagrams_lost_ = 0;
  std::optional<LinkError> last_error_;
};

}  // namespace skytrack::link
