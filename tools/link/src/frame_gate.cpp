#include "frame_gate.hpp"

#include "skytrack/protocol/peer_parser.hpp"
#include "skytrack/protocol/signing.hpp"

namespace skytrack::link::emu {
namespace {

// One side's state: its parser (the peer's datagrams are a stream, a stranger's stand alone) and verifier.
class FrameGate {
 public:
  FrameGate(const std::optional<protocol::SigningKey>& key, const Clock& clock) {
    if (key) verifier_.emplace(*key, protocol::SigningPolicy::require_signed, clock);
  }
  bool operator()(std::span<const std::uint8_t> datagram, bool from_peer) {
    bool authenticated = false;
    parser_.feed(datagram, from_peer, [&](const protocol::Frame& f) {
      if (!verifier_ || verifier_->check(f)) authenticated = true;
    });
    return authenticated;
  }

 private:
  protocol::PeerStreamParser parser_;
  std::optional<protocol::Verifier> verifier_;
};

Gate gate(const std::optional<protocol::SigningKey>& key, const Clock& clock) {
  auto g = std::make_shared<FrameGate>(key, clock);
  return [g](std::span<const std::uint8_t> datagram, bool from_peer) { return (*g)(datagram, from_peer); };
}

}  // namespace

expected<Gates, std::string> make_gates(const EmulatorConfig& config, const Clock& clock) {
  if (config.return_path == ReturnPath::any) return Gates{};
  std::optional<protocol::SigningKey> key;
  if (!config.key_file.empty()) {
    auto loaded = protocol::SigningKey::load(config.key_file);
    if (!loaded) return unexpected("key_file " + config.key_file + ": " + std::string{protocol::to_string(loaded.error())});
    key = *loaded;
  }
  return Gates{gate(key, clock), gate(key, clock)};
}

}  // namespace skytrack::link::emu
