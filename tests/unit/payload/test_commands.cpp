#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "command_fixture.hpp"

namespace skytrack::payload {
namespace {

using namespace command_test;
constexpr std::uint32_t kCameraInfo = msg::CameraInformation::ID;
constexpr std::uint32_t kManagerInfo = msg::GimbalManagerInformation::ID;
constexpr std::uint32_t kDeviceInfo = msg::GimbalDeviceInformation::ID;
constexpr std::uint32_t kAttitude = msg::GimbalDeviceAttitudeStatus::ID;
constexpr float kAutopilotVersion = 148;  // AUTOPILOT_VERSION: not in the dialect, so never requestable

using namespace std::chrono_literals;

CommandTable make_table() {
  return CommandTable{Identity{1, 100, 154},
                      {.requestable = {kCameraInfo, kManagerInfo, kDeviceInfo},
                       .streamable = {msg::Heartbeat::ID, kAttitude, msg::CameraTrackingImageStatus::ID, 60003}}};
}



TEST(CommandTable, TrackRectangleAcceptedWithinTheImage) {
  auto t = make_table();
  const auto d = t.decide(cmd(MavCmd::CAMERA_TRACK_RECTANGLE, {0.2F, 0.3F, 0.4F, 0.5F, 0, 0, 0}), t0);
  EXPECT_TRUE(d.answer);
  EXPECT_EQ(d.from_component, 100);
  EXPECT_EQ(d.result, MavResult::ACCEPTED);
  ASSERT_TRUE(d.action);
  const auto& r = std::get<TrackRectangle>(*d.action);
  EXPECT_NEAR(r.x0, 0.2, 1e-6);
  EXPECT_NEAR(r.y1, 0.5, 1e-6);
}

TEST(CommandTable, BadRectanglesAndPointsAreDenied) {
  auto t = make_table();
  EXPECT_EQ(t.decide(cmd(MavCmd::CAMERA_TRACK_RECTANGLE, {0.5F, 0.3F, 0.4F, 0.5F}), t0).result,
            MavResult::DENIED);  // right before left
  EXPECT_EQ(t.decide(cmd(MavCmd::CAMERA_TRACK_RECTANGLE, {0.1F, 0.1F, 1.4F, 0.5F}), t0).result,
            MavResult::DENIED);
  EXPECT_EQ(t.decide(cmd(MavCmd::CAMERA_TRACK_RECTANGLE, {std::nanf(""), 0.1F, 0.4F, 0.5F}), t0).result,
            MavResult::DENIED);
  EXPECT_EQ(t.decide(cmd(MavCmd::CAMERA_TRACK_POINT, {-0.1F, 0.5F, 0.05F}), t0).result, MavResult::DENIED);
  const auto ok = t.decide(cmd(MavCmd::CAMERA_TRACK_POINT, {0.5F, 0.5F, 0.05F}), t0);
  EXPECT_EQ(ok.result, MavResult::ACCEPTED);
  EXPECT_TRUE(std::holds_alternative<TrackPoint>(*ok.action));
}

TEST(CommandTable, StopTracking) {
  auto t = make_table();
  const auto d = t.decide(cmd(MavCmd::CAMERA_STOP_TRACKING), t0);
  EXPECT_EQ(d.result, MavResult::ACCEPTED);
  EXPECT_TRUE(std::holds_alternative<StopTracking>(*d.action));
}

TEST(CommandTable, GimbalPitchYawInRadiansFromTheGimbalComponent) {
  auto t = make_table();
  const float nan = std::nanf("");
  const auto d = t.decide(cmd(MavCmd::DO_GIMBAL_MANAGER_PITCHYAW, {-30.0F, 45.0F, nan, nan, 0, 0, 0}, 154), t0);
  EXPECT_EQ(d.result, MavResult::ACCEPTED);
  EXPECT_EQ(d.from_component, 154);
  const auto& g = std::get<GimbalPitchYaw>(*d.action);
  EXPECT_NEAR(g.pitch_rad, -30.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(g.yaw_rad, 45.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_TRUE(std::isnan(g.pitch_rate_rads));
  EXPECT_EQ(t.decide(cmd(MavCmd::DO_GIMBAL_MANAGER_PITCHYAW, {nan, nan, nan, nan, 0, 0, 0}, 154), t0).result,
            MavResult::DENIED);
  EXPECT_EQ(t.decide(cmd(MavCmd::DO_GIMBAL_MANAGER_PITCHYAW, {1, 1, nan, nan, 0, 0, 3}, 154), t0).result,
            MavResult::DENIED);  // gimbal device 3 is not ours
}

TEST(CommandTable, RequestMessageForInformationMessages) {
  auto t = make_table();
  for (float id : {id_param(kCameraInfo), id_param(kManagerInfo), id_param(kDeviceInfo), id_param(kAttitude)}) {
    const auto d = t.decide(cmd(MavCmd::REQUEST_MESSAGE, {id}, 0), t0);
    EXPECT_EQ(d.result, MavResult::ACCEPTED) << id;
    EXPECT_EQ(std::get<RequestMessage>(*d.action).message_id, static_cast<std::uint32_t>(id));
  }
  EXPECT_EQ(t.decide(cmd(MavCmd::REQUEST_MESSAGE, {kAutopilotVersion}, 0), t0).result, MavResult::UNSUPPORTED);
}

TEST(CommandTable, SetMessageIntervalOnlyForStreams) {
  auto t = make_table();
  const auto d = t.decide(cmd(MavCmd::SET_MESSAGE_INTERVAL, {id_param(kAttitude), 50000.0F}), t0);
  EXPECT_EQ(d.result, MavResult::ACCEPTED);
  EXPECT_DOUBLE_EQ(std::get<SetMessageInterval>(*d.action).interval_us, 50000.0);
  EXPECT_EQ(t.decide(cmd(MavCmd::SET_MESSAGE_INTERVAL, {id_param(kCameraInfo), 50000.0F}), t0).result,
            MavResult::UNSUPPORTED);
  EXPECT_EQ(t.decide(cmd(MavCmd::SET_MESSAGE_INTERVAL, {id_param(kAttitude), -5.0F}), t0).result, MavResult::DENIED);
}

TEST(CommandTable, UnknownCommandsAreUnsupported) {
  auto t = make_table();
  const auto d = t.decide(cmd(static_cast<MavCmd>(400), {1.0F}), t0);  // COMPONENT_ARM_DISARM
  EXPECT_TRUE(d.answer);
  EXPECT_EQ(d.result, MavResult::UNSUPPORTED);
  EXPECT_FALSE(d.action);
}

TEST(CommandTable, OtherSystemsAndComponentsGetNoAnswer) {
  auto t = make_table();
  auto c = cmd(MavCmd::CAMERA_STOP_TRACKING);
  c.target_system = 2;
  EXPECT_FALSE(t.decide(c, t0).answer);
  c = cmd(MavCmd::CAMERA_STOP_TRACKING, {}, 1);  // the autopilot
  EXPECT_FALSE(t.decide(c, t0).answer);
  c = cmd(MavCmd::CAMERA_STOP_TRACKING, {50});  // another camera id
  EXPECT_FALSE(t.decide(c, t0).answer);
  // Tracking sent to the gimbal component is answered, as unsupported there.
  EXPECT_EQ(t.decide(cmd(MavCmd::CAMERA_STOP_TRACKING, {}, 154), t0).result, MavResult::UNSUPPORTED);
}

TEST(CommandTable, RetriesGetTheStoredResultWithoutRunningTwice) {
  auto t = make_table();
  auto c = cmd(MavCmd::CAMERA_TRACK_RECTANGLE, {0.2F, 0.3F, 0.4F, 0.5F});
  const auto first = t.decide(c, t0);
  ASSERT_TRUE(first.action);
  t.record_result(c, MavResult::FAILED, t0 + 40ms);  // the app found the patch flat
  c.confirmation = 1;
  const auto retry = t.decide(c, t0 + 2s);
  EXPECT_TRUE(retry.duplicate);
  EXPECT_FALSE(retry.action);
  EXPECT_EQ(retry.result, MavResult::FAILED);
  // A retry of a command that never arrived is executed.
  auto other = cmd(MavCmd::CAMERA_STOP_TRACKING);
  other.confirmation = 2;
  const auto lone = t.decide(other, t0 + 3s);
  EXPECT_FALSE(lone.duplicate);
  EXPECT_TRUE(lone.action);
  // Long after, the same retry is a new command again.
  const auto late = t.decide(c, t0 + 60s);
  EXPECT_FALSE(late.duplicate);
  EXPECT_TRUE(late.action);
}

}  // namespace
}  // namespace skytrack::payload
