// The real skytrack-payload against a standard MAVLink peer written with node-mavlink (standard_peer.js), the
// independent implementation: as an autopilot's gimbal manager it drives the payload in gimbal.role: device
// with GIMBAL_DEVICE_SET_ATTITUDE and sees the simulated gimbal get there; as a ground station's camera client
// it starts tracking with CAMERA_TRACK_RECTANGLE (COMMAND_LONG) and CAMERA_TRACK_POINT (COMMAND_INT), sees the
// lock in CAMERA_TRACKING_IMAGE_STATUS, and stops it with CAMERA_STOP_TRACKING. In device role the payload's own
// tracking goes through that manager too (GIMBAL_MANAGER_SET_PITCHYAW), and outlives the ground station.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "system.hpp"

namespace skytrack::test {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

struct NodePeer {
  std::filesystem::path node;
  std::filesystem::path script;
};
std::optional<NodePeer> node_peer() {
  const auto node = find_on_path("node");
  const auto dir = source_dir() / "tests" / "conformance";
  if (!node || !std::filesystem::exists(dir / "node_modules" / "node-mavlink")) return std::nullopt;
  return NodePeer{*node, dir / "ecosystem" / "standard_peer.js"};
}

std::vector<Json> lines_of(const std::string& text) {
  std::vector<Json> out;
  std::stringstream in{text};
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(Json::parse(line));
  }
  return out;
}

SystemOptions standard_peer_options(const std::string& gimbal_yaml) {
  SystemOptions o;
  o.uplink_through_link = false;  // the peer talks to the payload's uplink port directly
  o.signing_required = false;     // node-mavlink's signing timestamps repeat within a millisecond
  o.gimbal_yaml = gimbal_yaml;
  return o;
}

TEST(StandardPeer, AutopilotGimbalManagerPointsTheDeviceRolePayload) {
  const auto peer = node_peer();
  if (!peer) GTEST_SKIP() << "skipped: node or tests/conformance/node_modules missing (tools/setup-debian.sh)";
  System sys{standard_peer_options("{ backend: sim, role: device, manager: { system: 1, component: 1 } }")};
  constexpr double pitch_deg = -20.0;
  constexpr double yaw_deg = 30.0;
  const auto r = run({peer->node.string(), peer->script.string(), "manager", std::to_string(sys.payload_uplink_port()),
                      std::to_string(sys.ground_down_port()), std::to_string(pitch_deg), std::to_string(yaw_deg), "8"},
                     30s);
  ASSERT_EQ(r.exit_code, 0) << r.err << "\npayload:\n" << sys.payload().stderr_text();
  const auto got = lines_of(r.out);
  std::vector<Json> settled;
  bool info = false;
  for (const auto& m : got) {
    ASSERT_NE(m["msg"], "GIMBAL_MANAGER_STATUS") << "a device behind an autopilot is not a manager";
    if (m["msg"] == "GIMBAL_DEVICE_INFORMATION") {
      info = true;
      EXPECT_EQ(m["compid"], 154);
      EXPECT_EQ(m["device_id"], 0) << "a separate device component names itself 0";
    }
    if (m["msg"] == "GIMBAL_DEVICE_ATTITUDE_STATUS" && m["t"].get<double>() > 6.0) settled.push_back(m);
  }
  EXPECT_TRUE(info) << "no GIMBAL_DEVICE_INFORMATION for the manager's REQUEST_MESSAGE";
  ASSERT_FALSE(settled.empty()) << r.out << "\npayload:\n" << sys.payload().stderr_text();
  double worst_pitch = 0, worst_yaw = 0;
  for (const auto& m : settled) {
    EXPECT_EQ(m["device_id"], 0);
    EXPECT_NEAR(m["pitch_deg"].get<double>(), pitch_deg, 1.0) << "at t=" << m["t"];
    EXPECT_NEAR(m["yaw_deg"].get<double>(), yaw_deg, 1.0) << "at t=" << m["t"];
    worst_pitch = std::max(worst_pitch, std::abs(m["pitch_deg"].get<double>() - pitch_deg));
    worst_yaw = std::max(worst_yaw, std::abs(m["yaw_deg"].get<double>() - yaw_deg));
  }
  std::cout << settled.size() << " attitude statuses after 6 s: worst error pitch " << worst_pitch << " deg, yaw "
            << worst_yaw << " deg\n";
}

