#pragma once
// Puts a GroundStation on real links, inside the event loop (nothing here blocks):
//   downlink  (udpin:0.0.0.0:14550)  telemetry and sampled frames in
//   uplink    (udp:127.0.0.1:14555 or serial:DEV:BAUD)  commands, setpoints, template chunks out through a
//             priority token bucket at the pass-through's bit rate (protocol::PacedSender), signed when a
//             key is configured — as each frame leaves, so timestamps rise in the order on the wire;
//             the payload's acks come back on it too
// With a key loaded, every received frame passes ReceiveCheck first (signature, replay, unsigned policy);
// a refused frame is counted and goes no further: not decoded, not shown, not recorded. Every frame sent
// and every accepted frame received is offered to the session log (which strips signatures). A dead
// link is an event and a counter, never an exception or a stall.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/client/receive_check.hpp"
#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/paced_sender.hpp"
#include "skytrack/protocol/peer_parser.hpp"
#include "skytrack/protocol/replay_state.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/event_loop.hpp"

namespace skytrack::gcs {

class GroundLink {
 public:
  // Opens both endpoints and registers with the loop; errors name the endpoint and the reason.
  [[nodiscard]] static expected<std::unique_ptr<GroundLink>, std::string> open(const GcsConfig& config,
                                                                               link::EventLoop& loop,
                                                                               GroundStation& station);
  ~GroundLink();
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;

  // Every frame, as bytes, both ways (for the tlog). `outgoing` tells the direction.
  void set_frame_tap(std::function<void(std::span<const std::uint8_t>, bool outgoing)> tap) { tap_ = std::move(tap); }

  [[nodiscard]] bool signing() const { return signer_.has_value(); }
  [[nodiscard]] const ReceiveCheck& receive_check() const { return *check_; }
  [[nodiscard]] const protocol::ParserStats& downlink_stats() const { return down_parser_.stats(); }
  [[nodiscard]] const protocol::ParserStats& uplink_stats() const { return up_parser_.stats(); }
  [[nodiscard]] std::uint64_t frames_sent() const { return sender_->frames_sent(); }
  // Datagrams in which nothing passed the receive check, from an address that is not the link's peer.
  [[nodiscard]] std::uint64_t datagrams_from_strangers() const { return datagrams_from_strangers_; }
  [[nodiscard]] std::string describe() const;
  // The local UDP port of the downlink (useful with udpin:...:0).
  [[nodiscard]] std::optional<std::uint16_t> downlink_port() const;

 private:
  GroundLink(const GcsConfig& config, link::EventLoop& loop, GroundStation& station);
  void on_readable(link::Transport& t, protocol::PeerStreamParser& parser, ReceivePath path, bool& error_reported,
                   const char* name);
  void send(const protocol::Message& m, link::Priority p);
  void pump_bulk();
  void every_tick();

  GcsConfig config_;
  link::EventLoop& loop_;
  GroundStation& station_;
  std::optional<link::OpenEndpoint> down_;
  std::optional<link::OpenEndpoint> up_;
  std::unique_ptr<protocol::PacedSender> sender_;
  std::optional<protocol::Signer> signer_;
  std::unique_ptr<ReceiveCheck> check_;
  std::unique_ptr<protocol::ReplayState> replay_state_;  // after check_: saved and gone before its verifiers
  protocol::PeerStreamParser down_parser_;
  protocol::PeerStreamParser up_parser_;
  link::TimerId tick_timer_{};
  link::TimerId bulk_timer_{};
  std::function<void(std::span<const std::uint8_t>, bool)> tap_;
  std::uint64_t send_refused_ = 0;
  std::uint64_t datagrams_from_strangers_ = 0;
  bool down_error_reported_ = false;
  bool up_error_reported_ = false;
  bool send_error_reported_ = false;
};

}  // namespace skytrack::gcs
