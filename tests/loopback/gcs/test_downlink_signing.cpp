// What the ground station receives is checked when it has the key: the console in tmux and its session
// folder against the scripted payload, which signs both links as skytrack-payload does, while this test
// plays an attacker on the same UDP port — frames with the wrong key, unsigned frames and replayed
// genuine frames — and then, as the control that shows the port reaches the ground station at all, one
// correctly signed frame.
#include <utility>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

#include "gcs_harness.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/udp.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;
namespace msg = protocol::msg;

constexpr std::uint32_t kForgedFrameId = 999999;
constexpr std::uint32_t kControlFrameId = 888888;

std::filesystem::path make_key(const skytrack::test::TempDir& dir) {
  const auto key = dir / "k.key";
  auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "keygen", "--out", key.string()}, 30s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return key;
}

// Each test's own key, made by `skytrack-gcs keygen` as an operator makes it, in a folder of its own.
class DownlinkSigning : public ::testing::Test {
 protected:
  // The key itself, for the frames the test signs (captured, replayed and control frames).
  [[nodiscard]] protocol::SigningKey loaded_key() const {
    auto k = protocol::SigningKey::load(key_file);
    if (!k) throw std::runtime_error("cannot load " + key_file.string());
    return std::move(*k);
  }
  skytrack::test::TempDir keys{"skytrack-gcs-keys"};
  std::filesystem::path key_file = make_key(keys);
};

std::unique_ptr<link::UdpTransport> socket_to(std::uint16_t port) { return skytrack::test::loopback_udp(0, port); }

// A telemetry picture nothing genuine sends: LOST at 99 fps on frame 999999, the gimbal at yaw 90 deg,
// and a warning in the event log.
msg::SkytrackTrackerStatus forged_status(std::uint32_t frame_id,
                                         protocol::SkytrackTrackerState state = protocol::SkytrackTrackerState::LOST) {
  msg::SkytrackTrackerStatus s;
  s.frame_id = frame_id;
  s.state = std::to_underlying(state);
  s.frame_width = 320;
  s.frame_height = 240;
  s.x = 5;
  s.y = 5;
  s.fps = 99;
  s.latency_ms = 1;
  return s;
}
msg::GimbalDeviceAttitudeStatus forged_attitude() {
  msg::GimbalDeviceAttitudeStatus a;
  a.q = {0.70710678f, 0, 0, 0.70710678f};  // yaw 90 deg
  a.gimbal_device_id = 154;
  return a;
}
msg::Statustext forged_text() {
  msg::Statustext t;
  t.severity = std::to_underlying(protocol::MavSeverity::CRITICAL);
  protocol::wire::set_text(t.text, "FORGED-EVENT");
  return t;
}

std::vector<std::string> console_args(const PeerHarness& h, const std::filesystem::path& key) {
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"--key", key.string(), "console", "--no-joystick", "--graphics", "symbols"});
  return argv;
}

