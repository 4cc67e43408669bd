// GroundStation's protocol logic with no sockets: messages in, messages out, a FakeClock stepped by hand
// (station_fixture.hpp). Heartbeats, discovery, commands, manual rates, time sync, links, parameters,
// status text and video requests; selections are in test_ground_station_selection.cpp.
#include <gtest/gtest.h>

#include <utility>

#include "station_fixture.hpp"

namespace skytrack::gcs::station_test {
namespace {

TEST_F(Station, HeartbeatsAtOneHertz) {
  run_for(5000ms);
  const auto hb = sent<msg::Heartbeat>();
  EXPECT_GE(hb.size(), 5u);
  EXPECT_LE(hb.size(), 6u);
  EXPECT_EQ(hb[0].type, std::to_underlying(protocol::MavType::GCS));
  EXPECT_EQ(hb[0].autopilot, std::to_underlying(protocol::MavAutopilot::INVALID));
}

TEST_F(Station, DiscoveryIsRetriedUntilThePayloadAnswers) {
  run_for(10000ms);
  auto req = sent<msg::CommandLong>();
  EXPECT_GE(req.size(), 9u) << "discovery gave up";
  EXPECT_EQ(req[0].command, std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE));
  EXPECT_FLOAT_EQ(req[0].param1, static_cast<float>(msg::CameraInformation::ID));
  heartbeat_from_payload();
  EXPECT_TRUE(gs.payload_seen());
  gs.on_message(msg::CameraInformation{}, 1, kCamera);
  out.clear();
  run_for(5000ms);
  EXPECT_TRUE(sent<msg::CommandLong>().empty());
}

TEST_F(Station, CommandsAreRetriedWithIncreasingConfirmationUntilAcked) {
  const auto id = gs.stop_tracking(10.0);
  run_for(3500ms);
  std::vector<int> confirmations;
  for (const auto& c : sent<msg::CommandLong>()) {
    if (c.command == kStopTracking) confirmations.push_back(c.confirmation);
  }
  ASSERT_GE(confirmations.size(), 3u);
  EXPECT_EQ(confirmations[0], 0);
  EXPECT_EQ(confirmations[1], 1);
  EXPECT_EQ(confirmations[2], 2);
  msg::CommandAck ack;
  ack.command = kStopTracking;
  ack.result = std::to_underlying(protocol::MavResult::ACCEPTED);
  gs.on_message(ack, 1, kCamera);
  const auto o = gs.command_outcome(id);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->accepted());
  out.clear();
  run_for(3000ms);
  for (const auto& c : sent<msg::CommandLong>()) EXPECT_NE(c.command, kStopTracking);
}

TEST_F(Station, CommandTimesOutAtItsDeadline) {
  const auto id = gs.point_gimbal(-30, 10, 2.0);
  run_for(1900ms);
  EXPECT_FALSE(gs.command_outcome(id).has_value());
  run_for(200ms);
  const auto o = gs.command_outcome(id);
  ASSERT_TRUE(o.has_value());
  EXPECT_FALSE(o->acked);
  EXPECT_NE(o->describe().find("no COMMAND_ACK"), std::string::npos);
}

TEST_F(Station, AckFromAnotherComponentDoesNotCount) {
  const auto id = gs.stop_tracking(5.0);
  msg::CommandAck ack;
  ack.command = kStopTracking;
  gs.on_message(ack, 1, kGimbal);  // not the camera the command was for
  EXPECT_FALSE(gs.command_outcome(id).has_value());
  gs.on_message(ack, 2, kCamera);  // another vehicle
  EXPECT_FALSE(gs.command_outcome(id).has_value());
}

