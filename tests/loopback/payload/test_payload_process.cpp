// The real skytrack-payload process driven over UDP by a scripted MAVLink peer.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include <opencv2/core.hpp>

#include <skytrack/protocol/command_long.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/test/counters.hpp>
#include <skytrack/test/mav_messages.hpp>
#include <skytrack/sim/config.hpp>
#include <skytrack/sim/simulator.hpp>
#include <skytrack/transfer/template_upload.hpp>

#include "payload_process.hpp"

namespace skytrack::test {
namespace {

namespace msg = protocol::msg;
using namespace std::chrono_literals;

// Wire values of the generated enums, and two numbers our dialect deliberately does not define.
constexpr std::uint16_t kRequestMessage = std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE);
constexpr std::uint16_t kSetMessageInterval = std::to_underlying(protocol::MavCmd::SET_MESSAGE_INTERVAL);
constexpr std::uint16_t kArmDisarm = 400;   // MAV_CMD_COMPONENT_ARM_DISARM
constexpr float kAutopilotVersionId = 148;  // AUTOPILOT_VERSION
constexpr std::uint8_t kCamera = std::to_underlying(protocol::MavComponent::CAMERA);
constexpr std::uint8_t kGimbal = std::to_underlying(protocol::MavComponent::GIMBAL);
constexpr std::uint8_t kAllComponents = std::to_underlying(protocol::MavComponent::ALL);
constexpr std::uint8_t kAccepted = std::to_underlying(protocol::MavResult::ACCEPTED);
constexpr std::uint8_t kUnsupported = std::to_underlying(protocol::MavResult::UNSUPPORTED);
constexpr std::uint8_t kTracking = std::to_underlying(protocol::SkytrackTrackerState::TRACKING);
template <class M>
constexpr float kIdOf = static_cast<float>(M::ID);

msg::CommandLong command(std::uint16_t cmd, protocol::CommandParams p, std::uint8_t comp = kCamera) {
  return protocol::make_command_long(1, comp, cmd, p);
}

std::optional<msg::CommandAck> ack_for(MavPeer& peer, std::uint16_t cmd, std::size_t from,
                                       std::chrono::milliseconds timeout = 10s) {
  return peer.wait_message<msg::CommandAck>(
      timeout, [cmd](const msg::CommandAck& a) { return a.command == cmd; }, from);
}

std::optional<msg::Statustext> text_containing(MavPeer& peer, const std::string& needle, std::size_t from,
                                               std::chrono::milliseconds timeout = 15s) {
  return peer.wait_message<msg::Statustext>(
      timeout,
      [&needle](const msg::Statustext& s) {
        return std::string{protocol::wire::text(s.text)}.find(needle) != std::string::npos;
      },
      from);
}

// The sim's ground truth for a frame id, from the payload's --truth-csv file.
std::optional<cv::Rect2d> truth_box(const std::filesystem::path& csv, std::uint64_t frame_id) {
  std::ifstream in{csv};
  std::string header;
  std::getline(in, header);
  std::vector<std::string> cols;
  {
    std::stringstream h{header};
    for (std::string c; std::getline(h, c, ',');) cols.push_back(c);
  }
  const auto col = [&cols](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> v;
    std::stringstream l{line};
    for (std::string c; std::getline(l, c, ',');) v.push_back(c);
    if (v.size() != cols.size() || std::stoull(v[0]) != frame_id) continue;
    return cv::Rect2d{std::stod(v[col("box_x_px")]), std::stod(v[col("box_y_px")]), std::stod(v[col("box_w_px")]),
                      std::stod(v[col("box_h_px")])};
  }
  return std::nullopt;
}

TEST(PayloadProcess, HeartbeatsFromCameraAndGimbalAndTelemetryStreams) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  const auto cam = peer.wait_for(
      [](const Received& r) {
        auto h = r.frame.as<msg::Heartbeat>();
        return h && r.frame.compid == kCamera && h->type == std::to_underlying(protocol::MavType::CAMERA);
      },
      10s);
  const auto gim = peer.wait_for(
      [](const Received& r) {
        auto h = r.frame.as<msg::Heartbeat>();
        return h && r.frame.compid == kGimbal && h->type == std::to_underlying(protocol::MavType::GIMBAL);
      },
      10s);
  EXPECT_TRUE(cam && gim);
  EXPECT_TRUE(peer.wait_message<msg::GimbalDeviceAttitudeStatus>(10s));
  EXPECT_TRUE(peer.wait_message<msg::CameraTrackingImageStatus>(10s));
  EXPECT_TRUE(peer.wait_message<msg::SkytrackTrackerStatus>(10s));
  EXPECT_TRUE(peer.wait_message<msg::SkytrackFrameChunk>(10s)) << "no sampled frame";
}

