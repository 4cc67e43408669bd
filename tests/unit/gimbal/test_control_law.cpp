// Control law: pixel error → angle → counts, deadband, rate and slew limits, soft stops,
// feed-forward, latency compensation, predicted image shift, manual watchdog.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include <skytrack/gimbal/control_law.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;

Capabilities caps() {
  Capabilities c;
  c.limits = {AxisLimits{-1.0, 1.0, 3.0, 50.0}, AxisLimits{-0.5, 0.5, 3.0, 50.0}};
  c.encoder_rad_per_count = 1e-4;
  return c;
}

Attitude at(double pan, double tilt, MonoTime t) { return Attitude{pan, tilt, 0.0, 0.0, t, true}; }

// The law's answer to the target seen at pixel (x, y) at time t, the gimbal standing at (pan, tilt).
ControlOutput track(ControlLaw& law, double x_px, double y_px, MonoTime t, double pan_rad = 0.0, double tilt_rad = 0.0) {
  return law.track({{x_px, y_px}, {}, t, {}}, at(pan_rad, tilt_rad, t), t);
}

ControlParams plain() {
  ControlParams p;
  p.kd_s = 0.0;
  p.ff_gain = 0.0;
  p.latency_comp = 0.0;
  p.max_accel_rads2 = 100.0;
  return p;
}

const MonoTime t0{std::chrono::seconds{100}};

TEST(CameraModel, FocalLengthFromHorizontalFieldOfView) {
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};  // 90°: f = 320 / tan 45° = 320
  EXPECT_NEAR(cam.focal_px(), 320.0, 1e-9);
}

TEST(ControlLaw, PixelErrorBecomesAngleErrorAndCounts) {
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};
  // 32 px right, 16 px above the centre.
  const auto e = pixel_to_angle_error(cam, {320.0 + 32.0, 240.0 - 16.0});
  EXPECT_NEAR(e[0], std::atan(32.0 / 320.0), 1e-12);
  EXPECT_NEAR(e[1], std::atan(16.0 / 320.0), 1e-12);  // tilt up is positive, same focal length
  EXPECT_EQ(angle_to_counts(e[0], 1e-4), 997);         // 0.0996687 rad / 100 µrad
  ControlLaw law{plain(), cam, caps()};
  const auto out = track(law, 352.0, 224.0, t0);
  EXPECT_EQ(out[Axis::pan].error_counts, 997);
  EXPECT_EQ(out[Axis::tilt].error_counts, 500);
  EXPECT_EQ(out[Axis::pan].target_counts, 997);
}

TEST(ControlLaw, TargetAtCentreCommandsNothing) {
  ControlLaw law{plain(), CameraModel{}, caps()};
  const auto out = track(law, 320.0, 240.0, t0, 0.2, -0.1);
  EXPECT_EQ(out.setpoint[Axis::pan].mode, AxisMode::rate);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.0);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::tilt].value, 0.0);
}

TEST(ControlLaw, ProportionalRateWithSignsOfTheFrames) {
  ControlParams p = plain();
  p.kp_per_s = 2.0;
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};
  ControlLaw law{p, cam, caps()};
  // Target left of and below the centre: pan left (negative), tilt down (negative).
  const auto out = track(law, 320.0 - 64.0, 240.0 + 32.0, t0);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 2.0 * std::atan(-64.0 / 320.0), 1e-9);
  EXPECT_NEAR(out.setpoint[Axis::tilt].value, 2.0 * std::atan(-32.0 / 320.0), 1e-9);
}

TEST(ControlLaw, DeadbandSuppressesSmallErrorsOnly) {
  ControlParams p = plain();
  p.deadband_px = 3.0;
  ControlLaw law{p, CameraModel{}, caps()};
  auto out = track(law, 322.0, 240.0, t0);
  EXPECT_TRUE(out[Axis::pan].in_deadband);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.0);
  out = track(law, 324.0, 240.0, t0 + 33ms);
  EXPECT_FALSE(out[Axis::pan].in_deadband);
  EXPECT_GT(out.setpoint[Axis::pan].value, 0.0);
}

