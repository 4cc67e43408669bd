#pragma once
// Puts the PayloadStation (station.hpp: what the payload says and does) on the real links, on the main
// thread's event loop: reads the uplink (commands, joystick setpoints, templates from the pass-through) and
// the downlink socket (a ground station on UDP 14550 answers where our telemetry came from), parses each
// link's stream (a stranger's datagram on its own), checks signing, hands the messages that pass to the
// station, and sends what it says — on the uplink through the priority rate limiter, stamped (sequence,
// signature) as each frame leaves; on the downlink at once.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/logger.h>

#include <skytrack/payload/station.hpp>
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/paced_sender.hpp>
#include <skytrack/protocol/peer_parser.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/shared/transport.hpp>

namespace skytrack::payload {

// Per-link counters besides the signing checks (the link's Verifier counts those: VerifierStats), printed
// at exit and sent as SKYTRACK_LINK_STATS.
struct LinkCounters {
  std::uint64_t rx_bytes = 0;
  std::uint64_t rx_frames = 0;       // whole frames with a good checksum
  std::uint64_t accepted_unsigned = 0;  // without a key, signing not required: everything passes
  std::uint64_t refused_no_key = 0;  // signing required but no key loaded: everything is refused
  // Datagrams with no frame that passed, from someone other than the peer answers go to (UDP): they
  // change nothing, not even where answers go.
  std::uint64_t rx_from_strangers = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t tx_errors = 0;
};

struct GroundLinkSettings {
  StationSettings station;
  bool signing_required = true;
  double uplink_bits_per_second = 57600.0;
};

class GroundLink {
 public:
  // `key` absent: unsigned frames pass only when signing is not required. `uplink_signer` signs what
  // goes back through the pass-through, `downlink_signer` the telemetry and frames (nullptr = unsigned;
  // each link has its own signer, so its own link id and timestamp stream). All references must
  // outlive the GroundLink.
  GroundLink(GroundLinkSettings settings, link::EventLoop& loop, link::Transport& uplink,
             link::Transport& downlink, PayloadStation& station, std::optional<protocol::SigningKey> key,
             protocol::Signer* uplink_signer, protocol::Signer* downlink_signer);
  ~GroundLink();
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;

  // Watches both transports and starts the station's tick.
  [[nodiscard]] expected<void, link::LinkError> start();

  [[nodiscard]] const LinkCounters& counters(LinkId link) const { return counters_[index(link)]; }
  // The signature checker of a link (nullptr without a key), for keeping its replay state across restarts.
  [[nodiscard]] protocol::Verifier* verifier(LinkId link) { return verifiers_[index(link)].get(); }
  [[nodiscard]] std::string describe_counters() const;

 private:
  static constexpr std::size_t index(LinkId l) { return l == LinkId::uplink ? 0 : 1; }
  void on_readable(LinkId link);
  [[nodiscard]] bool passes_signing(const protocol::Frame& frame, LinkId link);
  void send(LinkId link, Component from, const protocol::Message& message, link::Priority priority);
  [[nodiscard]] protocol::msg::SkytrackLinkStats link_stats(LinkId link) const;
  [[nodiscard]] std::uint64_t accepted(LinkId link) const;
  [[nodiscard]] std::uint64_t refused(LinkId link) const;

  GroundLinkSettings settings_;
  link::EventLoop& loop_;
  std::array<link::Transport*, 2> transports_;
  PayloadStation& station_;
  std::array<protocol::PeerStreamParser, 2> parsers_;
  std::array<std::unique_ptr<protocol::Verifier>, 2> verifiers_;
  bool have_key_ = false;
  // The downlink's encoders per component (camera, gimbal): sequence numbers are per sender and link.
  // Its frames are written at once, so they are signed as they leave.
  std::array<std::unique_ptr<protocol::Encoder>, 2> downlink_encoders_;
  // The uplink's: queued by priority, stamped as they leave.
  std::unique_ptr<protocol::PacedSender> uplink_sender_;
  std::array<LinkCounters, 2> counters_;
  link::TimerId tick_timer_{};
  bool started_ = false;
};

}  // namespace skytrack::payload