TEST(PayloadProcess, AnswersRequestMessageAndUnknownCommands) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  peer.send(gcs_heartbeat());
  auto m = peer.mark();
  peer.send(command(kRequestMessage, {kIdOf<msg::CameraInformation>, 0, 0, 0, 0, 0, 0}));
  auto a = ack_for(peer, kRequestMessage, m);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, kAccepted);
  const auto info = peer.wait_message<msg::CameraInformation>(10s, {}, m);
  ASSERT_TRUE(info);
  EXPECT_NE(info->flags & std::to_underlying(protocol::CameraCapFlags::HAS_TRACKING_POINT), 0U);
  EXPECT_NE(info->flags & std::to_underlying(protocol::CameraCapFlags::HAS_TRACKING_RECTANGLE), 0U);
  EXPECT_EQ(info->resolution_h, 640);

  m = peer.mark();
  peer.send(command(kRequestMessage, {kIdOf<msg::GimbalManagerInformation>, 0, 0, 0, 0, 0, 0}, kGimbal));
  EXPECT_TRUE(peer.wait_message<msg::GimbalManagerInformation>(10s, {}, m));
  m = peer.mark();
  peer.send(command(kRequestMessage, {kIdOf<msg::GimbalDeviceInformation>, 0, 0, 0, 0, 0, 0}, kAllComponents));
  const auto dev = peer.wait_message<msg::GimbalDeviceInformation>(10s, {}, m);
  ASSERT_TRUE(dev);
  EXPECT_EQ(protocol::wire::text(dev->model_name), "sim");

  m = peer.mark();
  peer.send(command(kRequestMessage, {kAutopilotVersionId, 0, 0, 0, 0, 0, 0}));
  a = ack_for(peer, kRequestMessage, m);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, kUnsupported);
  m = peer.mark();
  peer.send(command(kArmDisarm, {1, 0, 0, 0, 0, 0, 0}));
  a = ack_for(peer, kArmDisarm, m);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, kUnsupported);
  m = peer.mark();
  peer.send(command(kSetMessageInterval, {kIdOf<msg::GimbalDeviceAttitudeStatus>, 50000, 0, 0, 0, 0, 0}, kGimbal));  // 20 Hz
  a = ack_for(peer, kSetMessageInterval, m);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, kAccepted);
}

TEST(PayloadProcess, RefusesUnsignedAndWronglySignedCommandsAndCountsThem) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  auto m = peer.mark();
  peer.send(command(kRequestMessage, {kIdOf<msg::CameraInformation>, 0, 0, 0, 0, 0, 0}), /*unsigned_anyway=*/true);
  // A key that is not the payload's.
  static const SystemClock clock;
  auto wrong = protocol::Signer::create(protocol::SigningKey::from_passphrase("attacker"), 1, clock);
  ASSERT_TRUE(wrong);
  protocol::Encoder evil{255, 190, &*wrong};
  peer.send_raw(evil.encode(command(kRequestMessage, {kIdOf<msg::CameraInformation>, 0, 0, 0, 0, 0, 0})).span());
  EXPECT_FALSE(ack_for(peer, kRequestMessage, m, 3s)) << "an unsigned or badly signed command was answered";
  peer.send(command(kRequestMessage, {kIdOf<msg::CameraInformation>, 0, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(ack_for(peer, kRequestMessage, m)) << "the signed one must be answered";
  run.process->stop();
  const auto err = run.process->stderr_text();
  const auto refused = uplink_refusals(err);
  EXPECT_EQ(refused.unsigned_frames, 1) << err;
  EXPECT_EQ(refused.bad_signature, 1) << err;
}

TEST(PayloadProcess, SelectionByFrameIdStartsTracking) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  peer.send(gcs_heartbeat());
  const auto status = peer.wait_message<msg::SkytrackTrackerStatus>(10s, [](const msg::SkytrackTrackerStatus& s) {
    return s.frame_id > 5;
  });
  ASSERT_TRUE(status);
  peer.idle(300ms);  // the truth file is written by the frame loop: let it catch up
  const auto box = truth_box(run.dir / "truth.csv", status->frame_id);
  ASSERT_TRUE(box) << "frame " << status->frame_id << " not in the truth file";
  auto sel = selection(7, status->frame_id, box->x, box->y, box->width, box->height);
  auto m = peer.mark();
  peer.send(sel);
  const auto result = peer.wait_message<msg::SkytrackSelectionResult>(
      10s, [](const msg::SkytrackSelectionResult& r) { return r.request_id == 7; }, m);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->result, std::to_underlying(protocol::SkytrackSelectionStatus::ACCEPTED)) << "selection refused";
  EXPECT_TRUE(text_containing(peer, "template accepted", m));
  const auto tracking = peer.wait_message<msg::SkytrackTrackerStatus>(
      15s, [](const msg::SkytrackTrackerStatus& s) { return s.state == kTracking; }, m);
  EXPECT_TRUE(tracking) << "never TRACKING after the selection";
  // A repeat of the same request is answered again but not applied twice; an unknown frame is named.
  m = peer.mark();
  peer.send(sel);
  EXPECT_TRUE(peer.wait_message<msg::SkytrackSelectionResult>(10s, {}, m));
  sel.request_id = 8;
  sel.frame_id = 1'000'000;
  m = peer.mark();
  peer.send(sel);
  const auto unknown = peer.wait_message<msg::SkytrackSelectionResult>(
      10s, [](const msg::SkytrackSelectionResult& r) { return r.request_id == 8; }, m);
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->result, std::to_underlying(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME));
}

