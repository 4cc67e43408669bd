// Issue 6's bad input: from the ground (each answered with a clear rejection while tracking goes on at its
// frame rate) and bad files at start-up (a clear error naming the problem, non-zero exit, no hang).
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "skytrack/protocol/crc.hpp"
#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr std::uint8_t kCamera = std::to_underlying(protocol::MavComponent::CAMERA);

std::optional<msg::SkytrackTemplateAck> upload_raw(MavPeer& peer, std::uint16_t id, std::uint16_t w, std::uint16_t h,
                                                   const std::vector<std::uint8_t>& bytes, std::uint32_t crc) {
  const msg::SkytrackTemplateBegin b{.target_system = 1, .target_component = kCamera, .transfer_id = id, .width = w,
                                     .height = h, .byte_count = static_cast<std::uint32_t>(bytes.size()), .crc32 = crc,
                                     .chunk_size = 200,
                                     .chunk_count = static_cast<std::uint16_t>((bytes.size() + 199) / 200),
                                     .flags = std::to_underlying(protocol::SkytrackTemplateFlags::START_TRACKING)};
  peer.send(b);
  for (std::uint16_t i = 0; i < b.chunk_count && bytes.size() <= 200U * 64U; ++i) {
    const std::size_t n = std::min<std::size_t>(200, bytes.size() - i * 200U);
    msg::SkytrackTemplateChunk c{.target_system = 1, .target_component = kCamera, .transfer_id = id, .chunk_index = i,
                                 .data_len = static_cast<std::uint8_t>(n)};
    std::copy_n(bytes.begin() + i * 200, n, c.data.begin());
    peer.send(c);
  }
  return peer.wait_message<msg::SkytrackTemplateAck>(
      8s, [&](const auto& a) { return a.transfer_id == id && a.status != 0; });
}

}  // namespace

TEST(EndToEnd, BadInputFromTheGroundIsRejectedAndTrackingGoesOn) {
  SystemOptions o;
  o.seed = 621;
  o.autonomous = true;
  o.uplink_through_link = false;
  System sys{o};
  ASSERT_TRUE(sys.wait_for_autonomous_tracking());
  auto& peer = sys.peer();
  const auto before = statuses(peer, peer.mark() > 50 ? peer.mark() - 50 : 0);
  const float fps_before = before.empty() ? 0.f : before.back().fps;

  // A template of zero variance: arrives whole, then is refused for what it is.
  const std::vector<std::uint8_t> flat(16 * 16, 128);
  auto flat_ack = upload_raw(peer, 501, 16, 16, flat, protocol::crc32(flat));
  ASSERT_TRUE(flat_ack);
  EXPECT_EQ(flat_ack->status, std::to_underlying(protocol::SkytrackTransferStatus::REJECTED_ZERO_VARIANCE));
  // One larger than the frame (the camera is 640x480).
  std::vector<std::uint8_t> big(500 * 400);
  auto big_ack = upload_raw(peer, 502, 500, 400, big, protocol::crc32(big));
  ASSERT_TRUE(big_ack);
  EXPECT_EQ(big_ack->status, std::to_underlying(protocol::SkytrackTransferStatus::REJECTED_SIZE));

  // Selections: outside the frame, and on a frame the payload never had.
  auto sel = selection(1, 0xFFFFFF00, 10, 10, 20, 20);
  peer.send(sel);
  auto unknown = peer.wait_message<msg::SkytrackSelectionResult>(5s, [](const auto& r) { return r.request_id == 1; });
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->result, std::to_underlying(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME));
  const auto latest = statuses(peer).back();
  sel.request_id = 2;
  sel.frame_id = latest.frame_id;
  sel.x = 630;
  sel.y = 470;
  sel.width = 60;
  sel.height = 60;
  peer.send(sel);
  auto outside = peer.wait_message<msg::SkytrackSelectionResult>(5s, [](const auto& r) { return r.request_id == 2; });
  ASSERT_TRUE(outside);
  EXPECT_NE(outside->result, std::to_underlying(protocol::SkytrackSelectionStatus::ACCEPTED))
      << "a box outside the frame was accepted";

  // A malformed, truncated byte stream, and a 10x flood of joystick setpoints.
  std::mt19937 rng{621};
  std::vector<std::uint8_t> junk(3000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
  junk[100] = 0xFD;
  junk[101] = 40;
  peer.send_raw(junk);
  const msg::GimbalManagerSetManualControl stick{.target_system = 1,
                                                 .target_component = std::to_underlying(protocol::MavComponent::GIMBAL),
                                                 .pitch = NAN, .yaw = NAN, .pitch_rate = 0.f, .yaw_rate = 0.2f};
  for (int i = 0; i < 600; ++i) {  // 200 Hz for 3 s, where a joystick streams 20 Hz
    peer.send(stick);
    if (i % 10 == 0) peer.pump();
    std::this_thread::sleep_for(5ms);
  }
  const auto from = peer.mark();
  peer.idle(3s);
  const auto after = statuses(peer, from);
  ASSERT_FALSE(after.empty()) << sys.payload().stderr_text();
  std::cout << "bad input: fps before " << fps_before << ", after the flood " << after.back().fps << "\n";
  EXPECT_GT(after.back().fps, 0.7f * fps_before);
  EXPECT_TRUE(sys.payload().running());
}

