#pragma once
// The uplink's budget (issue 12). Everything the ground station sends goes through the autopilot's
// payload pass-through, a few kbit/s shared by four classes, in this order of priority:
//
//   safety     stop tracking, stop or centre the gimbal          first, always (rare, and it must get through)
//   selection  selections and template chunks                    share uplink_budget.shares.selection
//   joystick   manual-control setpoints                          share .joystick, and its rate capped by it
//   rest       heartbeats, time sync, discovery, parameters,     share .rest, so heartbeats never stop
//              other commands                                    (the payload drops a silent station after 3 s)
//
// A class gets at least its share when all want more, and uses what the others leave (link::RateLimiter's
// guaranteed shares). The budget also sizes what goes into the sender by time, not count: its queues hold
// at most max_queue_s of the rate, a template chunk is cut so one frame holds the line at most that long
// (at 2400 bit/s a full 232-byte chunk would be 1 s in which a stop command waits), and the periodic rest
// (time sync, discovery) slows down on slow links so the heartbeats fit in the rest's share.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/rate_limiter.hpp"

namespace skytrack::gcs {

struct LinkSection;
struct UplinkBudgetSection;

enum class UplinkClass : std::uint8_t { safety = 0, selection = 1, joystick = 2, rest = 3 };
inline constexpr std::size_t kUplinkClassCount = 4;
[[nodiscard]] std::string_view to_string(UplinkClass c);
// The limiter's queue a class goes through (one each, in the same order).
[[nodiscard]] constexpr link::Priority priority_of(UplinkClass c) {
  constexpr std::array<link::Priority, kUplinkClassCount> map{link::Priority::command, link::Priority::transfer,
                                                             link::Priority::setpoint, link::Priority::bulk};
  return map[static_cast<std::size_t>(c)];
}
// The class of a COMMAND_LONG: safety for stopping the tracker and pointing (centring) the gimbal — what
// an operator does when something goes wrong — rest for the others.
[[nodiscard]] UplinkClass command_class(std::uint16_t mav_cmd);

class UplinkBudget {
 public:
  UplinkBudget(const LinkSection& links, const UplinkBudgetSection& budget, bool signed_uplink);

  [[nodiscard]] double bits_per_second() const { return bits_per_second_; }
  [[nodiscard]] unsigned bits_per_byte() const { return bits_per_byte_; }
  [[nodiscard]] double share(UplinkClass c) const { return shares_[static_cast<std::size_t>(c)]; }
  // The limiter's configuration: the rate, the shares, queues bounded to max_queue_s of the rate.
  [[nodiscard]] link::RateLimiterConfig limiter() const;
  // Time one frame of `bytes` (signature included when signed) holds the line.
  [[nodiscard]] std::chrono::nanoseconds wire_time(std::size_t frame_bytes) const;
  // The shortest interval between two joystick setpoints: `max_rate_hz`, or what the joystick's share
  // carries, whichever is slower.
  [[nodiscard]] std::chrono::nanoseconds setpoint_interval(double max_rate_hz) const;
  // Template data bytes per chunk so that one chunk frame holds the line at most max_queue_s (16..200).
  [[nodiscard]] std::uint8_t chunk_size() const;
  // A period of the periodic rest (time sync, discovery) stretched on slow links: `at_full_rate` at
  // 9600 bit/s and faster, proportionally longer below.
  [[nodiscard]] std::chrono::nanoseconds rest_period(std::chrono::nanoseconds at_full_rate) const;
  // How long to wait for a COMMAND_ACK before resending: `configured` (commands.ack_timeout_ms) plus what
  // the slow line adds to the round trip — the command and its answer each behind one template chunk —
  // so that at 2400 bit/s a command that is on its way is not sent again (a resend costs the line too).
  [[nodiscard]] std::chrono::milliseconds ack_timeout(std::chrono::milliseconds configured) const;
  // Bytes of one joystick setpoint frame on the wire (GIMBAL_MANAGER_SET_MANUAL_CONTROL).
  [[nodiscard]] std::size_t setpoint_frame_bytes() const;

 private:
  double bits_per_second_;
  unsigned bits_per_byte_;
  double max_queue_s_;
  std::size_t signature_bytes_;
  std::array<double, kUplinkClassCount> shares_{};
};

// What each class really sent, as bit/s over the last `window` (for the console's LINK pane).
class ClassMeter {
 public:
  using Counts = std::array<std::uint64_t, kUplinkClassCount>;
  explicit ClassMeter(std::chrono::nanoseconds window = std::chrono::seconds{5}) : window_{window} {}
  // `sent_bytes`: cumulative bytes on the wire per class (the limiter's counters), as of `now`.
  void sample(const Counts& sent_bytes, MonoTime now);
  [[nodiscard]] std::array<double, kUplinkClassCount> bits_per_second(unsigned bits_per_byte) const;

 private:
  std::chrono::nanoseconds window_;
  std::deque<std::pair<MonoTime, Counts>> samples_;
};

// "stop 0% select 62% stick 0% rest 31%": what each class (safety, selection, joystick, rest) used of
// the budget, in percent.
[[nodiscard]] std::string share_line(double budget_bps, const std::array<double, kUplinkClassCount>& class_bps);

}  // namespace skytrack::gcs
