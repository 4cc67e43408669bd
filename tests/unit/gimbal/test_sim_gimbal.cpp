// The simulated gimbal: rate and acceleration limits, hard stops, encoder quantisation, command
// and measurement delays, all on injected time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <skytrack/gimbal/sim_gimbal.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;
const MonoTime t0{std::chrono::seconds{50}};

GimbalConfig config() {
  GimbalConfig c;
  c.pan = {-1.0, 1.0, 1.0, 4.0};
  c.tilt = {-0.5, 0.5, 1.0, 4.0};
  c.sim.command_delay_s = 0.0;
  c.sim.measurement_delay_s = 0.0;
  return c;
}

void run(SimGimbal& g, MonoTime from, std::chrono::milliseconds total, std::chrono::milliseconds step = 10ms) {
  for (auto t = step; t <= total; t += step) g.step(from + t);
}

TEST(SimGimbal, AccelerationThenRateLimit) {
  SimGimbal g{config(), t0};
  ASSERT_TRUE(g.command(Setpoint::rates(5.0, 0.0, t0)));
  run(g, t0, 100ms);
  EXPECT_NEAR(g.true_attitude().pan_rate_rads, 0.4, 1e-6);  // 4 rad/s² for 0.1 s
  EXPECT_NEAR(g.true_attitude().pan_rad, 0.5 * 4.0 * 0.01, 1e-3);
  run(g, t0 + 100ms, 400ms);
  EXPECT_NEAR(g.true_attitude().pan_rate_rads, 1.0, 1e-9);  // capped at the axis rate
}

TEST(SimGimbal, AngleModeArrivesWithoutOvershootBeyondOneCount) {
  SimGimbal g{config(), t0};
  ASSERT_TRUE(g.command(Setpoint::angles(0.6, -0.3, t0)));
  double max_pan = 0.0;
  for (int i = 1; i <= 300; ++i) {
    g.step(t0 + i * 10ms);
    max_pan = std::max(max_pan, g.true_attitude().pan_rad);
  }
  EXPECT_NEAR(g.true_attitude().pan_rad, 0.6, 1e-4);
  EXPECT_NEAR(g.true_attitude().tilt_rad, -0.3, 1e-4);
  EXPECT_LT(max_pan, 0.6 + 1e-3);
}

TEST(SimGimbal, HardStopHoldsTheAxis) {
  SimGimbal g{config(), t0};
  ASSERT_TRUE(g.command(Setpoint::rates(0.0, 1.0, t0)));
  run(g, t0, 2000ms);
  EXPECT_DOUBLE_EQ(g.true_attitude().tilt_rad, 0.5);
  EXPECT_DOUBLE_EQ(g.true_attitude().tilt_rate_rads, 0.0);
}

TEST(SimGimbal, EncoderQuantisesTheReportedAngle) {
  GimbalConfig c = config();
  c.encoder_rad_per_count = 0.01;
  SimGimbal g{c, t0};
  ASSERT_TRUE(g.command(Setpoint::angles(0.123, 0.0, t0)));
  run(g, t0, 3000ms);
  EXPECT_NEAR(g.true_attitude().pan_rad, 0.123, 1e-6);
  EXPECT_NEAR(g.attitude().pan_rad, 0.12, 1e-12);
  EXPECT_NEAR(std::fmod(g.attitude().pan_rad / 0.01, 1.0), 0.0, 1e-9);
}

TEST(SimGimbal, CommandDelayPostponesTheMotion) {
  GimbalConfig c = config();
  c.sim.command_delay_s = 0.05;
  SimGimbal g{c, t0};
  ASSERT_TRUE(g.command(Setpoint::rates(1.0, 0.0, t0)));
  run(g, t0, 50ms, 5ms);
  EXPECT_DOUBLE_EQ(g.true_attitude().pan_rate_rads, 0.0);
  run(g, t0 + 50ms, 50ms, 5ms);
  EXPECT_GT(g.true_attitude().pan_rate_rads, 0.15);
}

TEST(SimGimbal, MeasurementDelayReportsAnOlderState) {
  GimbalConfig c = config();
  c.sim.measurement_delay_s = 0.1;
  c.encoder_rad_per_count = 1e-6;
  SimGimbal g{c, t0};
  ASSERT_TRUE(g.command(Setpoint::rates(1.0, 0.0, t0)));
  run(g, t0, 1000ms);
  const Attitude truth = g.true_attitude();
  const Attitude seen = g.attitude();
  EXPECT_NEAR(truth.pan_rad - seen.pan_rad, 0.1, 1e-3);  // 1 rad/s for 0.1 s
  EXPECT_EQ(truth.stamp - seen.stamp, 100ms);
}

TEST(SimGimbal, LostRefusesCommands) {
  SimGimbal g{config(), t0};
  g.set_lost(true, "test");
  EXPECT_EQ(g.health().state, HealthState::lost);
  const auto r = g.command(Setpoint::rates(1.0, 0.0, t0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), DriverError::lost);
  g.set_lost(false);
  EXPECT_EQ(g.health().state, HealthState::ok);
  EXPECT_TRUE(g.command(Setpoint::rates(1.0, 0.0, t0)));
}

TEST(SimGimbal, RejectsNonFiniteSetpoints) {
  SimGimbal g{config(), t0};
  const auto r = g.command(Setpoint::rates(std::nan(""), 0.0, t0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), DriverError::not_finite);
}

}  // namespace
}  // namespace skytrack::gimbal
