#pragma once
// Frames from a link that may hear from anyone (UDP), for the return-path rule (issue 11): the peer's
// bytes are one stream, so a frame may span its datagrams (a byte stream carried over UDP, a relay
// that cuts at MTU); a stranger's datagram is parsed on its own, so it can neither finish a frame the
// peer began nor be finished by the peer's bytes. Without this, a stranger could send the start of a
// frame just before the peer's real one and the next datagram — the stranger's again — would complete
// the real frame, which then authenticated that stranger's datagram and took the answers.
// Whether bytes came from the peer is the caller's to say (Transport::source_is_peer()).
#include <cstdint>
#include <functional>
#include <span>

#include <skytrack/protocol/parser.hpp>

namespace skytrack::protocol {

class PeerStreamParser {
 public:
  // Calls on_frame for each whole frame in `bytes`, one read()'s worth.
  void feed(std::span<const std::uint8_t> bytes, bool from_peer, const std::function<void(const Frame&)>& on_frame);

  // The peer's stream (sequence loss per sender, checksum failures, garbage).
  [[nodiscard]] const ParserStats& stats() const { return peer_.stats(); }
  // Strangers' datagrams: how many were parsed on their own, and their whole frames.
  [[nodiscard]] std::uint64_t stranger_datagrams() const { return stranger_datagrams_; }
  [[nodiscard]] std::uint64_t stranger_frames() const { return stranger_frames_; }

 private:
  StreamParser peer_;
  std::uint64_t stranger_datagrams_ = 0;
  std::uint64_t stranger_frames_ = 0;
};

}  // namespace skytrack::protocol
