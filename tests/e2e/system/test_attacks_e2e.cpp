// Issue 6's security and link-fault scenarios: signing on (the default), an attacker on the same UDP
// path as the ground station, and a serial link that corrupts, inserts and loses bytes inside frames.
#include <gtest/gtest.h>

#include <csignal>
#include <random>
#include <utility>

#include "skytrack/test/counters.hpp"
#include "skytrack/protocol/frame.hpp"
#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

msg::CommandLong stop_tracking() {
  return command_to(protocol::MavComponent::CAMERA, protocol::MavCmd::CAMERA_STOP_TRACKING);
}
msg::CommandLong point_gimbal(float pitch_deg, float yaw_deg) {
  auto c = command_to(protocol::MavComponent::GIMBAL, protocol::MavCmd::DO_GIMBAL_MANAGER_PITCHYAW);
  c.param1 = pitch_deg;
  c.param2 = yaw_deg;
  c.param3 = NAN;
  c.param4 = NAN;
  return c;
}
msg::SkytrackTemplateBegin template_begin() {
  return {.target_system = 1, .target_component = std::to_underlying(protocol::MavComponent::CAMERA),
          .transfer_id = 900, .width = 16, .height = 16, .byte_count = 256, .chunk_size = 200, .chunk_count = 2,
          .flags = std::to_underlying(protocol::SkytrackTemplateFlags::START_TRACKING)};
}

// Asks for the payload's link counters until they come (the request crosses the faulty uplink).
std::optional<msg::SkytrackLinkStats> request_link_stats(MavPeer& peer, protocol::SkytrackLinkId which) {
  auto ask = command_to(protocol::MavComponent::CAMERA, protocol::MavCmd::REQUEST_MESSAGE);
  ask.param1 = static_cast<float>(msg::SkytrackLinkStats::ID);
  for (int attempt = 0; attempt < 10; ++attempt) {
    const auto from = peer.mark();
    peer.send(ask);
    if (auto s = peer.wait_message<msg::SkytrackLinkStats>(
            1s, [which](const auto& m) { return m.link == std::to_underlying(which); }, from))
      return s;
  }
  return std::nullopt;
}

std::unique_ptr<link::UdpTransport> attacker_socket(std::uint16_t to_port) {
  link::UdpOptions o;
  o.bind = *link::resolve_ipv4("127.0.0.1", 0);
  o.remote = *link::resolve_ipv4("127.0.0.1", to_port);
  return std::move(*link::UdpTransport::open(o));
}

}  // namespace

TEST(EndToEnd, AttackerFramesChangeNothingAndAreCountedByReason) {
  SystemOptions o;
  o.seed = 611;
  o.autonomous = true;
  o.uplink_flags = {"--rate-bps", "57600"};
  System sys{o};
  ASSERT_TRUE(sys.wait_for_autonomous_tracking());
  auto& peer = sys.peer();

  SystemClock clock;
  auto attacker = attacker_socket(sys.ground_up_target());
  // Frames "captured off the air": signed with the real key on the operator's own stream (sysid 255,
  // compid 190, link 1) but older than what the payload has since accepted from it.
  auto captured_signer = std::move(*protocol::Signer::create(e2e_key(), 1, clock));
  protocol::Encoder captured{255, 190, &captured_signer};
  const auto old_stop = captured.encode(stop_tracking());
  const auto old_move = captured.encode(point_gimbal(-30, 60));
  const auto old_begin = captured.encode(template_begin());
  peer.idle(1500ms);  // the operator keeps talking (heartbeats): its stream's timestamp moves past them
  peer.send(gcs_heartbeat());
  peer.idle(1s);

  auto wrong_signer = std::move(*protocol::Signer::create(protocol::SigningKey::from_passphrase("not the key"), 1, clock));
  protocol::Encoder wrong{255, 190, &wrong_signer};
  protocol::Encoder plain{255, 190};
  int tried = 0;
  for (int round = 0; round < 5; ++round) {
    for (const auto& f : {plain.encode(stop_tracking()), plain.encode(point_gimbal(-30, 60)), plain.encode(template_begin()),
                          wrong.encode(stop_tracking()), wrong.encode(point_gimbal(-30, 60)), wrong.encode(template_begin())}) {
      (void)attacker->write(f.span());
      ++tried;
    }
    for (const auto* f : {&old_stop, &old_move, &old_begin}) {
      (void)attacker->write(f->span());
      ++tried;
    }
    peer.idle(300ms);
  }
  const auto from = peer.mark();
  peer.idle(3s);
  const auto after = statuses(peer, from);
  ASSERT_FALSE(after.empty());
  int tracking = 0;
  for (const auto& s : after) tracking += s.state == kStateTracking;
  EXPECT_GT(tracking, static_cast<int>(after.size() * 8 / 10)) << "an attacker's stop took effect";
  for (const auto& r : peer.received()) {
    if (auto ack = r.frame.as<msg::CommandAck>()) {
      EXPECT_NE(ack->result, std::to_underlying(protocol::MavResult::ACCEPTED)) << "an attacker's command was accepted";
    }
    if (auto a = r.frame.as<msg::SkytrackTemplateAck>()) {
      EXPECT_NE(a->transfer_id, 900) << "an attacker's upload was answered";
    }
  }
  sys.payload().signal(SIGINT);
  const auto code = sys.payload().wait(15s);
  ASSERT_TRUE(code);
  const auto log = sys.payload().stderr_text();
  const auto c = uplink_refusals(log);
  ASSERT_GE(c.accepted, 0) << "exit " << *code << ", no counters in:\n" << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
  std::cout << "attack: tried " << tried << " frames; refused unsigned " << c.unsigned_frames << ", bad signature "
            << c.bad_signature << ", replay " << c.replay << ", too old " << c.too_old << "\n";
  EXPECT_EQ(c.unsigned_frames, 15);
  EXPECT_EQ(c.bad_signature, 15);
  EXPECT_EQ(c.replay + c.too_old, 15);
}