TEST(ControlLaw, RateIsCappedByTheLawAndByTheAxis) {
  ControlParams p = plain();
  p.kp_per_s = 50.0;
  p.max_rate_rads = 0.8;
  ControlLaw law{p, CameraModel{}, caps()};
  const auto out = track(law, 600.0, 20.0, t0);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.8);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::tilt].value, 0.8);
  p.max_rate_rads = 10.0;
  ControlLaw law2{p, CameraModel{}, caps()};
  ControlOutput out2;
  for (int i = 0; i < 5; ++i)  // past the slew ramp (50 rad/s² here)
    out2 = track(law2, 600.0, 240.0, t0 + i * 33ms);
  EXPECT_DOUBLE_EQ(out2.setpoint[Axis::pan].value, 3.0);
}

TEST(ControlLaw, SlewLimitRampsTheRate) {
  ControlParams p = plain();
  p.kp_per_s = 50.0;
  p.max_accel_rads2 = 6.0;
  ControlLaw law{p, CameraModel{}, caps()};
  auto out = track(law, 600.0, 240.0, t0);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 6.0 / 30.0, 1e-9);  // first step: the default 1/30 s
  out = track(law, 600.0, 240.0, t0 + 50ms);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 6.0 / 30.0 + 6.0 * 0.05, 1e-9);
}

TEST(ControlLaw, SoftStopBrakesBeforeTheHardStop) {
  ControlParams p = plain();
  p.kp_per_s = 50.0;
  p.soft_margin_rad = 0.1;
  p.max_accel_rads2 = 8.0;
  p.stop_lead_s = 0.0;
  ControlLaw law{p, CameraModel{}, caps()};
  // Pan at 0.88 rad, soft stop at 0.9: at most √(2·8·0.02) ≈ 0.566 rad/s toward it.
  auto out = track(law, 600.0, 240.0, t0, 0.88, 0);
  for (int i = 1; i < 10; ++i)
    out = track(law, 600.0, 240.0, t0 + i * 33ms, 0.88, 0);
  EXPECT_TRUE(out[Axis::pan].at_soft_stop);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, std::sqrt(2.0 * 8.0 * 0.02), 1e-9);
  // Beyond the soft stop: nothing further out, but moving back is allowed.
  out = track(law, 600.0, 240.0, t0 + 400ms, 0.95, 0);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.0);
  EXPECT_LE(out[Axis::pan].target_rad, 0.9);
  out = track(law, 40.0, 240.0, t0 + 433ms, 0.95, 0);
  EXPECT_LT(out.setpoint[Axis::pan].value, 0.0);
}

TEST(ControlLaw, SoftStopAllowsForTheReactionTime) {
  ControlParams p = plain();
  p.kp_per_s = 50.0;
  p.soft_margin_rad = 0.1;
  p.max_accel_rads2 = 8.0;
  p.stop_lead_s = 0.1;
  ControlLaw law{p, CameraModel{}, caps()};
  ControlOutput out;
  for (int i = 0; i < 10; ++i)
    out = track(law, 600.0, 240.0, t0 + i * 33ms, 0.88, 0);
  // v·L + v²/(2a) = d  →  v = a(√(L² + 2d/a) − L)
  const double v = 8.0 * (std::sqrt(0.01 + 2.0 * 0.02 / 8.0) - 0.1);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, v, 1e-9);
  EXPECT_NEAR(v * 0.1 + v * v / 16.0, 0.02, 1e-12);
}

TEST(ControlLaw, AngleOutputClampsTheTargetToTheSoftStops) {
  ControlParams p = plain();
  p.angle_output = 1.0;
  p.soft_margin_rad = 0.05;
  ControlLaw law{p, CameraModel{}, caps()};
  const auto out = track(law, 630.0, 10.0, t0, 0.9, 0.4);
  EXPECT_EQ(out.setpoint[Axis::pan].mode, AxisMode::angle);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.95);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::tilt].value, 0.45);
  EXPECT_EQ(out[Axis::pan].target_counts, 9500);
}

TEST(ControlLaw, FeedForwardOfTheTrackerVelocity) {
  ControlParams p = plain();
  p.kp_per_s = 0.0;
  p.ff_gain = 1.0;
  p.ff_raw_image = 0.0;  // velocity already free of the gimbal's motion
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};
  ControlLaw law{p, cam, caps()};
  // At the centre, 32 px/s right is 32/320 = 0.1 rad/s.
  const auto out = law.track({{320.0, 240.0}, PixelVelocity{32.0, -16.0}, t0, {}}, at(0, 0, t0), t0);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 0.1, 1e-9);
  EXPECT_NEAR(out.setpoint[Axis::tilt].value, 0.05, 1e-9);
  // Raw image velocity includes the gimbal's own rate: the target's rate adds it back.
  p.ff_raw_image = 1.0;
  ControlLaw raw{p, cam, caps()};
  Attitude moving = at(0, 0, t0);
  moving.pan_rate_rads = 0.2;
  const auto out2 = raw.track({{320.0, 240.0}, PixelVelocity{32.0, 0.0}, t0, moving}, moving, t0);
  EXPECT_NEAR(out2.setpoint[Axis::pan].value, 0.3, 1e-9);
}

