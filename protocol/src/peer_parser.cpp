#include <skytrack/protocol/peer_parser.hpp>

namespace skytrack::protocol {

void PeerStreamParser::feed(std::span<const std::uint8_t> bytes, bool from_peer,
                            const std::function<void(const Frame&)>& on_frame) {
  if (from_peer) {
    peer_.feed(bytes, on_frame);
    return;
  }
  ++stranger_datagrams_;
  StreamParser alone;  // its own bytes only, and nothing of them kept for later
  alone.push(bytes);
  alone.finish();
  while (auto f = alone.next()) {
    ++stranger_frames_;
    on_frame(*f);
  }
}

}  // namespace skytrack::protocol
