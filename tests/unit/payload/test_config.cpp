#include <gtest/gtest.h>

#include <fstream>

#include <skytrack/payload/config.hpp>
#include <skytrack/test/config_errors.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::payload {
namespace {

using skytrack::test::refused_naming;

template <class Errors>
bool names(const Errors& problems, const std::string& field) {
  for (const auto& p : problems) {
    if (p.field == field) return true;
  }
  return false;
}
std::string text_of(const config::ConfigErrors& e) { return config::to_string(e); }

TEST(PayloadConfig, DefaultsAreValidAndTheIssues) {
  const PayloadConfig c;
  EXPECT_TRUE(c.validate().empty());
  EXPECT_EQ(c.links.downlink, "udp:127.0.0.1:14550");
  EXPECT_EQ(c.links.uplink, "udpin:0.0.0.0:14555");
  EXPECT_EQ(c.watchdogs.gcs_timeout_ms, 3000);
  EXPECT_EQ(c.watchdogs.setpoint_timeout_ms, 500);
  EXPECT_DOUBLE_EQ(c.telemetry.heartbeat_hz, 1.0);
  EXPECT_DOUBLE_EQ(c.telemetry.attitude_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.telemetry.frames_hz, 1.0);
  EXPECT_TRUE(c.signing.required);
}

TEST(PayloadConfig, ValidateNamesEveryBadField) {
  PayloadConfig c;
  c.system_id = 0;
  c.camera.fov_h_deg = 400;
  c.camera.uri.clear();
  c.mode.autostart = true;  // without a template
  c.links.downlink = "tcp:1.2.3.4:5";
  c.links.uplink = "udpin:0.0.0.0:99999";
  c.telemetry.frames_hz = -1;
  c.telemetry.frame_jpeg_quality = 0;
  c.watchdogs.gcs_timeout_ms = 0;
  c.watchdogs.setpoint_timeout_ms = -5;
  c.frame_buffer.max_mib = 0;
  const auto p = c.validate();
  for (const char* f : {"system_id", "camera.fov_h_deg", "camera.uri", "mode.autostart", "links.downlink",
                        "links.uplink", "telemetry.frames_hz", "telemetry.frame_jpeg_quality",
                        "watchdogs.gcs_timeout_ms", "watchdogs.setpoint_timeout_ms", "frame_buffer.max_mib"}) {
    EXPECT_TRUE(names(p, f)) << "not named: " << f;
  }
  EXPECT_EQ(p.size(), 11U) << to_string(p);
}

TEST(PayloadConfig, SerialUplinkIsValidButNotAsDownlink) {
  PayloadConfig c;
  c.links.uplink = "serial:/dev/ttyUSB0:57600";
  EXPECT_TRUE(c.validate().empty());
  c.links.downlink = "serial:/dev/ttyUSB0:57600";
  EXPECT_TRUE(names(c.validate(), "links.downlink"));
}

TEST(PayloadConfig, ParsesEveryKey) {
  const auto c = parse_config(R"(
system_id: 3
camera: { uri: "file:/tmp/x.avi", fov_h_deg: 45, capture_timeout_ms: 500 }
mode: { template: "t.png", autostart: true }
links: { downlink: "udp:10.0.0.2:14550", uplink: "serial:/dev/ttyS1:57600" }
signing: { required: false, key_file: k.key, state_file: s.state }
telemetry: { frames_hz: 2, attitude_hz: 5, frame_jpeg_quality: 80 }
watchdogs: { gcs_timeout_ms: 2000, setpoint_timeout_ms: 300 }
frame_buffer: { keep_s: 12, recent_s: 0.5, max_mib: 200 }
gimbal:
  backend: faulhaber-serial
  tilt: { min_rad: -1.2, max_rad: 0.3 }
  faulhaber: { device: /dev/ttyUSB1, baud: 9600, tilt: { node: 7 } }
  control: { GMB_KP: 2.5 }
tracker: { preset: paper, match_threshold: 0.85, rotation_copies: 72 }
)");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->system_id, 3);
  EXPECT_EQ(c->camera.uri, "file:/tmp/x.avi");
  EXPECT_DOUBLE_EQ(c->camera.fov_h_deg, 45);
  EXPECT_EQ(c->mode.template_file, "t.png");
  EXPECT_TRUE(c->mode.autostart);
  EXPECT_EQ(c->links.uplink, "serial:/dev/ttyS1:57600");
  EXPECT_FALSE(c->signing.required);
  EXPECT_EQ(c->signing.key_file, "k.key");
  EXPECT_DOUBLE_EQ(c->telemetry.frames_hz, 2);
  EXPECT_EQ(c->telemetry.frame_jpeg_quality, 80);
  EXPECT_EQ(c->watchdogs.setpoint_timeout_ms, 300);
  EXPECT_DOUBLE_EQ(c->frame_buffer.keep_s, 12);
  EXPECT_DOUBLE_EQ(c->frame_buffer.recent_s, 0.5);
  EXPECT_DOUBLE_EQ(c->frame_buffer.max_mib, 200);
  EXPECT_EQ(c->gimbal.backend, gimbal::Backend::faulhaber_serial);
  EXPECT_DOUBLE_EQ(c->gimbal.tilt.min_rad, -1.2);
  EXPECT_EQ(c->gimbal.faulhaber.device, "/dev/ttyUSB1");
  EXPECT_EQ(c->gimbal.faulhaber.tilt.node, 7);
  EXPECT_DOUBLE_EQ(c->control.kp_per_s, 2.5);
  EXPECT_EQ(c->tracker.preset, "paper");
  EXPECT_DOUBLE_EQ(c->tracker.params.match_threshold, 0.85);
  EXPECT_EQ(c->tracker.params.rotation_copies, 72);
  EXPECT_EQ(c->tracker.params.detection, tracking::Params::paper().detection);
}

TEST(PayloadConfig, UnknownKeysWrongTypesAndRangesCarryTheirLine) {
  const auto c = parse_config("system_id: 1\n"
                              "camera:\n"
                              "  fov_h_deg: wide\n"
                              "  colour: red\n"
                              "telemetry:\n"
                              "  frames_hz: 99\n"
                              "bogus: 1\n",
                              "bad.yaml");
  ASSERT_TRUE(refused_naming(c, {"bad.yaml:3: camera.fov_h_deg: expected a number, got 'wide'",
                                 "bad.yaml:7: bogus: unknown key"}));
  const auto& p = c.error();
  ASSERT_EQ(p.size(), 4U) << text_of(p);
  const auto line_of = [&p](const std::string& f) {
    for (const auto& x : p) {
      if (x.field == f) return x.line;
    }
    return -1;
  };
  EXPECT_EQ(line_of("camera.fov_h_deg"), 3);
  EXPECT_EQ(line_of("camera.colour"), 4);
  EXPECT_EQ(line_of("telemetry.frames_hz"), 6);
  EXPECT_EQ(line_of("bogus"), 7);
}

// The ring's old count is refused by name, with what to use instead, and once (not also as unknown).
TEST(PayloadConfig, TheRemovedFrameCountIsRefusedByName) {
  const auto c = parse_config("frame_buffer:\n  frames: 90\n", "old.yaml");
  ASSERT_TRUE(refused_naming(c, {"not a count: use keep_s, recent_s and max_mib"}));
  ASSERT_EQ(c.error().size(), 1U) << text_of(c.error());
  EXPECT_EQ(c.error()[0].field, "frame_buffer.frames");
  EXPECT_EQ(c.error()[0].line, 2);
}

TEST(PayloadConfig, GimbalAndTrackerSectionsAreCheckedToo) {
  const auto c = parse_config("gimbal:\n"
                              "  backend: stepper\n"
                              "  faulhaber: { baud: fast }\n"
                              "  control: { GMB_KP: 1000, GMB_NOPE: 1 }\n"
                              "tracker:\n"
                              "  preset: clever\n"
                              "  match_threshold: 7\n",
                              "g.yaml");
  ASSERT_TRUE(refused_naming(c, {"g.yaml:2: gimbal.backend", "g.yaml:7: tracker.match_threshold"}));
  for (const char* f : {"gimbal.backend", "gimbal.faulhaber.baud", "gimbal.control.GMB_KP", "gimbal.control.GMB_NOPE",
                        "tracker.preset", "tracker.match_threshold"}) {
    EXPECT_TRUE(names(c.error(), f)) << "not named: " << f << "\n" << text_of(c.error());
  }
}

TEST(PayloadConfig, VideoSectionIsReadAndChecked) {
  const auto ok = parse_config("video: { enabled: true, transport: rtsp, rtsp_port: 8600, fps: 25, width: 320,"
                               " height: 240, burn_in: false }\n");
  ASSERT_TRUE(ok.has_value()) << text_of(ok.error());
  EXPECT_TRUE(ok->video.enabled);
  EXPECT_EQ(ok->video.transport, video::Transport::rtsp);
  EXPECT_EQ(ok->video.rtsp_port, 8600);
  EXPECT_EQ(ok->video.width_px, 320);
  EXPECT_FALSE(ok->video.burn_in);
  const auto bad = parse_config("video:\n  transport: rtp\n  fps: 0\n  udp_host: ground\n  colour: true\n", "v.yaml");
  ASSERT_TRUE(refused_naming(bad, {"v.yaml:3: video.fps"}));
  for (const char* f : {"video.transport", "video.fps", "video.udp_host", "video.colour"}) {
    EXPECT_TRUE(names(bad.error(), f)) << "not named: " << f << "\n" << text_of(bad.error());
  }
}

TEST(PayloadConfig, GimbalRoleIsReadAndChecked) {
  const auto ok = parse_config("gimbal:\n  role: device\n  manager: { system: 1, component: 1 }\n");
  ASSERT_TRUE(ok.has_value()) << text_of(ok.error());
  EXPECT_EQ(ok->gimbal_role.role, GimbalRole::device);
  EXPECT_EQ(ok->gimbal_role.manager_component, 1);
  const auto bad = parse_config("gimbal:\n  role: boss\n  manager: { component: 154, sytem: 1 }\n", "r.yaml");
  EXPECT_TRUE(refused_naming(bad, {"r.yaml:2: gimbal.role: must be one of manager, device, got 'boss'",
                                    "r.yaml:3: gimbal.manager.sytem: unknown key"}));
  EXPECT_TRUE(refused_naming(parse_config("gimbal:\n  role: device\n  manager: { component: 154 }\n", "s.yaml"),
                             {"s.yaml:3: gimbal.manager.component: is the gimbal itself"}));
}

TEST(PayloadConfig, CameraUriIsCheckedAndItsDimensionsBounded) {
  PayloadConfig c;
  c.camera.uri = "crop:images:/d?width=8192";  // 8192 x 8192 was 192 MiB a frame
  auto p = c.validate();
  ASSERT_EQ(p.size(), 1U) << to_string(p);
  EXPECT_EQ(p[0].field, "camera.uri");
  EXPECT_EQ(p[0].message, "option width='8192': must be an integer in [16, 4096]");
  c.camera.uri = "crop:images:/d?width=4096&height=4096";  // each side within, the pixel count not
  p = c.validate();
  ASSERT_EQ(p.size(), 1U) << to_string(p);
  EXPECT_EQ(p[0].message, "width x height = 16777216 pixels, more than the limit of 12582912");
  c.camera.uri = "crop:images:/d?width=4096&height=3072";
  EXPECT_TRUE(c.validate().empty()) << to_string(c.validate());
  c.camera.uri = "webcam:0";
  EXPECT_TRUE(names(c.validate(), "camera.uri"));
}

TEST(PayloadConfig, StatsIntervalIsOffOrAtLeastATenthOfASecond) {
  // 1e-9 s wrote 6 MB/s of counter lines to stderr (issue 11); the same rule as skytrack-link's.
  const auto bad = parse_config("stats: { print_interval_s: 1e-9 }\n", "s.yaml");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(text_of(bad.error()), "s.yaml:1: stats.print_interval_s: must be 0 (off) or in [0.1, 3600] s\n");
  for (const char* ok : {"0", "0.1", "3600"}) {
    const auto c = parse_config(std::string{"stats: { print_interval_s: "} + ok + " }\n");
    EXPECT_TRUE(c.has_value()) << ok << ": " << text_of(c.error());
  }
  EXPECT_FALSE(parse_config("stats: { print_interval_s: 0.09 }\n").has_value());
  EXPECT_FALSE(parse_config("stats: { print_interval_s: -1 }\n").has_value());
}

TEST(PayloadConfig, SyntaxErrorAndMissingFileAreNamed) {
  const auto bad = parse_config("camera: [unclosed\n", "broken.yaml");
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().front().to_string().rfind("broken.yaml:", 0), 0U) << text_of(bad.error());
  EXPECT_NE(bad.error().front().message.find("YAML syntax error"), std::string::npos) << text_of(bad.error());
  EXPECT_GT(bad.error().front().line, 0) << text_of(bad.error());
  const auto missing = load_config("/nonexistent/payload.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(text_of(missing.error()), "/nonexistent/payload.yaml: no such file\n");
  const auto not_a_map = parse_config("camera: 5\n");
  ASSERT_FALSE(not_a_map.has_value());
  EXPECT_EQ(not_a_map.error().front().field, "camera");
}

TEST(PayloadConfig, RepositoryConfigsLoad) {
  for (const char* name : {"payload.yaml", "payload-sim.yaml", "payload-sim-autonomous.yaml"}) {
    const auto path = test::source_dir() / "config" / name;
    const auto c = load_config(path);
    EXPECT_TRUE(c.has_value()) << name << ": " << (c ? "" : text_of(c.error()));
  }
}

}  // namespace
}  // namespace skytrack::payload
