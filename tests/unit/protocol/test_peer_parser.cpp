// PeerStreamParser: the peer's datagrams are one stream, a stranger's datagram stands alone (issue 11:
// a stranger's frame start followed by the peer's real frame must not let the stranger's next datagram
// complete — and so be credited with — the peer's frame).
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/peer_parser.hpp"

using skytrack::protocol::Encoder;
using skytrack::protocol::Frame;
using skytrack::protocol::PeerStreamParser;
namespace msg = skytrack::protocol::msg;

namespace {
std::vector<std::uint8_t> heartbeat_bytes() {
  Encoder e{255, std::to_underlying(skytrack::protocol::MavComponent::MISSIONPLANNER)};
  msg::Heartbeat hb{};
  hb.type = std::to_underlying(skytrack::protocol::MavType::GCS);
  const auto f = e.encode(hb);
  return {f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size)};
}
// Feeds one datagram and returns how many frames came out of it.
int frames_in(PeerStreamParser& p, const std::vector<std::uint8_t>& bytes, bool from_peer) {
  int n = 0;
  p.feed(bytes, from_peer, [&](const Frame&) { ++n; });
  return n;
}
}  // namespace

TEST(PeerStreamParser, AStrangersFrameStartCannotSwallowThePeersFrame) {
  PeerStreamParser p;
  // A v2 header that announces 200 payload bytes and then stops: a parser that kept it would wait for
  // the next datagrams and find the peer's frame only when the stranger sends again.
  const std::vector<std::uint8_t> start{0xFD, 200, 0, 0, 0, 255, 190, 0, 0, 0, 1, 2, 3};
  EXPECT_EQ(frames_in(p, start, false), 0);
  EXPECT_EQ(frames_in(p, heartbeat_bytes(), true), 1) << "the peer's frame must come out with the peer's datagram";
  EXPECT_EQ(frames_in(p, std::vector<std::uint8_t>(250, 0x55), false), 0);
  EXPECT_EQ(p.stranger_datagrams(), 2U);
  EXPECT_EQ(p.stats().good, 1U);
}

TEST(PeerStreamParser, AStrangersDatagramGetsOnlyTheFramesWhollyInside) {
  PeerStreamParser p;
  auto two = heartbeat_bytes();
  const auto hb = heartbeat_bytes();
  two.insert(two.end(), hb.begin(), hb.begin() + 5);  // a whole frame and the start of another
  EXPECT_EQ(frames_in(p, two, false), 1);
  const std::vector<std::uint8_t> rest(hb.begin() + 5, hb.end());
  EXPECT_EQ(frames_in(p, rest, false), 0) << "the stranger's earlier bytes were kept";
  EXPECT_EQ(p.stranger_frames(), 1U);
}

TEST(PeerStreamParser, ThePeersFrameMaySpanItsDatagrams) {
  PeerStreamParser p;
  const auto hb = heartbeat_bytes();
  EXPECT_EQ(frames_in(p, {hb.begin(), hb.begin() + 7}, true), 0);
  EXPECT_EQ(frames_in(p, {hb.begin() + 7, hb.end()}, true), 1);
}
