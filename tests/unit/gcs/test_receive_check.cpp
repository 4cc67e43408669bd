// What the ground station accepts from the payload (ReceiveCheck), on real frames from the protocol's
// encoder and signer, and how the counts reach the view and the event log (GroundStation).
#include <gtest/gtest.h>

#include <utility>

#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/client/receive_check.hpp"
#include "skytrack/protocol/parser.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;
namespace msg = protocol::msg;

const protocol::SigningKey kKey = protocol::SigningKey::from_passphrase("skytrack unit");
const protocol::SigningKey kWrongKey = protocol::SigningKey::from_passphrase("not the key");

// The bytes as they arrive, parsed back into a Frame (what GroundLink hands the check).
protocol::Frame parsed(const protocol::EncodedFrame& e) {
  protocol::StreamParser p;
  p.push(e.span());
  auto f = p.next();
  EXPECT_TRUE(f.has_value());
  return *f;
}

msg::SkytrackTrackerStatus status(std::uint32_t frame_id) {
  msg::SkytrackTrackerStatus s;
  s.frame_id = frame_id;
  s.state = std::to_underlying(protocol::SkytrackTrackerState::TRACKING);
  return s;
}

class ReceiveCheckTest : public ::testing::Test {
 protected:
  FakeClock clock;
  protocol::Signer payload_signer = std::move(*protocol::Signer::create(kKey, 1, clock));
  protocol::Signer forger = std::move(*protocol::Signer::create(kWrongKey, 1, clock));
  protocol::Encoder payload{1, 100, &payload_signer};
  protocol::Encoder forged{1, 100, &forger};
  protocol::Encoder plain{1, 100};
};

TEST_F(ReceiveCheckTest, WithoutAKeyEverythingPassesUncounted) {
  ReceiveCheck check{std::nullopt, true, clock};
  EXPECT_FALSE(check.verifying());
  EXPECT_TRUE(check.check(ReceivePath::downlink, parsed(plain.encode(status(1)))));
  EXPECT_TRUE(check.check(ReceivePath::downlink, parsed(forged.encode(status(2)))));
  EXPECT_EQ(check.stats().accepted_signed + check.stats().accepted_unsigned + check.stats().rejected(), 0u);
}

TEST_F(ReceiveCheckTest, GoodFramesPassWrongKeyReplayAndUnsignedAreRefusedByReason) {
  ReceiveCheck check{kKey, true, clock};
  ASSERT_TRUE(check.verifying());
  const auto good = parsed(payload.encode(status(1)));
  EXPECT_TRUE(check.check(ReceivePath::downlink, good));
  clock.advance(10ms);
  EXPECT_TRUE(check.check(ReceivePath::downlink, parsed(payload.encode(status(2)))));

  auto r = check.check(ReceivePath::downlink, parsed(forged.encode(status(3))));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), protocol::Rejection::bad_signature);
  r = check.check(ReceivePath::downlink, good);  // captured and sent again
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), protocol::Rejection::replay);
  r = check.check(ReceivePath::downlink, parsed(plain.encode(status(4))));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), protocol::Rejection::unsigned_frame);

  const auto s = check.stats();
  EXPECT_EQ(s.accepted_signed, 2u);
  EXPECT_EQ(s.bad_signature, 1u);
  EXPECT_EQ(s.replay, 1u);
  EXPECT_EQ(s.unsigned_frame, 1u);
  EXPECT_EQ(s.accepted_unsigned, 0u);
}

TEST_F(ReceiveCheckTest, AFrameFromBeforeAMinuteAgoOnANewStreamIsTooOld) {
  ReceiveCheck check{kKey, true, clock};
  const auto old = parsed(payload.encode(status(1)));
  clock.advance(61s);
  auto r = check.check(ReceivePath::downlink, old);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), protocol::Rejection::too_old);
}

TEST_F(ReceiveCheckTest, EachReceivePathKeepsItsOwnReplayState) {
  ReceiveCheck check{kKey, true, clock};
  const auto f = parsed(payload.encode(status(1)));
  EXPECT_TRUE(check.check(ReceivePath::downlink, f));
  // The same stream on the other path is another link: its state starts afresh.
  EXPECT_TRUE(check.check(ReceivePath::uplink_return, f));
  EXPECT_FALSE(check.check(ReceivePath::uplink_return, f));
  EXPECT_EQ(check.stats(ReceivePath::downlink)->accepted_signed, 1u);
  EXPECT_EQ(check.stats(ReceivePath::uplink_return)->replay, 1u);
  EXPECT_EQ(check.stats().accepted_signed, 2u);
}

TEST_F(ReceiveCheckTest, AcceptingUnsignedStillRefusesBadSignaturesAndCountsTheUnsigned) {
  ReceiveCheck check{kKey, false, clock};
  EXPECT_FALSE(check.require_signed());
  EXPECT_TRUE(check.check(ReceivePath::downlink, parsed(plain.encode(status(1)))));
  EXPECT_FALSE(check.check(ReceivePath::downlink, parsed(forged.encode(status(2)))));
  EXPECT_EQ(check.stats().accepted_unsigned, 1u);
  EXPECT_EQ(check.stats().bad_signature, 1u);
}

TEST_F(ReceiveCheckTest, LaterTimestampsMoveOurUplinkSignerForward) {
  FakeClock behind{clock.wall_now() - 30s - 1h};  // a FakeClock starts 1 h after its wall start
  ASSERT_LT(behind.wall_now(), clock.wall_now());
  auto ours = std::move(*protocol::Signer::create(kKey, 1, behind));
  ReceiveCheck check{kKey, true, behind, &ours};
  EXPECT_TRUE(check.check(ReceivePath::uplink_return, parsed(payload.encode(status(1)))));
  EXPECT_GE(ours.last_timestamp(), payload_signer.last_timestamp());
}

// --- the view and the events ---

class RxSigningView : public ::testing::Test {
 protected:
  std::size_t events_with(const std::string& needle) const {
    std::size_t n = 0;
    for (const auto& e : gs.view().events) n += e.find(needle) != std::string::npos;
    return n;
  }
  FakeClock clock;
  GcsConfig config;
  GroundStation gs{config, clock};
};

TEST_F(RxSigningView, CountsReachTheViewAndRefusalsAreLoggedOncePerDecade) {
  protocol::VerifierStats s;
  s.accepted_signed = 50;
  gs.note_rx_signing(true, true, s);
  EXPECT_TRUE(gs.view().link.rx_verified);
  EXPECT_EQ(gs.view().link.rx_signing.accepted_signed, 50u);
  EXPECT_EQ(events_with("refused"), 0u);
  for (std::uint64_t n = 1; n <= 150; ++n) {
    s.bad_signature = n;
    gs.note_rx_signing(true, true, s);
  }
  EXPECT_EQ(gs.view().link.rx_signing.bad_signature, 150u);
  EXPECT_EQ(events_with("bad_signature"), 3u);  // at 1, 10 and 100
  s.replay = 2;  // two at once: one line
  gs.note_rx_signing(true, true, s);
  EXPECT_EQ(events_with("refused 2 frame(s) from the payload side: replay"), 1u);
}

TEST_F(RxSigningView, UnsignedDownlinkAcceptedWithAKeyIsSaidOnce) {
  protocol::VerifierStats s;
  s.accepted_unsigned = 1;
  gs.note_rx_signing(true, false, s);
  s.accepted_unsigned = 40;
  gs.note_rx_signing(true, false, s);
  EXPECT_EQ(events_with("downlink unsigned"), 1u);
  EXPECT_FALSE(gs.view().link.rx_require_signed);
}

}  // namespace
}  // namespace skytrack::gcs