TEST(PayloadProcess, TemplateUploadStartsTrackingAndAFlatOneIsRejected) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  peer.send(gcs_heartbeat());
  const cv::Mat patch = sim::snapshot_template(sim::default_sim_config(), 0.0, 4);
  ASSERT_FALSE(patch.empty());
  transfer::TemplateImage img{static_cast<std::uint16_t>(patch.cols), static_cast<std::uint16_t>(patch.rows),
                              protocol::SkytrackPixelFormat::BGR8,
                              std::vector<std::uint8_t>(patch.data, patch.data + patch.total() * patch.elemSize())};
  auto m = peer.mark();
  upload(peer, img, 1, transfer::UploadState::Complete);
  EXPECT_TRUE(text_containing(peer, "template accepted", m));
  EXPECT_TRUE(peer.wait_message<msg::SkytrackTrackerStatus>(
      20s,
      [](const msg::SkytrackTrackerStatus& s) {
        return s.state == kTracking && s.template_source == std::to_underlying(protocol::SkytrackTemplateSource::UPLOAD);
      },
      m))
      << "never TRACKING the uploaded template";

  transfer::TemplateImage flat{32, 32, protocol::SkytrackPixelFormat::GREY8,
                               std::vector<std::uint8_t>(32 * 32, 77)};
  m = peer.mark();
  upload(peer, flat, 2, transfer::UploadState::Rejected,
         protocol::SkytrackTransferStatus::REJECTED_ZERO_VARIANCE);
  EXPECT_TRUE(text_containing(peer, "no contrast", m));
}

TEST(PayloadProcess, JoystickMovesTheGimbalAndItsWatchdogStopsIt) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  peer.send(gcs_heartbeat());
  msg::GimbalManagerSetManualControl j;
  j.target_system = 1;
  j.target_component = kGimbal;
  j.pitch = j.yaw = std::nanf("");
  j.pitch_rate = 0.0F;
  j.yaw_rate = 0.5F;
  SystemClock clock;
  const auto until = clock.now() + 1500ms;
  while (clock.now() < until) {
    peer.send(j);
    peer.idle(50ms);
  }
  const auto moving = peer.wait_message<msg::GimbalDeviceAttitudeStatus>(
      2s, [](const msg::GimbalDeviceAttitudeStatus& a) { return a.angular_velocity_z > 0.1F; });
  ASSERT_TRUE(moving) << "the joystick did not turn the gimbal";
  // The joystick freezes: no more setpoints. Within the watchdog (0.5 s) plus slack, the rate is zero.
  peer.idle(1500ms);
  const auto m = peer.mark();
  const auto still = peer.wait_message<msg::GimbalDeviceAttitudeStatus>(5s, {}, m);
  ASSERT_TRUE(still);
  EXPECT_NEAR(still->angular_velocity_z, 0.0F, 0.02F) << "the gimbal kept turning after the setpoints stopped";
}