TEST_F(Station, ManualRatesAreKeptAliveAndStopWithOneZero) {
  gs.set_manual_rates({0.25, -0.5});
  run_for(1000ms);
  auto sp = sent<msg::GimbalManagerSetManualControl>();
  // A held stick: the first setpoint, then one per joystick.keepalive_ms (300), not a 20 Hz stream.
  EXPECT_GE(sp.size(), 3u);
  EXPECT_LE(sp.size(), 5u);
  EXPECT_FLOAT_EQ(sp.back().pitch_rate, 0.25f);
  EXPECT_FLOAT_EQ(sp.back().yaw_rate, -0.5f);
  EXPECT_TRUE(std::isnan(sp.back().pitch));
  EXPECT_EQ(sp.back().gimbal_device_id, kGimbal);
  for (const auto& [m, p] : out) {
    if (std::holds_alternative<msg::GimbalManagerSetManualControl>(m)) {
      EXPECT_EQ(p, link::Priority::setpoint);
    }
  }
  out.clear();
  gs.set_manual_rates({});
  run_for(1000ms);
  sp = sent<msg::GimbalManagerSetManualControl>();
  ASSERT_EQ(sp.size(), 1u);
  EXPECT_FLOAT_EQ(sp[0].yaw_rate, 0.0f);
}

TEST_F(Station, TimesyncGivesRoundTripTime) {
  run_for(10ms);
  auto ts = sent<msg::Timesync>();
  ASSERT_FALSE(ts.empty());
  clock.advance(37ms);
  msg::Timesync reply;
  reply.tc1 = 123;
  reply.ts1 = ts.back().ts1;
  gs.on_message(reply, 1, kCamera);
  ASSERT_TRUE(gs.view().link.rtt_ms.has_value());
  EXPECT_GE(*gs.view().link.rtt_ms, 37.0);
  EXPECT_LT(*gs.view().link.rtt_ms, 60.0);
}

TEST_F(Station, TrackerStatusFillsTheViewAndTheSamples) {
  const msg::SkytrackTrackerStatus s{.frame_id = 42, .state = std::to_underlying(protocol::SkytrackTrackerState::TRACKING),
                                     .x = 330, .y = 240, .score = 0.93f, .frame_width = 640, .frame_height = 480};
  gs.on_message(s, 1, kCamera);
  EXPECT_EQ(gs.view().tracker.state, "TRACKING");
  EXPECT_DOUBLE_EQ(gs.view().tracker.error_px(), 10.0);
  ASSERT_EQ(gs.samples().size(), 1u);
  EXPECT_DOUBLE_EQ(gs.samples()[0].error_px, 10.0);
}

TEST_F(Station, LinkDirectionsGoUpAndDown) {
  heartbeat_from_payload();
  run_for(100ms);
  EXPECT_TRUE(gs.view().link.downlink_up);
  EXPECT_FALSE(gs.view().link.uplink_up);
  msg::CommandAck ack;
  gs.on_message(ack, 1, kCamera);
  run_for(100ms);
  EXPECT_TRUE(gs.view().link.uplink_up);
  run_for(3500ms);
  EXPECT_FALSE(gs.view().link.downlink_up);
  EXPECT_FALSE(gs.view().link.uplink_up);
  bool saw = false;
  for (const auto& e : gs.view().events) saw = saw || e.find("downlink down") != std::string::npos;
  EXPECT_TRUE(saw);
}

TEST_F(Station, ParameterSetIsConfirmedByTheEcho) {
  gs.set_parameter("TRK_SIGMA", 0.5f);
  run_for(2500ms);
  const auto ps = sent<msg::ParamSet>();
  ASSERT_GE(ps.size(), 2u) << "resent until echoed";
  EXPECT_LE(ps.size(), 4u) << "but not every tick";
  msg::ParamValue v;
  protocol::wire::set_text(v.param_id, "TRK_SIGMA");
  v.param_value = 0.5f;
  gs.on_message(v, 1, kCamera);
  const auto o = gs.parameter_set_outcome("TRK_SIGMA");
  ASSERT_TRUE(o.has_value());
  EXPECT_FLOAT_EQ(o->value, 0.5f);
  EXPECT_FLOAT_EQ(gs.view().params.at("TRK_SIGMA").value, 0.5f);
}