TEST_F(DownlinkSigning, ForgedTelemetryChangesNothingShownOrRecordedAndIsCountedByReason) {
  const auto key = loaded_key();
  PeerHarness h{{"--key", key_file.string()}};
  Tmux t{console_args(h, key_file)};
  ASSERT_TRUE(t.wait_for("downlink UP", 30s)) << t.screen();
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  ASSERT_TRUE(t.wait_for(" rx verified ", 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for("25.0 fps", 10s)) << t.screen();

  SystemClock clock;
  auto attacker = socket_to(h.downlink_port());
  auto wrong_signer = std::move(*protocol::Signer::create(protocol::SigningKey::from_passphrase("not the key"), 1, clock));
  protocol::Encoder wrong_cam{1, 100, &wrong_signer}, wrong_gimbal{1, 154, &wrong_signer};
  protocol::Encoder plain_cam{1, 100}, plain_gimbal{1, 154};
  // Genuine frames "captured off the air" a few seconds ago, on the payload's own downlink stream
  // (system 1, camera 100, link 1): signed with the real key, older than what the station has accepted.
  FakeClock earlier{std::chrono::system_clock::now() - 5s - 1h};  // a FakeClock starts 1 h after its wall start
  auto captured_signer = std::move(*protocol::Signer::create(key, 1, earlier));
  protocol::Encoder captured_cam{1, 100, &captured_signer}, captured_gimbal{1, 154, &captured_signer};

  const std::vector<std::string> forged_on_screen{"99.0 fps", "TRACKER LOST", "frame #" + std::to_string(kForgedFrameId),
                                                  "yaw 90.0", "FORGED-EVENT"};
  constexpr int kRounds = 20;
  for (int round = 0; round < kRounds; ++round) {
    for (auto* e : {&wrong_cam, &plain_cam, &captured_cam}) {
      (void)attacker->write(e->encode(forged_status(kForgedFrameId)).span());
      (void)attacker->write(e->encode(forged_text()).span());
    }
    for (auto* e : {&wrong_gimbal, &plain_gimbal, &captured_gimbal}) (void)attacker->write(e->encode(forged_attitude()).span());
    earlier.advance(1ms);
    std::this_thread::sleep_for(100ms);
    const auto screen = t.screen();
    for (const auto& s : forged_on_screen) ASSERT_EQ(screen.find(s), std::string::npos) << "shown: " << s << "\n" << screen;
  }
  // 3 frames of each kind per round.
  const std::string counts = "badsig " + std::to_string(3 * kRounds) + " replay " + std::to_string(3 * kRounds) +
                             " unsig " + std::to_string(3 * kRounds);
  EXPECT_TRUE(t.wait_for(" rx refused " + std::to_string(9 * kRounds), 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for(counts, 10s)) << t.screen();

  // The control: the same kind of frame, signed with the real key on a fresh stream (link 9), now.
  auto good_signer = std::move(*protocol::Signer::create(key, 9, clock));
  protocol::Encoder good_cam{1, 100, &good_signer};
  const auto control = forged_status(kControlFrameId, protocol::SkytrackTrackerState::COASTING);
  (void)attacker->write(good_cam.encode(control).span());
  std::this_thread::sleep_for(500ms);
  t.keys({"q"});
  ASSERT_TRUE(t.wait_exit(20s)) << t.screen();

  const auto folder = h.dir() / "session";
  const std::string csv = slurp(folder / "telemetry.csv");
  EXPECT_EQ(csv.find("," + std::to_string(kForgedFrameId) + ","), std::string::npos) << "a forged status was recorded";
  EXPECT_EQ(csv.find(",LOST,"), std::string::npos) << "a forged state was recorded";
  EXPECT_NE(csv.find("," + std::to_string(kControlFrameId) + ","), std::string::npos)
      << "the correctly signed control frame did not arrive: the test's frames cannot reach the station";
  // The last row carries the counters: ... rx_refused_unsigned, rx_refused_bad_signature, rx_refused_replay, too_old.
  const auto last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(last.find(std::to_string(3 * kRounds) + "," + std::to_string(3 * kRounds) + "," +
                      std::to_string(3 * kRounds) + ",0\n"),
            std::string::npos)
      << last;
  const std::string events = slurp(folder / "events.log");
  EXPECT_EQ(events.find("FORGED-EVENT"), std::string::npos) << events;
  EXPECT_NE(events.find("from the payload side: bad_signature"), std::string::npos) << events;
  EXPECT_NE(events.find("from the payload side: replay"), std::string::npos) << events;
  EXPECT_NE(events.find("from the payload side: unsigned"), std::string::npos) << events;
  // The recorded MAVLink log holds only what was accepted.
  const auto replay = skytrack::test::run(
      {skytrack::test::program("skytrack-gcs").string(), "replay", (folder / "session.tlog").string()}, 60s);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(replay.out.find("," + std::to_string(kForgedFrameId) + ","), std::string::npos);
  EXPECT_NE(replay.out.find("," + std::to_string(kControlFrameId) + ","), std::string::npos);
}

skytrack::test::RunResult wait_for_payload(const PeerHarness& h, const std::filesystem::path& key,
                                           std::vector<std::string> extra = {}) {
  const auto mission = h.dir() / "m.yaml";
  std::ofstream{mission} << "steps:\n  - wait_for_payload: {timeout_s: 5}\n";
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"--key", key.string()});
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.insert(argv.end(), {"run", mission.string()});
  return skytrack::test::run(argv, 60s);
}

TEST_F(DownlinkSigning, AnUnsignedDownlinkIsRefusedWithAKeyUnlessAllowedAndThenShown) {
  {
    PeerHarness h{{"--key", key_file.string(), "--sign-downlink", "no"}};
    const auto r = wait_for_payload(h, key_file);
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("from the payload side: unsigned"), std::string::npos) << r.err;
  }
  {
    PeerHarness h{{"--key", key_file.string(), "--sign-downlink", "no"}};
    const auto r = wait_for_payload(h, key_file, {"--accept-unsigned"});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("downlink unsigned"), std::string::npos) << r.err;
    const auto events = slurp(h.dir() / "session" / "events.log");
    EXPECT_NE(events.find("received frames verified, unsigned accepted"), std::string::npos) << events;
  }
  {
    PeerHarness h{{"--key", key_file.string()}};  // signs: accepted as it is
    const auto r = wait_for_payload(h, key_file);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_EQ(r.err.find("refused"), std::string::npos) << r.err;
  }
}

