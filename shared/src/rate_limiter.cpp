#include "skytrack/shared/rate_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace skytrack::link {

const char* to_string(Priority p) {
  switch (p) {
    case Priority::command: return "command";
    case Priority::transfer: return "transfer";
    case Priority::setpoint: return "setpoint";
    case Priority::bulk: return "bulk";
  }
  return "unknown";
}

const char* to_string(EnqueueError e) {
  switch (e) {
    case EnqueueError::queue_full: return "queue_full";
    case EnqueueError::empty_frame: return "empty_frame";
  }
  return "unknown";
}

FieldErrors RateLimiterConfig::validate() const {
  FieldErrors errors;
  if (!(bits_per_second > 0.0) || !std::isfinite(bits_per_second)) {
    errors.push_back({"bits_per_second", "must be > 0"});
  }
  if (bits_per_byte < 8 || bits_per_byte > 12) errors.push_back({"bits_per_byte", "must be in [8, 12]"});
  if (bucket_depth_bytes == 0) errors.push_back({"bucket_depth_bytes", "must be > 0"});
  if (command_queue_frames == 0) errors.push_back({"command_queue_frames", "must be > 0"});
  if (transfer_queue_bytes == 0) errors.push_back({"transfer_queue_bytes", "must be > 0"});
  if (setpoint_queue_frames == 0) errors.push_back({"setpoint_queue_frames", "must be > 0"});
  if (bulk_queue_bytes == 0) errors.push_back({"bulk_queue_bytes", "must be > 0"});
  double shares = 0;
  for (std::size_t i = 0; i < kPriorityCount; ++i) {
    if (!(min_share[i] >= 0.0 && min_share[i] <= 1.0)) {
      errors.push_back({"min_share." + std::string{to_string(static_cast<Priority>(i))}, "must be in [0, 1]"});
    } else {
      shares += min_share[i];
    }
  }
  if (shares > 1.0 + 1e-9) errors.push_back({"min_share", "the shares add up to more than the whole rate"});
  return errors;
}

RateLimiter::RateLimiter(const RateLimiterConfig& config, MonoTime start)
    : config_{config},
      depth_bits_{static_cast<double>(config.bucket_depth_bytes) * config.bits_per_byte},
      tokens_bits_{depth_bits_},
      credit_depth_bits_{static_cast<double>(std::max(config.share_burst_bytes, config.bucket_depth_bytes)) *
                         config.bits_per_byte},
      last_refill_{start} {
  credit_bits_.fill(credit_depth_bits_);
}

void RateLimiter::refill(MonoTime now) {
  if (now <= last_refill_) return;
  const double earned_bits = seconds_between(last_refill_, now) * config_.bits_per_second;
  tokens_bits_ = std::min(depth_bits_, tokens_bits_ + earned_bits);
  for (std::size_t i = 0; i < kPriorityCount; ++i) {
    credit_bits_[i] = std::min(credit_depth_bits_, credit_bits_[i] + earned_bits * config_.min_share[i]);
  }
  last_refill_ = now;
}

double RateLimiter::tokens_bits(MonoTime now) {
  refill(now);
  return tokens_bits_;
}

double RateLimiter::cost_bits(std::size_t bytes) const {
  return static_cast<double>(bytes + config_.added_at_send_bytes) * config_.bits_per_byte;
}

double RateLimiter::needed_bits(std::size_t bytes) const {
  // A frame larger than the bucket leaves when the bucket is full, taking it below zero.
  return std::min(cost_bits(bytes), depth_bits_);
}

bool RateLimiter::can_accept(Priority priority, std::size_t frame_bytes) const {
  const std::size_t i = index(priority);
  switch (priority) {
    case Priority::command: return queues_[i].size() < config_.command_queue_frames;
    case Priority::transfer:
      return queues_[i].empty() || queued_bytes_[i] + frame_bytes <= config_.transfer_queue_bytes;
    case Priority::setpoint: return true;  // drops the oldest instead
    case Priority::bulk:
      // An empty bulk queue takes any one frame, so a frame larger than the bound still goes.
      return queues_[i].empty() || queued_bytes_[i] + frame_bytes <= config_.bulk_queue_bytes;
  }
  return false;
}

expected<EnqueueResult, EnqueueError> RateLimiter::enqueue(Priority priority, std::span<const std::uint8_t> frame) {
  if (frame.empty()) return unexpected(EnqueueError::empty_frame);
  const std::size_t i = index(priority);
  EnqueueResult result = EnqueueResult::queued;
  if (priority == Priority::setpoint) {
    while (queues_[i].size() >= config_.setpoint_queue_frames) {
      queued_bytes_[i] -= queues_[i].front().size();
      queues_[i].pop_front();
      ++stats_.dropped_oldest[i];
      result = EnqueueResult::queued_dropped_oldest;
    }
  } else if (!can_accept(priority, frame.size())) {
    ++stats_.refused[i];
    return unexpected(EnqueueError::queue_full);
  }
  queues_[i].emplace_back(frame.begin(), frame.end());
  queued_bytes_[i] += frame.size();
  return result;
}

bool RateLimiter::within_share(std::size_t i) const {
  // A frame larger than what a class may save up is never within its share: it borrows.
  return config_.min_share[i] <= 0.0 || credit_bits_[i] >= cost_bits(queues_[i].front().size());
}

std::optional<std::size_t> RateLimiter::next_class() const {
  for (std::size_t i = 0; i < kPriorityCount; ++i) {
    if (!queues_[i].empty() && within_share(i)) return i;
  }
  for (std::size_t i = 0; i < kPriorityCount; ++i) {
    if (!queues_[i].empty()) return i;  // all are beyond their shares: borrowing what is unused
  }
  return std::nullopt;
}

bool RateLimiter::empty() const {
  for (const auto& q : queues_) {
    if (!q.empty()) return false;
  }
  return true;
}

std::optional<QueuedFrame> RateLimiter::pop(MonoTime now) {
  refill(now);
  const auto i = next_class();
  if (!i) return std::nullopt;
  auto& q = queues_[*i];
  // One frame at a time, in that order: if it may not leave yet, nothing behind it may either.
  if (tokens_bits_ < needed_bits(q.front().size())) return std::nullopt;
  const bool in_share = within_share(*i);
  QueuedFrame out{static_cast<Priority>(*i), std::move(q.front())};
  q.pop_front();
  queued_bytes_[*i] -= out.bytes.size();
  const double cost = cost_bits(out.bytes.size());
  tokens_bits_ -= cost;
  // What it borrowed (the link would have been idle otherwise) is not charged to its share.
  if (in_share) credit_bits_[*i] = std::max(0.0, credit_bits_[*i] - cost);
  ++stats_.sent_frames[*i];
  stats_.sent_bytes[*i] += out.bytes.size() + config_.added_at_send_bytes;
  return out;
}

std::optional<MonoTime> RateLimiter::next_ready(MonoTime now) {
  refill(now);
  const auto i = next_class();
  if (!i) return std::nullopt;
  const double missing = needed_bits(queues_[*i].front().size()) - tokens_bits_;
  if (missing <= 0.0) return now;
  const auto wait = std::chrono::duration<double>(missing / config_.bits_per_second);
  // Round up so that at the returned time the bucket really holds enough.
  return now + std::chrono::ceil<std::chrono::nanoseconds>(wait) + std::chrono::nanoseconds{1};
}

}  // namespace skytrack::link