TEST(PayloadProcess, ParametersListReadSetAndRefuseOutOfRange) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  msg::ParamRequestList list;
  list.target_system = 1;
  list.target_component = kCamera;
  auto m = peer.mark();
  peer.send(list);
  const auto first = peer.wait_message<msg::ParamValue>(10s, {}, m);
  ASSERT_TRUE(first);
  peer.idle(1s);
  std::set<std::uint16_t> indices;
  for (std::size_t i = m; i < peer.received().size(); ++i) {
    if (auto p = peer.received()[i].frame.as<msg::ParamValue>()) indices.insert(p->param_index);
  }
  EXPECT_EQ(indices.size(), first->param_count);

  msg::ParamSet set;
  set.target_system = 1;
  set.target_component = kCamera;
  protocol::wire::set_text(set.param_id, "TRK_THRESH");
  set.param_value = 0.8F;
  set.param_type = std::to_underlying(protocol::MavParamType::REAL32);
  m = peer.mark();
  peer.send(set);
  auto v = peer.wait_message<msg::ParamValue>(
      10s, [](const msg::ParamValue& p) { return protocol::wire::text(p.param_id) == "TRK_THRESH"; }, m);
  ASSERT_TRUE(v);
  EXPECT_FLOAT_EQ(v->param_value, 0.8F);
  set.param_value = 7.0F;  // out of range: the old value comes back and the ground is told
  m = peer.mark();
  peer.send(set);
  v = peer.wait_message<msg::ParamValue>(
      10s, [](const msg::ParamValue& p) { return protocol::wire::text(p.param_id) == "TRK_THRESH"; }, m);
  ASSERT_TRUE(v);
  EXPECT_FLOAT_EQ(v->param_value, 0.8F);
  EXPECT_TRUE(text_containing(peer, "TRK_THRESH", m));

  msg::ParamRequestRead read;
  read.target_system = 1;
  read.target_component = kCamera;
  read.param_index = -1;
  protocol::wire::set_text(read.param_id, "TRK_THRESH");
  m = peer.mark();
  peer.send(read);
  v = peer.wait_message<msg::ParamValue>(10s, {}, m);
  ASSERT_TRUE(v);
  EXPECT_FLOAT_EQ(v->param_value, 0.8F);
}

TEST(PayloadProcess, LinkLossAndReturnAreReported) {
  PayloadRun run{"watchdogs: { gcs_timeout_ms: 1000 }\n"};
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  auto m = peer.mark();
  for (int i = 0; i < 4; ++i) {
    peer.send(gcs_heartbeat());
    peer.idle(250ms);
  }
  EXPECT_TRUE(text_containing(peer, "ground station connected", m));
  m = peer.mark();
  EXPECT_TRUE(text_containing(peer, "link lost", m, 10s)) << "no heartbeat for 1 s must count as lost";
  // Telemetry goes on while the ground is away.
  EXPECT_TRUE(peer.wait_message<msg::GimbalDeviceAttitudeStatus>(5s, {}, m));
  m = peer.mark();
  peer.send(gcs_heartbeat());
  EXPECT_TRUE(text_containing(peer, "link back", m));
}

TEST(PayloadProcess, BadStartsAreRefusedWithTheirReason) {
  TempDir dir;
  const auto bin = program("skytrack-payload").string();
  std::ofstream{dir / "bad.yaml"} << "telemetry:\n  frames_hz: 99\ncamera: { colour: red }\n";
  auto r = run({bin, "--config", (dir / "bad.yaml").string()}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:2: telemetry.frames_hz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("camera.colour: unknown key"), std::string::npos) << r.err;

  r = run({bin, "--camera", "file:/nonexistent/video.avi", "--duration", "1"}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/video.avi"), std::string::npos) << r.err;

  r = run({bin, "--template", "/nonexistent/t.png", "--autostart", "--duration", "1"}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/t.png"), std::string::npos) << r.err;

  r = run({bin, "--bogus"}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;

  r = run({bin, "--frames-hz", "fast"}, 30s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--frames-hz"), std::string::npos) << r.err;

  r = run({bin, "--help"}, 30s);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* o : {"--config", "--camera", "--uplink", "--downlink", "--key", "--no-signing", "--template",
                        "--autostart", "--frames-hz", "--duration", "--truth-csv", "--list-params"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << "--help does not document " << o;
  }
}

TEST(PayloadProcess, StopsCleanlyOnSigintAndPrintsItsCounters) {
  PayloadRun run;
  ASSERT_TRUE(run.ready());
  run.peer->idle(1s);
  run.process->signal(SIGINT);
  const auto code = run.process->wait(20s);
  ASSERT_TRUE(code) << "did not stop on SIGINT";
  EXPECT_EQ(*code, 0);
  const auto err = run.process->stderr_text();
  EXPECT_NE(err.find("frame-to-command latency median"), std::string::npos) << err;
  EXPECT_NE(err.find("cpu "), std::string::npos) << err;
}

}  // namespace
}  // namespace skytrack::test