// Device role, autonomous tracking (stored template, autostart): the payload asks the manager to point and the
// manager's GIMBAL_DEVICE_SET_ATTITUDE is what moves the gimbal; a ground station beats for the first 30 requests
// (1 s of tracking) and falls silent (link lost 1 s later), and for 90 more (3 s) the car stays in the middle of
// the picture through the manager.
TEST(StandardPeer, DeviceRoleTrackingAsksTheManagerToPointAndOutlivesTheGroundLink) {
  const auto peer = node_peer();
  if (!peer) GTEST_SKIP() << "skipped: node or tests/conformance/node_modules missing (tools/setup-debian.sh)";
  auto o = standard_peer_options("{ backend: sim, role: device, manager: { system: 1, component: 1 } }");
  o.autonomous = true;
  o.extra_yaml = "watchdogs: { gcs_timeout_ms: 1000 }\n";
  System sys{o};
  const auto r = run({peer->node.string(), peer->script.string(), "relay", std::to_string(sys.payload_uplink_port()),
                      std::to_string(sys.ground_down_port()), "30", "90", "20"},
                     40s);
  (void)sys.payload().stop();  // the truth ends with the manager (without it the device holds and the car leaves)
  ASSERT_EQ(r.exit_code, 0) << r.err << "\npayload:\n" << sys.payload().stderr_text();
  int configures = 0, requests = 0, after_loss = 0, bad = 0;
  bool lost = false;
  double max_yaw = 0;
  for (const auto& m : lines_of(r.out)) {
    if (m["msg"] == "DO_GIMBAL_MANAGER_CONFIGURE" && m["compid"] == 100 && m["params"][0] == -2 && m["params"][4] == 154) {
      ++configures;
    }
    if (m["msg"] == "STATUSTEXT" && m["text"].get<std::string>().find("link lost") != std::string::npos) lost = true;
    if (m["msg"] == "GIMBAL_DEVICE_ATTITUDE_STATUS") max_yaw = std::max(max_yaw, std::abs(m["yaw_deg"].get<double>()));
    if (m["msg"] != "GIMBAL_MANAGER_SET_PITCHYAW") continue;
    ++requests;
    after_loss += lost ? 1 : 0;
    // From the camera, to the manager, for our device, with rates (the law's default output).
    if (m["compid"] != 100 || m["target"] != Json::array({1, 1}) || m["device_id"] != 154 || !m["yaw_rate"].is_number() ||
        !m["pitch_rate"].is_number()) {
      ++bad;
    }
  }
  EXPECT_GE(configures, 1) << "no DO_GIMBAL_MANAGER_CONFIGURE taking control";
  EXPECT_TRUE(lost) << "the payload never said it lost the ground link";
  EXPECT_EQ(requests, 120) << "the manager gave up waiting for GIMBAL_MANAGER_SET_PITCHYAW";
  EXPECT_GT(after_loss, 45) << "the requests stopped with the ground link";
  EXPECT_EQ(bad, 0);
  EXPECT_GT(max_yaw, 2.0) << "the gimbal never turned";
  // The last 2 s of the simulator's truth (all after the link was lost): the car near the middle of the picture.
  const auto truth = sys.truth();
  ASSERT_FALSE(truth.empty());
  const double end_s = truth.rbegin()->second.time_s;
  int frames = 0, centred = 0;
  for (const auto& [id, t] : truth) {
    if (t.time_s < end_s - 2.0) continue;
    ++frames;
    centred += t.visible && std::hypot(t.x - 320, t.y - 240) < 60 ? 1 : 0;
  }
  std::cout << requests << " requests (" << after_loss << " after the ground link was lost), " << configures
            << " CONFIGURE; gimbal yaw up to " << max_yaw << " deg; car within 60 px of the centre in " << centred << " of the last "
            << frames << " frames\n";
  EXPECT_GT(centred, frames * 9 / 10);
  if (HasFailure()) std::cout << r.out << "\npayload:\n" << sys.payload().stderr_text();
}

