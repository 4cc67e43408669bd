#pragma once
// Starts the real skytrack-payload on free ports with a config written for the test, and a MavPeer
// to drive it; both stop when the fixture goes out of scope.
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <skytrack/protocol/signing.hpp>
#include <skytrack/test/paths.hpp>
#include <skytrack/test/ports.hpp>
#include <skytrack/test/process.hpp>

#include <skytrack/transfer/template_upload.hpp>

#include "mav_peer.hpp"

namespace skytrack::test {

inline protocol::SigningKey test_key() {
  std::array<std::uint8_t, 32> k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x5A ^ (i * 7));
  return protocol::SigningKey{k};
}

struct PayloadRun {
  explicit PayloadRun(const std::string& extra_yaml = {}, std::vector<std::string> extra_args = {},
                      bool give_peer_the_key = true)
      : down_port{free_udp_port()}, up_port{free_udp_port()} {
    const auto key_path = dir / "test.key";
    (void)test_key().save(key_path);
    const auto cfg = dir / "payload.yaml";
    std::ofstream{cfg} << "camera: { uri: \"sim:\" }\n"
                       << "gimbal: { backend: sim }\n"
                       << "links:\n"
                       << "  downlink: \"udp:127.0.0.1:" << down_port << "\"\n"
                       << "  uplink: \"udpin:127.0.0.1:" << up_port << "\"\n"
                       << "  uplink_bps: 1000000\n"
                       << "signing: { key_file: \"" << key_path.string() << "\" }\n"
                       << "stats: { print_interval_s: 0 }\n"
                       << extra_yaml;
    peer = std::make_unique<MavPeer>(down_port, up_port,
                                     give_peer_the_key ? std::optional<protocol::SigningKey>{test_key()}
                                                       : std::nullopt);
    std::vector<std::string> argv{program("skytrack-payload").string(), "--config", cfg.string(),
                                  "--truth-csv", (dir / "truth.csv").string()};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    process = std::make_unique<Process>("payload", argv, dir.path());
  }
  ~PayloadRun() {
    if (process && process->running()) process->stop();
  }
  // Waits for the first heartbeat on the downlink: the payload is up. The uplink peer says hello
  // with a heartbeat, so the payload's udpin socket knows where to answer.
  bool ready(std::chrono::milliseconds timeout = std::chrono::seconds{30}) {
    const bool ok = peer->wait_message<protocol::msg::Heartbeat>(timeout).has_value();
    if (!ok) {
      ADD_FAILURE() << "payload did not start:\n" << process->stderr_text();
    }
    return ok;
  }
  TempDir dir{"skytrack-payload-test"};
  std::uint16_t down_port;
  std::uint16_t up_port;
  std::unique_ptr<MavPeer> peer;
  std::unique_ptr<Process> process;
};

// Uploads a template to the payload with the real sender; checks how it ended.
inline void upload(MavPeer& peer, const transfer::TemplateImage& image, std::uint16_t id, transfer::UploadState want,
                   protocol::SkytrackTransferStatus want_status = protocol::SkytrackTransferStatus::IN_PROGRESS,
                   const transfer::SenderConfig& config = {}) {
  using namespace std::chrono_literals;
  namespace msg = protocol::msg;
  SystemClock clock;
  auto sender = transfer::make_sender(image, id, config, clock.now());
  ASSERT_TRUE(sender);
  const auto end = clock.now() + 30s;
  std::size_t seen = peer.mark();
  while (sender->state() == transfer::UploadState::InProgress && clock.now() < end) {
    while (auto out = sender->next(clock.now())) {
      std::visit([&peer](const auto& x) { peer.send(x); }, *out);
    }
    peer.idle(10ms);
    for (; seen < peer.received().size(); ++seen) {
      if (auto a = peer.received()[seen].frame.as<msg::SkytrackTemplateAck>()) sender->on_ack(*a, clock.now());
    }
  }
  EXPECT_EQ(sender->state(), want);
  if (want == transfer::UploadState::Rejected) {
    EXPECT_EQ(sender->remote_status(), want_status);
  }
}

}  // namespace skytrack::test