TEST_F(DownlinkSigning, TheConsoleSaysDownlinkUnsignedWhenItAcceptsUnsignedFrames) {
  PeerHarness h{{"--key", key_file.string(), "--sign-downlink", "no"}};
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"--key", key_file.string(), "--accept-unsigned", "console", "--no-joystick"});
  Tmux t{argv};
  ASSERT_TRUE(t.wait_for("downlink UP", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("DOWNLINK UNSIGNED", 10s)) << t.screen();
  const std::regex counts{R"(rx verified (\d+) signed (\d+) unsig)"};
  std::smatch m;
  std::string screen = t.screen();
  ASSERT_TRUE(std::regex_search(screen, m, counts)) << screen;
  EXPECT_GT(std::stoul(m[1]), 0u) << "the acks through the pass-through are signed";
  EXPECT_GT(std::stoul(m[2]), 0u) << screen;
  t.keys({"q"});
}

// The replay state outlives the ground station: a telemetry frame it accepted, replayed byte for byte to a
// restarted ground station (same key, same state beside it), is refused. The control: with the state files
// deleted before a third run, the same replay is accepted — what a forgetful ground station would do.
TEST_F(DownlinkSigning, ARestartedGroundStationStillRefusesAReplayOfWhatItAcceptedBefore) {
  const auto key = loaded_key();
  PeerHarness h{{"--key", key_file.string()}};
  const auto mission = h.dir() / "hold.yaml";
  std::ofstream{mission} << "steps:\n  - wait_for_payload: {timeout_s: 10}\n  - hold: {duration_s: 2}\n";
  SystemClock clock;
  auto sender = socket_to(h.downlink_port());
  // A genuine frame on its own stream (link 9), as if captured off the air during the first run.
  auto signer = std::move(*protocol::Signer::create(key, 9, clock));
  protocol::Encoder cam{1, 100, &signer};
  constexpr std::uint32_t kCaptured = 777001;
  const auto captured = cam.encode(forged_status(kCaptured, protocol::SkytrackTrackerState::COASTING));

  // Runs the mission; while it holds, sends `frames`; returns the session's telemetry.csv.
  int run_no = 0;
  auto run_with = [&](const std::vector<std::vector<std::uint8_t>>& frames) {
    auto argv = h.gcs_args();
    const auto session = h.dir() / ("session-" + std::to_string(++run_no));
    argv.back() = session.string();  // --session
    argv.insert(argv.end(), {"--key", key_file.string(), "run", mission.string()});
    skytrack::test::Process gcs{"gcs-" + std::to_string(run_no), argv, h.dir().path()};
    EXPECT_TRUE(gcs.wait_for_output("hold", 20s)) << gcs.stderr_text();
    std::this_thread::sleep_for(300ms);
    for (const auto& f : frames) (void)sender->write(f);
    const auto code = gcs.wait(30s);
    EXPECT_EQ(code, 0) << gcs.stderr_text();
    return slurp(session / "telemetry.csv");
  };
  const std::vector<std::uint8_t> captured_bytes(captured.span().begin(), captured.span().end());
  const std::string first = run_with({captured_bytes});
  ASSERT_NE(first.find("," + std::to_string(kCaptured) + ","), std::string::npos)
      << "the genuine frame was not accepted by the first run: the test cannot tell anything";

  constexpr std::uint32_t kFresh = 777002;  // the control of the second run: a later frame of that stream
  const auto fresh = cam.encode(forged_status(kFresh, protocol::SkytrackTrackerState::COASTING));
  const std::vector<std::uint8_t> fresh_bytes(fresh.span().begin(), fresh.span().end());
  const std::string second = run_with({captured_bytes, fresh_bytes});
  EXPECT_EQ(second.find("," + std::to_string(kCaptured) + ","), std::string::npos)
      << "the restarted ground station took a replay of a frame its previous run had accepted";
  EXPECT_NE(second.find("," + std::to_string(kFresh) + ","), std::string::npos) << "a genuine later frame was refused";

  for (const char* suffix : {".gcs-state.downlink-streams", ".gcs-state.return-streams"}) {
    ASSERT_TRUE(std::filesystem::exists(key_file.string() + suffix)) << suffix;
    std::filesystem::remove(key_file.string() + suffix);
  }
  const std::string third = run_with({captured_bytes});
  EXPECT_NE(third.find("," + std::to_string(kCaptured) + ","), std::string::npos)
      << "with its replay state gone the ground station should have taken the replay (the control)";
}

}  // namespace
}  // namespace skytrack::gcs::test
