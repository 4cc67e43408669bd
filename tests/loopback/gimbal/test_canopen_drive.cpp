// The canopen backend against simulated CiA 402 drives on the in-process CAN bus (real
// struct can_frame), stepped together on injected time: bring-up, profile-position moves with the
// set-point handshake, TPDO and SDO position, EMCY faults and reset, a silent drive (heartbeat
// consumer), a rebooting drive, foreign traffic on the bus.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <optional>
#include <random>

#include <skytrack/gimbal/canopen_driver.hpp>
#include <skytrack/gimbal/testing/cia402_sim.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;
using testing::Cia402SimDrive;
using testing::Cia402SimOptions;

class CanopenLoop : public ::testing::Test {
 protected:
  void start(int tpdo = 2) {
    cfg_.backend = Backend::canopen;
    cfg_.canopen.pan.node = 3;
    cfg_.canopen.tilt.node = 4;
    cfg_.canopen.tpdo = tpdo;
    cfg_.canopen.profile_velocity_cps = 20000;  // 2 rad/s at 100 µrad per count
    ASSERT_TRUE(cfg_.validate().empty()) << skytrack::to_string(cfg_.validate());
    pan_ = std::make_unique<Cia402SimDrive>(net_.open_endpoint(), Cia402SimOptions{3, tpdo, 10, 0, 1e6}, now_);
    tilt_ = std::make_unique<Cia402SimDrive>(net_.open_endpoint(), Cia402SimOptions{4, tpdo, 10, 0, 1e6}, now_);
    driver_ = std::make_unique<CanopenDriver>(cfg_, net_.open_endpoint(), now_);
  }
  void step(std::chrono::milliseconds total) {
    for (auto t = 0ms; t < total; t += 1ms) {
      now_ += 1ms;
      driver_->poll(now_);
      pan_->step(now_);
      tilt_->step(now_);
      if (extra_) extra_();
    }
  }
  bool step_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    for (auto t = 0ms; t < limit; t += 1ms) {
      step(1ms);
      if (done()) return true;
    }
    return false;
  }
  bool healthy() const { return driver_->health().state == HealthState::ok; }
  // Another node on the bus that sends, each step, the frame `make` builds (none when it returns
  // nullopt) from a seeded generator; the seed is printed.
  void add_noise(std::uint32_t seed, std::function<std::optional<can_frame>(std::mt19937&)> make) {
    std::cout << "seed=" << seed << "\n";
    noise_rng_.seed(seed);
    noise_ = net_.open_endpoint();
    extra_ = [this, make = std::move(make)] {
      if (auto f = make(noise_rng_)) (void)noise_->send(*f);
    };
  }
  // A frame to `can_id` of random length and bytes.
  static can_frame random_frame(std::mt19937& rng, std::uint32_t can_id) {
    can_frame f{};
    f.can_id = can_id;
    f.len = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    return f;
  }

  GimbalConfig cfg_;
  InProcessCanNetwork net_;
  MonoTime now_{std::chrono::seconds{10}};
  std::unique_ptr<Cia402SimDrive> pan_, tilt_;
  std::unique_ptr<CanopenDriver> driver_;
  std::function<void()> extra_;
  std::mt19937 noise_rng_;
  std::unique_ptr<CanBus> noise_;
};

TEST_F(CanopenLoop, BringsBothDrivesToOperationEnabled) {
  start();
  EXPECT_EQ(driver_->health().state, HealthState::degraded);  // configuring
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms)) << driver_->health().reason;
  for (auto* d : {pan_.get(), tilt_.get()}) {
    EXPECT_EQ(d->nmt(), canopen::NmtState::operational);
    EXPECT_EQ(d->state(), canopen::DriveState::operation_enabled);
  }
  EXPECT_TRUE(driver_->attitude().valid);
  EXPECT_GT(driver_->stats(Axis::pan).heartbeats, 0u);
  EXPECT_GT(driver_->stats(Axis::tilt).pdos, 0u);
}

TEST_F(CanopenLoop, AngleTargetsMoveTheDrivesThroughTheSetPointHandshake) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.25, -0.1, now_)));
  ASSERT_TRUE(step_until([&] { return pan_->position_counts() == 2500 && tilt_->position_counts() == -1000; }, 3000ms))
      << pan_->position_counts() << " " << tilt_->position_counts();
  step(50ms);
  EXPECT_NEAR(driver_->attitude().pan_rad, 0.25, 1e-9);
  EXPECT_NEAR(driver_->attitude().tilt_rad, -0.1, 1e-9);
  EXPECT_GE(pan_->setpoints_accepted(), 1u);
  EXPECT_GE(driver_->stats(Axis::pan).setpoints_acked, 1u);
  EXPECT_EQ(pan_->statusword() & canopen::sw::kSetPointAck, 0);  // handshake completed
  EXPECT_TRUE(healthy()) << driver_->health().reason;
}

TEST_F(CanopenLoop, RateSetpointsAreIntegratedIntoTargets) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.2, -0.1, now_)));
  step(1000ms);
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.0, 0.0, now_)));
  step(300ms);
  EXPECT_NEAR(driver_->attitude().pan_rad, 0.2, 0.03);
  EXPECT_NEAR(driver_->attitude().tilt_rad, -0.1, 0.03);
  EXPECT_GT(pan_->setpoints_accepted(), 10u);
}

TEST_F(CanopenLoop, PositionBySdoPollingWithoutATpdo) {
  start(0);
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms)) << driver_->health().reason;
  ASSERT_TRUE(driver_->command(Setpoint::angles(-0.3, 0.05, now_)));
  ASSERT_TRUE(step_until([&] { return std::abs(driver_->attitude().pan_rad + 0.3) < 1e-9; }, 3000ms));
  EXPECT_EQ(driver_->stats(Axis::pan).pdos, 0u);
  EXPECT_EQ(tilt_->position_counts(), 500);
}