// The payload says "param refused: NAME: REASON" at once; only a pending set of that name ends with it.
TEST_F(Station, ParameterRefusalEndsThePendingSetWithThePayloadsReason) {
  gs.set_parameter("TRK_NO_SUCH", 0.5f);
  run_for(100ms);
  msg::Statustext t;
  t.severity = std::to_underlying(protocol::MavSeverity::WARNING);
  protocol::wire::set_text(t.text, "param refused: TRK_OTHER: unknown parameter");
  gs.on_message(t, 1, kCamera);
  EXPECT_FALSE(gs.parameter_set_outcome("TRK_OTHER").has_value()) << "nobody set TRK_OTHER";
  EXPECT_FALSE(gs.parameter_set_outcome("TRK_NO_SUCH").has_value());
  protocol::wire::set_text(t.text, "param refused: TRK_NO_SUCH: unknown parameter");
  gs.on_message(t, 1, kCamera);
  const auto o = gs.parameter_set_outcome("TRK_NO_SUCH");
  ASSERT_TRUE(o.has_value());
  EXPECT_FALSE(o->confirmed);
  EXPECT_EQ(o->refused, "unknown parameter");
  const auto before = sent<msg::ParamSet>().size();
  run_for(3000ms);
  EXPECT_EQ(sent<msg::ParamSet>().size(), before) << "a refused set is not resent";
}

TEST_F(Station, StatustextOnBothLinksIsLoggedOnce) {
  msg::Statustext t;
  protocol::wire::set_text(t.text, "target locked");
  t.severity = std::to_underlying(protocol::MavSeverity::INFO);
  gs.on_message(t, 1, kCamera);
  gs.on_message(t, 1, kCamera);
  int n = 0;
  for (const auto& e : gs.view().events) n += e == "INFO: target locked" ? 1 : 0;
  EXPECT_EQ(n, 1);
  clock.advance(3s);
  gs.on_message(t, 1, kCamera);
  n = 0;
  for (const auto& e : gs.view().events) n += e == "INFO: target locked" ? 1 : 0;
  EXPECT_EQ(n, 2);
}

// With the downlink out, the tracker's state reaches the ground only as the slow-link summary, whose
// tracking_status is a CAMERA_TRACKING_STATUS_FLAGS bitmask.
TEST_F(Station, SlowLinkSummaryShowsCoastingAndSearchingWhenTheDownlinkIsOut) {
  using F = protocol::CameraTrackingStatusFlags;
  const auto bits = [](auto... f) { return static_cast<std::uint8_t>((static_cast<std::uint8_t>(f) | ...)); };
  msg::SkytrackTrackerStatus detailed;  // the camera's size, from when the downlink was up
  detailed.state = std::to_underlying(protocol::SkytrackTrackerState::TRACKING);
  detailed.frame_width = 640;
  detailed.frame_height = 480;
  gs.on_message(detailed, 1, kCamera);
  run_for(3100ms);  // no detailed status since: the downlink is out

  msg::CameraTrackingImageStatus summary;
  summary.point_x = 0.25f;
  summary.point_y = 0.5f;
  const std::pair<std::uint8_t, const char*> cases[] = {
      {bits(F::ACTIVE), "TRACKING"},
      {bits(F::ACTIVE, F::COASTING), "COASTING"},
      {bits(F::ERROR), "SEARCHING"},
      {bits(F::IDLE), "IDLE"},
  };
  for (const auto& [flags, shown] : cases) {
    summary.tracking_status = flags;
    gs.on_message(summary, 1, kCamera);
    EXPECT_EQ(gs.view().tracker.state, shown) << "tracking_status " << int{flags};
  }
  summary.tracking_status = bits(F::ACTIVE, F::COASTING);
  gs.on_message(summary, 1, kCamera);
  EXPECT_DOUBLE_EQ(gs.view().tracker.x_px, 160.0);
  EXPECT_DOUBLE_EQ(gs.view().tracker.y_px, 240.0);
  EXPECT_TRUE(gs.view().last_tracker_summary.has_value());

  gs.on_message(detailed, 1, kCamera);  // the downlink is back: the detailed status wins
  summary.tracking_status = bits(F::ERROR);
  gs.on_message(summary, 1, kCamera);
  EXPECT_EQ(gs.view().tracker.state, "TRACKING");
}