TEST(EndToEnd, CorruptingSerialLinkExecutesNoWrongCommandAndCountsBadFrames) {
  SystemOptions o;
  o.seed = 612;
  // About a fifth of the frames mangled on the serial line up: bytes changed, added and lost inside them
  // (the answers come back clean: a 260-byte CAMERA_INFORMATION, sent once, would rarely survive).
  o.uplink_flags = {"--direction", "a_to_b", "--rate-bps", "57600", "--corrupt-pct", "0.25", "--insert-pct", "0.15",
                    "--loss-pct", "0.1"};
  System sys{o};
  ASSERT_TRUE(sys.wait_for_payload());
  auto& peer = sys.peer();
  // Ask for one thing many times over a link that mangles a fifth of the frames: every answer must be the
  // answer to what was really sent (REQUEST_MESSAGE of CAMERA_INFORMATION), never anything else.
  auto req = command_to(protocol::MavComponent::CAMERA, protocol::MavCmd::REQUEST_MESSAGE);
  req.param1 = static_cast<float>(msg::CameraInformation::ID);
  for (int i = 0; i < 40; ++i) {
    req.confirmation = static_cast<std::uint8_t>(i);
    peer.send(req);
    peer.idle(150ms);
  }
  peer.idle(2s);
  int infos = 0, acks = 0;
  for (const auto& r : peer.received()) {
    if (auto a = r.frame.as<msg::CommandAck>()) {
      ++acks;
      EXPECT_EQ(a->command, std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE));
      EXPECT_EQ(a->result, std::to_underlying(protocol::MavResult::ACCEPTED));
    }
    if (r.frame.as<msg::CameraInformation>()) ++infos;
  }
  // Repeats of one request are answered from the command table (ACK again, information once).
  EXPECT_GT(acks, 10);
  EXPECT_GE(infos, 1);
  std::cout << "corrupting link: " << acks << " acks (all ACCEPTED for REQUEST_MESSAGE), " << infos
            << " CAMERA_INFORMATION for 40 requests\n";

  // Corrupted frames fail the CRC (or the signature) and are counted, never executed: the payload's own
  // uplink counters say so (SKYTRACK_LINK_STATS, asked for over the same mangling link), against what
  // the link says it mangled.
  const auto uplink_stats = request_link_stats(peer, protocol::SkytrackLinkId::UPLINK);
  ASSERT_TRUE(uplink_stats) << "no SKYTRACK_LINK_STATS for the uplink";
  sys.link("link-up").signal(SIGUSR1);
  ASSERT_TRUE(sys.link("link-up").wait_for_output("damaged_frames=", 5s));
  const auto damaged = link_counter(sys.link("link-up").stdout_text() + sys.link("link-up").stderr_text(), "a_to_b",
                                    "damaged_frames");
  std::cout << "the link mangled " << damaged << " frames on the way up; the payload counted " << uplink_stats->rx_bad_crc
            << " bad CRC, " << uplink_stats->rx_rejected << " refused\n";
  ASSERT_GT(damaged, 5U) << "the link mangled nothing: the test proves nothing";
  EXPECT_GT(uplink_stats->rx_bad_crc, 0U);
  // A frame with a byte changed, lost or added inside fails the CRC (or, in the signature, is refused);
  // one with a byte added only after its end is intact.
  EXPECT_GE(uplink_stats->rx_bad_crc + uplink_stats->rx_rejected, damaged / 2);
}