TEST_F(CanopenLoop, EmergencyFaultsTheAxisAndAResetRecoversIt) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  tilt_->inject_fault(0x8611);
  step(5ms);
  ASSERT_EQ(driver_->health().state, HealthState::lost);
  EXPECT_NE(driver_->health().reason.find("tilt drive (node 4) fault: EMCY 0x8611 (following error)"), std::string::npos)
      << driver_->health().reason;
  EXPECT_FALSE(driver_->command(Setpoint::angles(0.1, 0.1, now_)));
  ASSERT_TRUE(step_until([&] { return healthy(); }, 3000ms)) << driver_->health().reason;
  EXPECT_EQ(tilt_->state(), canopen::DriveState::operation_enabled);
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.0, 0.1, now_)));
  EXPECT_TRUE(step_until([&] { return tilt_->position_counts() == 1000; }, 3000ms));
}

TEST_F(CanopenLoop, AStickyFaultStaysLostWithTheReason) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  pan_->set_fault_sticky(true);
  pan_->inject_fault(0x2310);
  step(2000ms);
  EXPECT_EQ(driver_->health().state, HealthState::lost);
  EXPECT_NE(driver_->health().reason.find("pan drive (node 3) fault: EMCY 0x2310"), std::string::npos) << driver_->health().reason;
  EXPECT_EQ(pan_->state(), canopen::DriveState::fault);
}

TEST_F(CanopenLoop, SilentDriveIsLostByTheHeartbeatConsumerAndRecovers) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  tilt_->set_silent(true);
  ASSERT_TRUE(step_until([&] { return driver_->health().state == HealthState::lost; }, 1000ms));
  EXPECT_NE(driver_->health().reason.find("tilt drive (node 4) lost"), std::string::npos) << driver_->health().reason;
  EXPECT_EQ(driver_->stats(Axis::tilt).phase, CanopenDriver::Phase::lost);
  const auto r = driver_->command(Setpoint::angles(0.1, 0.1, now_));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), DriverError::lost);
  EXPECT_TRUE(step_until([&] { return pan_->position_counts() == 1000; }, 2000ms));  // pan still obeys
  tilt_->set_silent(false);
  ASSERT_TRUE(step_until([&] { return healthy(); }, 3000ms)) << driver_->health().reason;
  EXPECT_EQ(driver_->stats(Axis::tilt).recoveries, 1u);
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.1, 0.1, now_)));
  EXPECT_TRUE(step_until([&] { return tilt_->position_counts() == 1000; }, 3000ms));
}

TEST_F(CanopenLoop, RebootedDriveIsConfiguredAgain) {
  start();
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms));
  pan_->reboot();
  step(20ms);
  EXPECT_NE(driver_->health().state, HealthState::ok);
  ASSERT_TRUE(step_until([&] { return healthy(); }, 3000ms)) << driver_->health().reason;
  EXPECT_EQ(pan_->nmt(), canopen::NmtState::operational);
  ASSERT_TRUE(driver_->command(Setpoint::angles(-0.05, 0.0, now_)));
  EXPECT_TRUE(step_until([&] { return pan_->position_counts() == -500; }, 3000ms));
}

TEST_F(CanopenLoop, ForeignTrafficDoesNotDisturbTheDrives) {
  start();
  add_noise(20261214, [](std::mt19937& rng) -> std::optional<can_frame> {
    // Other nodes' traffic (node ids 10…127) of every function code, random lengths and bytes.
    const std::uint32_t function = (rng() % 16) * 0x80;
    return random_frame(rng, function + 10 + rng() % 118);
  });
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms)) << driver_->health().reason;
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.05, 0.05, now_)));
  EXPECT_TRUE(step_until([&] { return pan_->position_counts() == 500 && tilt_->position_counts() == 500; }, 3000ms));
  EXPECT_TRUE(healthy()) << driver_->health().reason;
}

TEST_F(CanopenLoop, RecoversAfterRandomFramesAimedAtItsOwnNodes) {
  start();
  bool noisy = true;
  add_noise(1234567, [&noisy](std::mt19937& rng) -> std::optional<can_frame> {
    if (!noisy || rng() % 4 != 0) return std::nullopt;
    // NMT, EMCY, TPDOs, SDO both ways, heartbeat — for nodes 3 and 4 (and NMT to all).
    const std::uint32_t functions[] = {0x000, 0x080, 0x180, 0x280, 0x580, 0x600, 0x700};
    const std::uint32_t fn = functions[rng() % 7];
    return random_frame(rng, fn == 0 ? 0 : fn + 3 + rng() % 2);
  });
  ASSERT_TRUE(step_until([&] { return healthy(); }, 2000ms)) << driver_->health().reason;
  step(3000ms);  // 3 s of garbage on the drives' own identifiers
  noisy = false;
  ASSERT_TRUE(step_until([&] { return healthy(); }, 5000ms)) << driver_->health().reason;
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.07, -0.07, now_)));
  std::cout << "frames on the bus: " << net_.frames_sent() << ", pan emergencies " << driver_->stats(Axis::pan).emergencies
            << ", recoveries " << driver_->stats(Axis::pan).recoveries << "\n";
  EXPECT_TRUE(step_until([&] { return pan_->position_counts() == 700 && tilt_->position_counts() == -700; }, 5000ms))
      << pan_->position_counts() << " " << tilt_->position_counts() << " " << driver_->health().reason;
}

}  // namespace
}  // namespace skytrack::gimbal
