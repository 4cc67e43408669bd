#include "skytrack/gcs/client/uplink_budget.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/messages.hpp"

namespace skytrack::gcs {

namespace {
// SKYTRACK_TEMPLATE_CHUNK: 7 bytes before the data (ids, index, length).
constexpr std::size_t kChunkHeaderBytes = 7;
constexpr std::size_t kMinChunkBytes = 16;
constexpr std::size_t kMaxChunkBytes = 200;
// The rest's periodic messages keep their period from this rate up.
constexpr double kRestFullRateBps = 9600.0;
}  // namespace

std::string_view to_string(UplinkClass c) {
  switch (c) {
    case UplinkClass::safety: return "safety";
    case UplinkClass::selection: return "selection";
    case UplinkClass::joystick: return "joystick";
    case UplinkClass::rest: return "rest";
  }
  return "?";
}

UplinkClass command_class(std::uint16_t mav_cmd) {
  switch (static_cast<protocol::MavCmd>(mav_cmd)) {
    case protocol::MavCmd::CAMERA_STOP_TRACKING:
    case protocol::MavCmd::DO_GIMBAL_MANAGER_PITCHYAW: return UplinkClass::safety;
    default: return UplinkClass::rest;
  }
}

UplinkBudget::UplinkBudget(const LinkSection& links, const UplinkBudgetSection& budget, bool signed_uplink)
    : bits_per_second_{links.uplink_bits_per_second},
      bits_per_byte_{static_cast<unsigned>(budget.bits_per_byte)},
      max_queue_s_{budget.max_queue_s},
      signature_bytes_{signed_uplink ? protocol::signature_len : 0} {
  shares_[std::to_underlying(UplinkClass::selection)] = budget.selection_share;
  shares_[std::to_underlying(UplinkClass::joystick)] = budget.joystick_share;
  shares_[std::to_underlying(UplinkClass::rest)] = budget.rest_share;
}

link::RateLimiterConfig UplinkBudget::limiter() const {
  link::RateLimiterConfig rl;
  rl.bits_per_second = bits_per_second_;
  rl.bits_per_byte = bits_per_byte_;
  // What may wait in the sender: max_queue_s of the rate (an empty queue still takes one frame of any size).
  const auto queue_bytes = static_cast<std::size_t>(max_queue_s_ * bits_per_second_ / bits_per_byte_);
  // A shallow bucket: a frame leaves when the one before it has (nearly) cleared the line, so nothing piles
  // up in the pass-through's own buffers; an idle line still takes a command at once.
  rl.bucket_depth_bytes = std::clamp<std::size_t>(queue_bytes / 10, 1, protocol::max_frame_len);
  rl.transfer_queue_bytes = std::max<std::size_t>(queue_bytes, 1);
  rl.bulk_queue_bytes = std::max<std::size_t>(queue_bytes, 1);
  rl.setpoint_queue_frames = 1;  // only the newest setpoint matters
  for (std::size_t i = 0; i < kUplinkClassCount; ++i) {
    rl.min_share[link::index(priority_of(static_cast<UplinkClass>(i)))] = shares_[i];
  }
  return rl;
}

std::chrono::nanoseconds UplinkBudget::wire_time(std::size_t frame_bytes) const {
  const double s = static_cast<double>(frame_bytes * bits_per_byte_) / bits_per_second_;
  return std::chrono::ceil<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

std::size_t UplinkBudget::setpoint_frame_bytes() const {
  return protocol::header_len_v2 + protocol::msg::GimbalManagerSetManualControl::MAX_LEN + protocol::checksum_len +
         signature_bytes_;
}

std::chrono::nanoseconds UplinkBudget::setpoint_interval(double max_rate_hz) const {
  const double share = shares_[std::to_underlying(UplinkClass::joystick)];
  const auto by_rate = std::chrono::duration<double>(1.0 / std::max(max_rate_hz, 1e-3));
  const auto one = std::chrono::duration<double>(wire_time(setpoint_frame_bytes()));
  const auto by_share = share > 0 ? one / share : one;
  return std::chrono::ceil<std::chrono::nanoseconds>(std::max(by_rate, by_share));
}

std::chrono::milliseconds UplinkBudget::ack_timeout(std::chrono::milliseconds configured) const {
  const std::size_t framing = protocol::header_len_v2 + protocol::checksum_len + signature_bytes_;
  const std::size_t command = framing + protocol::msg::CommandLong::MAX_LEN;
  const std::size_t chunk = framing + kChunkHeaderBytes + chunk_size();
  return configured + std::chrono::ceil<std::chrono::milliseconds>(2 * (wire_time(command) + wire_time(chunk)));
}

std::uint8_t UplinkBudget::chunk_size() const {
  const double frame_bytes = max_queue_s_ * bits_per_second_ / bits_per_byte_;
  const double overhead = static_cast<double>(protocol::header_len_v2 + protocol::checksum_len + signature_bytes_ +
                                              kChunkHeaderBytes);
  const double data = std::floor(frame_bytes - overhead);
  return static_cast<std::uint8_t>(std::clamp(data, static_cast<double>(kMinChunkBytes),
                                              static_cast<double>(kMaxChunkBytes)));
}

std::chrono::nanoseconds UplinkBudget::rest_period(std::chrono::nanoseconds at_full_rate) const {
  const double k = std::max(1.0, kRestFullRateBps / bits_per_second_);
  return std::chrono::ceil<std::chrono::nanoseconds>(std::chrono::duration<double>(at_full_rate) * k);
}

void ClassMeter::sample(const Counts& sent_bytes, MonoTime now) {
  samples_.emplace_back(now, sent_bytes);
  while (samples_.size() > 2 && now - samples_[1].first >= window_) samples_.pop_front();
}

std::array<double, kUplinkClassCount> ClassMeter::bits_per_second(unsigned bits_per_byte) const {
  std::array<double, kUplinkClassCount> out{};
  if (samples_.size() < 2) return out;
  const auto& [t0, first] = samples_.front();
  const auto& [t1, last] = samples_.back();
  const double s = seconds_between(t0, t1);
  if (!(s > 0)) return out;
  for (std::size_t i = 0; i < kUplinkClassCount; ++i) {
    out[i] = static_cast<double>((last[i] - first[i]) * bits_per_byte) / s;
  }
  return out;
}

std::string share_line(double budget_bps, const std::array<double, kUplinkClassCount>& class_bps) {
  // Short names: the console's status column is 38 characters wide.
  constexpr std::array<const char*, kUplinkClassCount> names{"stop", "select", "stick", "rest"};
  std::string out;
  for (std::size_t i = 0; i < kUplinkClassCount; ++i) {
    const double pct = budget_bps > 0 ? 100.0 * class_bps[i] / budget_bps : 0.0;
    out += std::string{i == 0 ? "" : " "} + names[i] + " " + std::to_string(static_cast<long>(std::lround(pct))) + "%";
  }
  return out;
}

}  // namespace skytrack::gcs
