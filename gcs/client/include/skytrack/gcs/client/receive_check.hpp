#pragma once
// What the ground station accepts from the payload, before anything is decoded, shown or recorded.
//
// With no key loaded nothing is checked (every frame passes, none is counted). With a key, each receive
// path has its own protocol::Verifier (replay state per (sysid, compid, link id) stream, MAVLink 2
// signing rules): the fast downlink (telemetry, sampled frames) and the answers that come back through
// the pass-through on the uplink. Signed frames are always verified; unsigned frames are refused when
// `require_signed` (config signing.downlink_require_signed, the default: the payload signs everything
// it sends once it has a key) and otherwise accepted and counted, so the console can say "downlink
// unsigned" (a third-party camera that does not sign).
#include <optional>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::gcs {

enum class ReceivePath : std::uint8_t {
  downlink,       // UDP telemetry and frames
  uplink_return,  // acks and answers through the pass-through
};

class ReceiveCheck {
 public:
  // `adopt`: our uplink signer, moved forward by later timestamps seen on accepted frames (may be null).
  ReceiveCheck(std::optional<protocol::SigningKey> key, bool require_signed, const Clock& clock,
               protocol::Signer* adopt = nullptr);

  // Accepts or refuses (and counts) one frame that arrived on `path`.
  [[nodiscard]] expected<void, protocol::Rejection> check(ReceivePath path, const protocol::Frame& frame);

  [[nodiscard]] bool verifying() const { return down_.has_value(); }
  [[nodiscard]] bool require_signed() const { return require_signed_; }
  // Both paths added up (all zero when not verifying).
  [[nodiscard]] protocol::VerifierStats stats() const;
  [[nodiscard]] const protocol::VerifierStats* stats(ReceivePath path) const;
  // The verifier of a path (null when not verifying), for keeping its replay state across restarts.
  [[nodiscard]] protocol::Verifier* verifier(ReceivePath path);

 private:
  bool require_signed_;
  std::optional<protocol::Verifier> down_;
  std::optional<protocol::Verifier> up_;
};

}  // namespace skytrack::gcs
