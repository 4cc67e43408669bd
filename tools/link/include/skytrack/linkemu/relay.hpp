#pragma once
// Wires two opened endpoints to the two Directions on an EventLoop: reads from A feed a_to_b, whose
// due deliveries are written to B, and the reverse. Output that would block waits in a bounded
// backlog (then counts as output_blocked); a udpin side with nobody to reply to counts no_peer.
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "skytrack/linkemu/emulator_config.hpp"
#include "skytrack/linkemu/fault_model.hpp"
#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/event_loop.hpp"

namespace skytrack::link::emu {

// Per-direction seeds derived from the one printed seed (splitmix64), so each is replayable.
[[nodiscard]] std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

class Relay {
 public:
  Relay(EventLoop& loop, Transport& a, Transport& b, const EmulatorConfig& config, std::uint64_t seed,
        std::shared_ptr<spdlog::logger> log);
  ~Relay();
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  [[nodiscard]] expected<void, LinkError> start();
  // Two lines: "counters a_to_b: ..." and "counters b_to_a: ...".
  [[nodiscard]] std::string counters_text() const;
  [[nodiscard]] const DirectionCounters& a_to_b() const { return paths_[0].direction.counters(); }
  [[nodiscard]] const DirectionCounters& b_to_a() const { return paths_[1].direction.counters(); }
  // Set when an input end went away (serial unplugged); the loop has been stopped.
  [[nodiscard]] bool failed() const { return failed_; }

  static constexpr std::size_t kBacklogLimitBytes = 65536;

 private:
  struct Pending {
    Delivery delivery;
    std::size_t offset = 0;
  };
  struct Path {
    const char* name;
    Transport& in;
    Transport& out;
    Direction direction;
    std::deque<Pending> backlog;
    std::size_t backlog_bytes = 0;
    TimerId timer{};
  };

  void on_readable(Path& p);
  void service(Path& p);
  void write_out(Path& p, Delivery d);
  bool flush_backlog(Path& p);

  EventLoop& loop_;
  std::shared_ptr<spdlog::logger> log_;
  Path paths_[2];
  std::vector<std::uint8_t> read_buffer_;  // one for both sides: reads never overlap
  bool failed_ = false;
  bool warned_[2][kDropReasonCount] = {};
};

}  // namespace skytrack::link::emu
