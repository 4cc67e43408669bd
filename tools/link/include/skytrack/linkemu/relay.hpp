#pragma once
// Wires two opened endpoints to the two Directions on an EventLoop: reads from A feed a_to_b, whose
// due deliveries are written to B, and the reverse. Output that would block waits in a bounded
// backlog (then counts as output_blocked); a udpin side with nobody to reply to counts no_peer.
//
// The return path (issue 11): a datagram side answers only a sender the side's gate vouched for — a
// datagram in which a frame authenticated (skytrack-link's gate: verified with the key, or without one,
// a good checksum). A datagram from anyone else (a stranger: not the side's peer) is dropped before the
// fault model, so it takes neither the answers nor the emulated line's bandwidth, and is counted
// (strangers_dropped, on the counters line of the direction it came in on). The peer's own datagrams
// always pass: the gate only looks, frames are relayed unchanged. Without a gate a side adopts every
// sender and passes everything (return_path: any, for byte streams that are not MAVLink).
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <span>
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

// Whether a datagram holds an authenticated frame; `from_peer`: it came from the side's peer (whose
// datagrams form one stream, where a stranger's stands alone: protocol::PeerStreamParser). Stateful (a
// verifier's replay state): it sees every datagram read from its side.
using Gate = std::function<bool(std::span<const std::uint8_t> datagram, bool from_peer)>;
struct Gates {
  Gate a;  // datagrams read from A
  Gate b;  // datagrams read from B
};

class Relay {
 public:
  Relay(EventLoop& loop, Transport& a, Transport& b, const EmulatorConfig& config, std::uint64_t seed,
        std::shared_ptr<spdlog::logger> log, Gates gates = {});
  ~Relay();
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  [[nodiscard]] expected<void, LinkError> start();
  // Two lines: "counters a_to_b: ..." and "counters b_to_a: ...".
  [[nodiscard]] std::string counters_text() const;
  [[nodiscard]] const DirectionCounters& a_to_b() const { return paths_[0].direction.counters(); }
  [[nodiscard]] const DirectionCounters& b_to_a() const { return paths_[1].direction.counters(); }
  // Datagrams dropped because nothing in them authenticated and their sender was not the peer.
  [[nodiscard]] std::uint64_t strangers_dropped_from_a() const { return paths_[0].strangers_dropped; }
  [[nodiscard]] std::uint64_t strangers_dropped_from_b() const { return paths_[1].strangers_dropped; }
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
    Gate gate;  // for `in`; empty: every sender is adopted
    std::uint64_t strangers_dropped = 0;
  };

  void on_readable(Path& p);
  [[nodiscard]] bool admit(Path& p, std::span<const std::uint8_t> datagram);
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