TEST(StandardPeer, CameraCommandsStartAndStopTracking) {
  const auto peer = node_peer();
  if (!peer) GTEST_SKIP() << "skipped: node or tests/conformance/node_modules missing (tools/setup-debian.sh)";
  System sys{standard_peer_options("{ backend: sim }")};
  // Where the sim's car is now (its ground truth), as the normalised box an operator would draw on the
  // video: written to a file every 50 ms, and read by the peer when it sends the rectangle (node's start-up
  // takes up to a second on a loaded machine, and the car does not wait).
  const auto rect_file = sys.dir() / "rectangle.txt";
  const auto write_box = [&] {
    const auto truth = sys.truth();
    if (truth.size() <= 20 || !truth.rbegin()->second.visible) return false;
    const Truth& now = truth.rbegin()->second;
    const double w = 640, h = 480, pad = 4;  // the default sim camera
    std::ofstream out(rect_file.string() + ".new");
    out << (now.box_x - pad) / w << " " << (now.box_y - pad) / h << " " << (now.box_x + now.box_w + pad) / w << " "
        << (now.box_y + now.box_h + pad) / h << "\n";
    out.close();
    std::filesystem::rename(rect_file.string() + ".new", rect_file);
    return true;
  };
  bool seen = false;
  for (int i = 0; i < 200 && !seen; ++i) {
    std::this_thread::sleep_for(100ms);
    seen = write_box();
  }
  ASSERT_TRUE(seen) << sys.payload().stderr_text();
  std::jthread follow{[&](std::stop_token stop) {
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(50ms);
      (void)write_box();
    }
  }};
  std::vector<std::string> argv{peer->node.string(), peer->script.string(), "camera",
                                std::to_string(sys.payload_uplink_port()), std::to_string(sys.ground_down_port()),
                                rect_file.string(), "10"};
  const auto r = run(argv, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto got = lines_of(r.out);
  std::map<int, std::vector<int>> acks;     // command -> results
  std::map<std::string, int> active;         // phase -> statuses saying ACTIVE
  std::map<std::string, int> last_status;    // phase -> the last status seen in it
  std::optional<std::uint32_t> flags;
  for (const auto& m : got) {
    if (m["msg"] == "COMMAND_ACK") acks[m["command"].get<int>()].push_back(m["result"].get<int>());
    if (m["msg"] == "CAMERA_INFORMATION") flags = m["flags"].get<std::uint32_t>();
    if (m["msg"] == "CAMERA_TRACKING_IMAGE_STATUS") {
      const int status = m["status"].get<int>();
      const auto phase = m["phase"].get<std::string>();
      active[phase] += (status & 1) != 0 ? 1 : 0;  // CAMERA_TRACKING_STATUS_FLAGS_ACTIVE
      last_status[phase] = status;
    }
  }
  const auto accepted = [&acks](int command) {
    return acks.contains(command) && std::all_of(acks[command].begin(), acks[command].end(), [](int result) { return result == 0; });
  };
  ASSERT_TRUE(flags.has_value()) << "no CAMERA_INFORMATION";
  EXPECT_NE(*flags & 512U, 0U) << "HAS_TRACKING_POINT";
  EXPECT_NE(*flags & 1024U, 0U) << "HAS_TRACKING_RECTANGLE";
  EXPECT_TRUE(accepted(2005)) << "CAMERA_TRACK_RECTANGLE (COMMAND_LONG) accepted";
  EXPECT_TRUE(accepted(2004)) << "CAMERA_TRACK_POINT (COMMAND_INT) accepted";
  EXPECT_TRUE(accepted(2010)) << "CAMERA_STOP_TRACKING accepted";
  EXPECT_GT(active["rectangle"], 5) << "locked after the rectangle";
  EXPECT_EQ(last_status["stopped_once"], 0) << "idle after the first stop";
  EXPECT_GT(active["point"], 5) << "locked again after the point";
  EXPECT_EQ(last_status["stopped"], 0) << "idle after the stop";
  if (HasFailure()) std::cout << r.out << "\npayload:\n" << sys.payload().stderr_text();
}

}  // namespace
}  // namespace skytrack::test
