#include "skytrack/shared/link_sender.hpp"

namespace skytrack::link {
namespace {
// How soon to retry a transport that would block. The loop owner watches the fd for reading, so the
// sender polls for writability instead of taking the fd's one callback.
constexpr auto kRetryDelay = std::chrono::milliseconds{1};
}  // namespace

RateLimitedSender::RateLimitedSender(EventLoop& loop, Transport& out, const RateLimiterConfig& config)
    : loop_{loop}, out_{out}, limiter_{config, loop.now()} {}

RateLimitedSender::~RateLimitedSender() { loop_.cancel(timer_); }

expected<EnqueueResult, EnqueueError> RateLimitedSender::send(Priority priority, std::span<const std::uint8_t> frame) {
  auto queued = limiter_.enqueue(priority, frame);
  if (queued) pump();
  return queued;
}

void RateLimitedSender::schedule(MonoTime when) {
  loop_.cancel(timer_);
  timer_ = loop_.call_at(when, [this] {
    timer_ = TimerId{};
    pump();
  });
}

void RateLimitedSender::pump() {
  if (pumping_) {
    pump_again_ = true;
    return;
  }
  pumping_ = true;
  do {
    pump_again_ = false;
    pump_once();
  } while (pump_again_);
  pumping_ = false;
}

void RateLimitedSender::pump_once() {
  for (;;) {
    if (!pending_.empty()) {
      const std::span<const std::uint8_t> rest{pending_.data() + pending_offset_, pending_.size() - pending_offset_};
      auto written = out_.write(rest);
      if (!written) {
        ++write_errors_;
        if (on_error_) on_error_(written.error());
        pending_.clear();
      } else if (*written == 0 || *written < rest.size()) {
        pending_offset_ += *written;
        schedule(loop_.now() + kRetryDelay);
        return;
      } else {
        pending_.clear();
      }
      pending_offset_ = 0;
    }
    auto frame = limiter_.pop(loop_.now());
    if (!frame) break;
    if (on_leave_) on_leave_(frame->bytes, frame->priority);
    pending_ = std::move(frame->bytes);
    pending_offset_ = 0;
    if (frame->priority == Priority::bulk || frame->priority == Priority::transfer) notify_bulk_space();
  }
  if (const auto next = limiter_.next_ready(loop_.now())) {
    schedule(*next);
  } else {
    loop_.cancel(timer_);
    timer_ = TimerId{};
  }
}

void RateLimitedSender::notify_bulk_space() {
  if (!on_bulk_space_ || bulk_space_posted_) return;
  // Posted, not called here: the callback usually send()s more, and send() may be on the stack.
  bulk_space_posted_ = true;
  loop_.post([this, alive = std::weak_ptr<int>{alive_}] {
    if (!alive.lock()) return;  // the sender is gone
    bulk_space_posted_ = false;
    if (on_bulk_space_) on_bulk_space_();
  });
}

FieldErrors BatchConfig::validate() const {
  FieldErrors errors;
  if (max_datagram_bytes < 16 || max_datagram_bytes > 65507) {
    errors.push_back({"max_datagram_bytes", "must be in [16, 65507]"});
  }
  if (max_delay < std::chrono::nanoseconds{0}) errors.push_back({"max_delay", "must be >= 0"});
  return errors;
}

std::vector<std::vector<std::uint8_t>> DatagramBatcher::add(std::span<const std::uint8_t> frame, MonoTime now) {
  std::vector<std::vector<std::uint8_t>> out;
  if (!current_.empty() && current_.size() + frame.size() > config_.max_datagram_bytes) {
    out.push_back(std::move(current_));
    current_.clear();
  }
  if (frame.size() >= config_.max_datagram_bytes) {
    out.emplace_back(frame.begin(), frame.end());
    return out;
  }
  if (current_.empty()) first_added_ = now;
  current_.insert(current_.end(), frame.begin(), frame.end());
  if (current_.size() == config_.max_datagram_bytes || config_.max_delay <= std::chrono::nanoseconds{0}) {
    out.push_back(std::move(current_));
    current_.clear();
  }
  return out;
}

std::optional<MonoTime> DatagramBatcher::deadline() const {
  if (current_.empty()) return std::nullopt;
  return first_added_ + config_.max_delay;
}

std::optional<std::vector<std::uint8_t>> DatagramBatcher::flush_if_due(MonoTime now) {
  const auto due = deadline();
  if (!due || now < *due) return std::nullopt;
  return flush();
}

std::optional<std::vector<std::uint8_t>> DatagramBatcher::flush() {
  if (current_.empty()) return std::nullopt;
  std::vector<std::uint8_t> out = std::move(current_);
  current_.clear();
  return out;
}

BatchingTransport::BatchingTransport(EventLoop& loop, Transport& inner, const BatchConfig& config)
    : loop_{loop}, inner_{inner}, batcher_{config} {}

BatchingTransport::~BatchingTransport() {
  loop_.cancel(timer_);
  flush();
}

void BatchingTransport::close() {
  flush();
  inner_.close();
}

void BatchingTransport::send_datagram(const std::vector<std::uint8_t>& datagram) {
  auto sent = inner_.write(datagram);
  if (sent && *sent == datagram.size()) {
    ++datagrams_sent_;
  } else {
    ++datagrams_lost_;  // UDP gives no second chance either: a datagram that would block is lost
    if (!sent) last_error_ = sent.error();
  }
}

expected<std::size_t, LinkError> BatchingTransport::write(std::span<const std::uint8_t> frame) {
  if (last_error_) {
    LinkError e = std::move(*last_error_);
    last_error_.reset();
    return unexpected(std::move(e));
  }
  for (const auto& d : batcher_.add(frame, loop_.now())) send_datagram(d);
  arm();
  return frame.size();
}

void BatchingTransport::flush() {
  if (auto d = batcher_.flush()) send_datagram(*d);
  loop_.cancel(timer_);
  timer_ = TimerId{};
}

void BatchingTransport::arm() {
  const auto due = batcher_.deadline();
  if (!due) {
    loop_.cancel(timer_);
    timer_ = TimerId{};
    return;
  }
  if (timer_ != TimerId{}) return;  // already armed for the oldest frame's deadline
  timer_ = loop_.call_at(*due, [this] {
    timer_ = TimerId{};
    if (auto d = batcher_.flush_if_due(loop_.now())) send_datagram(*d);
    arm();
  });
}

}  // namespace skytrack::link