std::vector<msg::CommandLong> video_requests(const std::vector<msg::CommandLong>& sent) {
  std::vector<msg::CommandLong> v;
  for (const auto& c : sent) {
    if (c.command == std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE) &&
        c.param1 == static_cast<float>(protocol::msg::VideoStreamInformation::ID)) {
      v.push_back(c);
    }
  }
  return v;
}

TEST_F(Station, VideoStreamInformationIsAskedForUntilTheCameraWithAStreamAnswers) {
  msg::CameraInformation ci;
  ci.flags = static_cast<std::uint32_t>(protocol::CameraCapFlags::HAS_VIDEO_STREAM);
  gs.on_message(ci, 1, 100);
  run_for(3500ms);
  auto req = video_requests(sent<msg::CommandLong>());
  ASSERT_GE(req.size(), 3u);
  EXPECT_EQ(req[0].target_component, 100);
  msg::VideoStreamInformation vi;
  vi.type = static_cast<std::uint8_t>(protocol::VideoStreamType::RTPUDP);
  vi.flags = static_cast<std::uint16_t>(protocol::VideoStreamStatusFlags::RUNNING);
  vi.encoding = static_cast<std::uint8_t>(protocol::VideoStreamEncoding::H264);
  vi.resolution_h = 320;
  vi.resolution_v = 240;
  vi.framerate = 15;
  protocol::wire::set_text(vi.uri, "5600");
  gs.on_message(vi, 1, 154);  // not the camera: not its stream
  EXPECT_FALSE(gs.view().video.has_value());
  gs.on_message(vi, 1, 100);
  ASSERT_TRUE(gs.view().video.has_value());
  EXPECT_EQ(gs.view().video->uri, "5600");
  EXPECT_TRUE(gs.view().video->running);
  EXPECT_EQ(gs.view().video->width_px, 320);
  out.clear();
  run_for(3000ms);
  EXPECT_TRUE(video_requests(sent<msg::CommandLong>()).empty());
}

TEST_F(Station, NoVideoRequestsWithoutAStreamOrWithVideoOffAndAFewDozenAtMost) {
  gs.on_message(msg::CameraInformation{}, 1, 100);  // no HAS_VIDEO_STREAM
  run_for(3000ms);
  EXPECT_TRUE(video_requests(sent<msg::CommandLong>()).empty());
  GcsConfig off;
  off.video.source.kind = VideoSourceKind::off;
  GroundStation quiet{off, clock};
  std::vector<msg::CommandLong> q;
  quiet.set_sink([&](const protocol::Message& m, link::Priority) {
    if (const auto* c = std::get_if<msg::CommandLong>(&m)) q.push_back(*c);
  });
  msg::CameraInformation ci;
  ci.flags = static_cast<std::uint32_t>(protocol::CameraCapFlags::HAS_VIDEO_STREAM);
  quiet.on_message(ci, 1, 100);
  gs.on_message(ci, 1, 100);
  for (auto t = 0ms; t < 60000ms; t += 10ms) {
    clock.advance(10ms);
    quiet.tick();
    gs.tick();
  }
  EXPECT_TRUE(video_requests(q).empty());
  const auto n = video_requests(sent<msg::CommandLong>()).size();  // a payload that never answers
  EXPECT_GE(n, 10u);
  EXPECT_LE(n, 20u);
}

}  // namespace
}  // namespace skytrack::gcs::station_test