TEST(EndToEnd, BadFilesAtStartUpGiveAClearErrorAndANonZeroExit) {
  TempDir dir;
  const auto payload = program("skytrack-payload").string();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream{dir / name} << text;
    return (dir / name).string();
  };
  struct Case {
    std::string what;
    std::vector<std::string> argv;
    std::string must_name;
  };
  const std::vector<Case> cases{
      {"broken YAML", {payload, "--config", write("broken.yaml", "camera: {uri: \"sim:\"\n  gimbal: [")}, "broken.yaml"},
      {"unknown key", {payload, "--config", write("unknown.yaml", "camera: {uri: \"sim:\"}\nflux_capacitor: 1\n")}, "flux_capacitor"},
      {"missing camera", {payload, "--config", write("nocam.yaml", "camera: {uri: \"file:/nonexistent/video.avi\"}\n")}, "/nonexistent/video.avi"},
      {"missing template",
       {payload, "--config", write("notpl.yaml", "mode: {template: \"/nonexistent/car.png\", autostart: true}\n")},
       "/nonexistent/car.png"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.argv, 30s);
    EXPECT_FALSE(r.timed_out) << c.what << ": hung";
    EXPECT_NE(r.exit_code, 0) << c.what;
    EXPECT_LT(r.exit_code, 128) << c.what << ": crashed\n" << r.err;
    EXPECT_NE((r.out + r.err).find(c.must_name), std::string::npos) << c.what << ": the message does not name it:\n" << r.err;
  }
  // The ground station with a session folder it cannot write: reported at once, naming the folder; the
  // mission still runs its link (here it finds no payload and fails at its timeout, non-zero). A mission
  // that waits 2 s for the payload, not the demo's 30: the wait is not what this checks.
  const std::string mission = write("no_payload.yaml", "name: no_payload\nsteps:\n  - wait_for_payload: {timeout_s: 2}\n");
  Process gcs{"gcs-unwritable",
              {program("skytrack-gcs").string(), "--session", "/proc/skytrack-no-such-place/session", "run", mission},
              dir.path()};
  EXPECT_TRUE(gcs.wait_for_output("/proc/skytrack-no-such-place", 15s)) << gcs.stderr_text();
  const auto code = gcs.wait(90s);
  ASSERT_TRUE(code) << "the ground station hung";
  EXPECT_NE(*code, 0);
  EXPECT_LT(*code, 128) << gcs.stderr_text();
}
