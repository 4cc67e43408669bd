// Issue 11 item 1 in skytrack-link (a real process on 127.0.0.1): its udpin side answers only a sender
// whose datagram held an authenticated frame, and drops (and counts) what anyone else sends, so a
// stranger takes neither the answers nor the emulated line. With --key, authenticated = verified
// (signature and timestamp: a captured frame sent again from elsewhere does not pass); without one, a
// good MAVLink checksum.
#include <gtest/gtest.h>

#include <utility>
#include <csignal>
#include <iostream>
#include <random>
#include <regex>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/test/transport_wait.hpp"
#include "skytrack/test/udp.hpp"

using namespace std::chrono_literals;
using skytrack::link::UdpTransport;
using skytrack::test::loopback_udp;
using skytrack::test::read_some;
namespace protocol = skytrack::protocol;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr std::uint32_t kSeed = 1111;
constexpr int kReceiveBufferBytes = 1 << 20;

// The relay between a ground station and an attacker (both sending to A) and a payload (B's target).
struct Rig {
  skytrack::test::TempDir dir{"skytrack-link-return"};
  std::uint16_t a_port = skytrack::test::free_udp_port();
  std::unique_ptr<UdpTransport> payload = loopback_udp(0, std::nullopt, kReceiveBufferBytes);
  std::unique_ptr<UdpTransport> ground = loopback_udp(0, a_port, kReceiveBufferBytes);
  std::unique_ptr<UdpTransport> attacker = loopback_udp(0, a_port, kReceiveBufferBytes);
  std::unique_ptr<skytrack::test::Process> link;

  explicit Rig(const std::vector<std::string>& extra) {
    std::vector<std::string> argv{skytrack::test::program("skytrack-link").string(),
                                  "-a", "udpin:127.0.0.1:" + std::to_string(a_port),
                                  "-b", "udp:127.0.0.1:" + std::to_string(payload->local_address().port),
                                  "--seed", std::to_string(kSeed)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    link = std::make_unique<skytrack::test::Process>("skytrack-link", argv, dir.path());
    EXPECT_TRUE(link->wait_for_output("skytrack-link ready", 20s)) << link->stderr_text();
  }
  // The payload answers through the relay's B socket; true when the ground station got it.
  bool answer_reaches_ground(std::uint8_t tag) {
    const auto b = payload->last_source();
    if (!b) return false;
    const std::vector<std::uint8_t> answer{0xAA, tag};
    if (!payload->send_to(answer, *b)) return false;
    return read_some(*ground, 3000ms) == answer;
  }
  std::uint64_t strangers_dropped() {
    link->signal(SIGINT);
    EXPECT_TRUE(link->wait(10s));
    const std::regex re{"counters a_to_b:[^\\n]* strangers_dropped=([0-9]+)"};
    std::smatch m;
    const std::string out = link->stdout_text();
    return std::regex_search(out, m, re) ? std::stoull(m[1].str()) : ~0ULL;
  }
};

std::vector<std::uint8_t> garbage(std::mt19937& rng) {
  std::vector<std::uint8_t> g(20 + rng() % 200);
  for (auto& b : g) b = static_cast<std::uint8_t>(rng());
  if (rng() % 2) g[0] = protocol::magic_v2;  // looks like the start of a frame
  return g;
}

msg::Heartbeat gcs_heartbeat() {
  msg::Heartbeat hb{};
  hb.type = std::to_underlying(protocol::MavType::GCS);
  hb.autopilot = std::to_underlying(protocol::MavAutopilot::INVALID);
  return hb;
}

}  // namespace

TEST(SkytrackLinkReturnPath, WithAKeyOnlyAVerifiedSenderIsAnsweredAndStrangersAreDropped) {
  std::cout << "seed=" << kSeed << "\n";
  skytrack::SystemClock clock;
  skytrack::test::TempDir keys;
  const auto key = protocol::SigningKey::from_passphrase("return path");
  ASSERT_TRUE(key.save(keys / "k.key"));
  Rig rig{{"--key", (keys / "k.key").string()}};
  std::mt19937 rng{kSeed};
  auto signer = std::move(*protocol::Signer::create(key, 1, clock));
  protocol::Encoder ground_enc{255, 190, &signer};
  protocol::Encoder plain{255, 190};

  // Before the ground station: garbage and unsigned frames from the attacker reach nobody.
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.attacker->write(garbage(rng)));
  ASSERT_TRUE(rig.attacker->write(plain.encode(gcs_heartbeat()).span()));
  EXPECT_TRUE(read_some(*rig.payload, 300ms).empty()) << "a stranger's datagram went through";

  // A frame start just before the ground station's real frame, then more bytes: were the two senders'
  // bytes one stream, the attacker's second datagram would complete the real frame and be credited.
  const std::vector<std::uint8_t> start{protocol::magic_v2, 200, 0, 0, 0, 255, 190, 0, 0, 0, 1, 2, 3};
  ASSERT_TRUE(rig.attacker->write(start));
  const auto captured = ground_enc.encode(gcs_heartbeat());
  ASSERT_TRUE(rig.ground->write(captured.span()));
  EXPECT_EQ(read_some(*rig.payload, 3000ms).size(), captured.size);
  ASSERT_TRUE(rig.attacker->write(std::vector<std::uint8_t>(250, 0x55)));
  EXPECT_TRUE(rig.answer_reaches_ground(1));

  // The attacker again: garbage, unsigned, and the ground's own signed frame replayed from its address.
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.attacker->write(garbage(rng)));
  ASSERT_TRUE(rig.attacker->write(plain.encode(gcs_heartbeat()).span()));
  ASSERT_TRUE(rig.attacker->write(captured.span()));
  EXPECT_TRUE(read_some(*rig.payload, 300ms).empty()) << "a stranger's datagram went through";
  EXPECT_TRUE(rig.answer_reaches_ground(2)) << "the answers left the ground station";
  EXPECT_TRUE(read_some(*rig.attacker, 300ms).empty()) << "the attacker received an answer";

  // The ground station's own datagrams always pass, even ones that do not verify (faults are the link's).
  ASSERT_TRUE(rig.ground->write(plain.encode(gcs_heartbeat()).span()));
  EXPECT_FALSE(read_some(*rig.payload, 3000ms).empty());
  EXPECT_EQ(rig.strangers_dropped(), 25U);  // 2 x (10 garbage + 1 unsigned), the split frame's 2, 1 replay
}

TEST(SkytrackLinkReturnPath, WithoutAKeyAGoodChecksumIsWhatAuthenticates) {
  std::cout << "seed=" << kSeed << "\n";
  Rig rig{{}};
  std::mt19937 rng{kSeed};
  protocol::Encoder plain{255, 190};
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.attacker->write(garbage(rng)));
  EXPECT_TRUE(read_some(*rig.payload, 300ms).empty());
  ASSERT_TRUE(rig.ground->write(plain.encode(gcs_heartbeat()).span()));
  EXPECT_FALSE(read_some(*rig.payload, 3000ms).empty());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.attacker->write(garbage(rng)));
  EXPECT_TRUE(rig.answer_reaches_ground(1));
  EXPECT_TRUE(read_some(*rig.attacker, 300ms).empty()) << "the attacker received an answer";
  EXPECT_EQ(rig.strangers_dropped(), 20U);
}
