// Gimbal protocol v2 in the payload's two roles (gimbal_roles.hpp): control arbitration, setpoint decoding
// with NaN and frame flags, device filtering, and the ids each role puts in device and manager messages.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <skytrack/payload/gimbal_roles.hpp>
#include <skytrack/payload/telemetry.hpp>

namespace skytrack::payload {
namespace {

using protocol::MavCmd;
using protocol::MavResult;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr Party gcs_a{255, 190};
constexpr Party gcs_b{254, 1};
std::uint32_t f(protocol::GimbalDeviceFlags x) { return static_cast<std::uint32_t>(x); }

TEST(ControlArbiter, NobodyInControlLetsAnyoneSteer) {
  ControlArbiter a;
  EXPECT_TRUE(a.allows(gcs_a));
  EXPECT_TRUE(a.allows(gcs_b));
}

TEST(ControlArbiter, TakingPrimaryControlShutsOutTheOthers) {
  ControlArbiter a;
  ASSERT_EQ(a.configure({-2, -2, -1, -1}, gcs_a).result, MavResult::ACCEPTED);
  EXPECT_EQ(a.primary(), gcs_a);
  EXPECT_TRUE(a.allows(gcs_a));
  EXPECT_FALSE(a.allows(gcs_b));
}

TEST(ControlArbiter, SecondaryControlSharesAndExplicitIdsWork) {
  ControlArbiter a;
  ASSERT_EQ(a.configure({255, 190, 254, 1}, gcs_b).result, MavResult::ACCEPTED);
  EXPECT_EQ(a.primary(), gcs_a);
  EXPECT_EQ(a.secondary(), gcs_b);
  EXPECT_TRUE(a.allows(gcs_b));
  EXPECT_FALSE(a.allows(Party{1, 1}));
}

TEST(ControlArbiter, ReleaseOnlyByTheOneInControl) {
  ControlArbiter a;
  ASSERT_EQ(a.configure({-2, -2, -1, -1}, gcs_a).result, MavResult::ACCEPTED);
  ASSERT_EQ(a.configure({-3, -3, -1, -1}, gcs_b).result, MavResult::ACCEPTED);
  EXPECT_EQ(a.primary(), gcs_a) << "-3 from someone not in control changes nothing";
  ASSERT_EQ(a.configure({-3, -3, -1, -1}, gcs_a).result, MavResult::ACCEPTED);
  EXPECT_TRUE(a.primary().none());
  EXPECT_TRUE(a.allows(gcs_b)) << "released: anyone again";
}

TEST(ControlArbiter, NonIdValuesAreDeniedAndChangeNothing) {
  ControlArbiter a;
  ASSERT_EQ(a.configure({-2, -2, -1, -1}, gcs_a).result, MavResult::ACCEPTED);
  for (const std::array<float, 4> bad : {std::array<float, 4>{256, 1, -1, -1}, {1.5F, 1, -1, -1},
                                         {-4, 1, -1, -1}, {kNaN, 1, -1, -1}, {-1, -1, 0, 300}}) {
    EXPECT_EQ(a.configure(bad, gcs_b).result, MavResult::DENIED) << bad[0] << " " << bad[3];
    EXPECT_EQ(a.primary(), gcs_a);
  }
}

TEST(PointingFromAttitude, QuaternionGivesPitchAndYawInVehicleFrame) {
  const auto q = pan_tilt_quaternion(0.4, -0.3);
  const auto r = pointing_from_attitude(f(protocol::GimbalDeviceFlags::YAW_IN_VEHICLE_FRAME), q, kNaN, kNaN);
  EXPECT_NEAR(r.setpoint.yaw_rad, 0.4, 1e-6);
  EXPECT_NEAR(r.setpoint.pitch_rad, -0.3, 1e-6);
  EXPECT_TRUE(std::isnan(r.setpoint.pitch_rate_rads));
  EXPECT_TRUE(std::isnan(r.setpoint.yaw_rate_rads));
  EXPECT_FALSE(r.yaw_refused);
}

TEST(PointingFromAttitude, NanQuaternionMeansRatesOnly) {
  const auto r = pointing_from_attitude(f(protocol::GimbalDeviceFlags::YAW_IN_VEHICLE_FRAME),
                                        {kNaN, kNaN, kNaN, kNaN}, 0.2F, -0.1F);
  EXPECT_TRUE(std::isnan(r.setpoint.pitch_rad));
  EXPECT_TRUE(std::isnan(r.setpoint.yaw_rad));
  EXPECT_FLOAT_EQ(static_cast<float>(r.setpoint.pitch_rate_rads), 0.2F);
  EXPECT_FLOAT_EQ(static_cast<float>(r.setpoint.yaw_rate_rads), -0.1F);
}

TEST(PointingFromAttitude, EarthFrameYawIsRefusedPitchStillApplies) {
  const auto q = pan_tilt_quaternion(1.0, 0.2);
  for (const std::uint32_t flags : {f(protocol::GimbalDeviceFlags::YAW_IN_EARTH_FRAME),
                                    f(protocol::GimbalDeviceFlags::YAW_LOCK)}) {  // lock without frame = earth
    const auto r = pointing_from_attitude(flags, q, kNaN, 0.5F);
    EXPECT_TRUE(r.yaw_refused) << flags;
    EXPECT_TRUE(std::isnan(r.setpoint.yaw_rad));
    EXPECT_TRUE(std::isnan(r.setpoint.yaw_rate_rads));
    EXPECT_NEAR(r.setpoint.pitch_rad, 0.2, 1e-6);
  }
  // YAW_LOCK with the vehicle-frame flag: the explicit frame wins.
  const auto r = pointing_from_attitude(
      f(protocol::GimbalDeviceFlags::YAW_LOCK) | f(protocol::GimbalDeviceFlags::YAW_IN_VEHICLE_FRAME), q, kNaN, kNaN);
  EXPECT_FALSE(r.yaw_refused);
  EXPECT_NEAR(r.setpoint.yaw_rad, 1.0, 1e-6);
}

TEST(PointingFromAttitude, RetractAndNeutralFlagsAreReported) {
  const auto r = pointing_from_attitude(f(protocol::GimbalDeviceFlags::RETRACT), {kNaN, kNaN, kNaN, kNaN}, kNaN, kNaN);
  EXPECT_TRUE(r.retract);
  EXPECT_FALSE(r.neutral);
  const auto n = pointing_from_attitude(f(protocol::GimbalDeviceFlags::NEUTRAL), {1, 0, 0, 0}, kNaN, kNaN);
  EXPECT_TRUE(n.neutral);
}

TEST(PanTiltFromQuaternion, AllZeroOrNanIsNoAttitude) {
  EXPECT_FALSE(pan_tilt_from_quaternion({0, 0, 0, 0}).has_value());
  EXPECT_FALSE(pan_tilt_from_quaternion({1, kNaN, 0, 0}).has_value());
  const auto pt = pan_tilt_from_quaternion(pan_tilt_quaternion(-2.5, 1.2));
  ASSERT_TRUE(pt.has_value());
  EXPECT_NEAR(pt->pan_rad, -2.5, 1e-5);
  EXPECT_NEAR(pt->tilt_rad, 1.2, 1e-5);
}

TEST(DeviceFilter, OnlyOurManagerAddressingUsIsObeyed) {
  const DeviceFilter filter{Party{1, 1}, 1, 154};
  protocol::msg::GimbalDeviceSetAttitude m;
  m.target_system = 1;
  m.target_component = 154;
  EXPECT_TRUE(filter.accepts(m, Party{1, 1}));
  EXPECT_FALSE(filter.accepts(m, gcs_a)) << "a ground station is not our manager";
  m.target_component = 171;
  EXPECT_FALSE(filter.accepts(m, Party{1, 1})) << "another gimbal";
  m.target_component = 0;
  EXPECT_TRUE(filter.accepts(m, Party{1, 1}));
}

TEST(GimbalIds, EachRoleNamesTheDeviceAsTheSpecSays) {
  // Same component (manager role): 1 in both message sets. Separate device (device role): 0 in device
  // messages, the device's component id in the manager's.
  EXPECT_EQ(device_id_in_device_messages(GimbalRole::manager), 1);
  EXPECT_EQ(device_id_in_manager_messages(GimbalRole::manager, 154), 1);
  EXPECT_EQ(device_id_in_device_messages(GimbalRole::device), 0);
  EXPECT_EQ(device_id_in_manager_messages(GimbalRole::device, 154), 154);
  EXPECT_TRUE(names_our_device(0, 154));
  EXPECT_TRUE(names_our_device(1, 154));
  EXPECT_TRUE(names_our_device(154, 154));
  EXPECT_FALSE(names_our_device(171, 154));
  EXPECT_FALSE(names_our_device(2, 154));
}

}  // namespace
}  // namespace skytrack::payload