TEST(ControlLaw, LatencyCompensationRemovesTheGimbalMotionSinceCapture) {
  ControlParams p = plain();
  p.kp_per_s = 1.0;
  p.latency_comp = 1.0;
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};
  ControlLaw law{p, cam, caps()};
  const double seen = std::atan(64.0 / 320.0);
  // The frame was taken at pan 0; the gimbal has since turned right by exactly that error.
  const auto out = law.track({{384.0, 240.0}, {}, t0, at(0.0, 0, t0)}, at(seen, 0, t0 + 80ms), t0 + 80ms);
  EXPECT_NEAR(out[Axis::pan].error_rad, 0.0, 1e-12);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 0.0, 1e-12);
}

TEST(ControlLaw, DerivativeDampsAClosingError) {
  ControlParams p = plain();
  p.kp_per_s = 0.0;
  p.kd_s = 1.0;
  p.d_cutoff_hz = 100.0;
  ControlLaw law{p, CameraModel{}, caps()};
  (void)track(law, 400.0, 240.0, t0);
  const auto out = track(law, 380.0, 240.0, t0 + 33ms);
  EXPECT_LT(out.setpoint[Axis::pan].value, 0.0);  // error shrinking → D term opposes
}

TEST(ControlLaw, PredictedImageShiftOpposesThePan) {
  ControlParams p = plain();
  const CameraModel cam{640, 480, std::numbers::pi / 2.0};
  ControlLaw law{p, cam, caps()};
  const auto out = track(law, 420.0, 140.0, t0);
  ASSERT_GT(out.setpoint[Axis::pan].value, 0.0);
  const PixelPoint shift = out.predicted_shift_px(0.1);
  EXPECT_NEAR(shift.x_px, -out.setpoint[Axis::pan].value * 320.0 * 0.1, 1e-9);  // scene moves left
  EXPECT_NEAR(shift.y_px, out.setpoint[Axis::tilt].value * 320.0 * 0.1, 1e-9);  // tilt up: scene moves down
}

TEST(ControlLaw, ManualRatesScaleTheJoystick) {
  ControlParams p = plain();
  p.manual_rate_rads = 0.5;
  ControlLaw law{p, CameraModel{}, caps()};
  const auto out = law.manual({0.4, -1.7, t0}, at(0, 0, t0), t0 + 100ms);
  EXPECT_FALSE(out.manual_expired);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, 0.2, 1e-12);
  EXPECT_NEAR(out.setpoint[Axis::tilt].value, -0.5, 1e-12);  // clamped to −1
}

TEST(ControlLaw, ManualWatchdogZeroesAStaleSetpoint) {
  ControlParams p = plain();
  p.manual_timeout_s = 0.5;
  ControlLaw law{p, CameraModel{}, caps()};
  auto out = law.manual({1.0, 1.0, t0}, at(0, 0, t0), t0 + 490ms);
  EXPECT_FALSE(out.manual_expired);
  EXPECT_GT(out.setpoint[Axis::pan].value, 0.0);
  out = law.manual({1.0, 1.0, t0}, at(0, 0, t0), t0 + 510ms);
  EXPECT_TRUE(out.manual_expired);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::pan].value, 0.0);
  EXPECT_DOUBLE_EQ(out.setpoint[Axis::tilt].value, 0.0);
}

TEST(ControlLaw, HoldBrakesWithinTheSlewLimit) {
  ControlParams p = plain();
  p.max_accel_rads2 = 3.0;
  ControlLaw law{p, CameraModel{}, caps()};
  (void)law.manual({1.0, 0.0, t0}, at(0, 0, t0), t0);
  auto out = law.manual({1.0, 0.0, t0}, at(0, 0, t0), t0 + 200ms);
  const double fast = out.setpoint[Axis::pan].value;
  out = law.hold(at(0, 0, t0), t0 + 233ms);
  EXPECT_NEAR(out.setpoint[Axis::pan].value, fast - 3.0 * 0.033, 1e-9);
}

}  // namespace
}  // namespace skytrack::gimbal
