#include <skytrack/protocol/paced_sender.hpp>
#include <skytrack/protocol/signing.hpp>

namespace skytrack::protocol {

link::RateLimiterConfig PacedSender::with_signature(link::RateLimiterConfig config, const Signer* signer) {
  config.added_at_send_bytes = signer != nullptr ? signature_len : 0;
  return config;
}

PacedSender::PacedSender(link::EventLoop& loop, link::Transport& out, link::RateLimiterConfig config,
                         std::uint8_t sysid, Signer* signer)
    : sysid_{sysid}, signer_{signer}, sender_{loop, out, with_signature(config, signer)} {
  sender_.set_on_leave([this](std::vector<std::uint8_t>& frame, link::Priority p) { on_leave(frame, p); });
}

expected<link::EnqueueResult, link::EnqueueError> PacedSender::send(std::uint8_t compid, const Message& message,
                                                                    link::Priority priority) {
  auto& encoder = encoders_.try_emplace(compid, sysid_, compid, signer_).first->second;
  const auto frame = encoder.prepare(message);
  return sender_.send(priority, frame.span());
}

void PacedSender::on_leave(std::vector<std::uint8_t>& frame, link::Priority priority) {
  // Only frames queued by send() are here, so the header names one of our encoders.
  const auto it = encoders_.find(frame[6]);
  if (it == encoders_.end() || !it->second.stamp(frame)) return;
  ++frames_sent_;
  if (on_sent_) on_sent_(frame, priority);
}

}  // namespace skytrack::protocol
