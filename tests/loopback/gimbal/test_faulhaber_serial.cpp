// The faulhaber-serial backend against simulated FAULHABER controllers answering on a
// pseudo-terminal (the driver opens /dev/pts/N like a real port), on the real clock: enable and
// moves, rate setpoints, echo, a controller that stops answering (lost, commands stop, recovery),
// one that answers garbage, a power-cycled controller, fault flags.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <iostream>
#include <thread>

#include <skytrack/gimbal/byte_transport.hpp>
#include <skytrack/gimbal/faulhaber_driver.hpp>
#include <skytrack/gimbal/testing/faulhaber_sim.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;
using testing::FaulhaberSimLine;
using testing::FaulhaberSimNode;
using testing::SimBehaviour;
using testing::SimThread;

class FaulhaberLoop : public ::testing::Test {
 protected:
  void start(bool echo = false, std::uint32_t seed = 4242) {
    std::cout << "seed=" << seed << "\n";
    auto pty = open_pty_pair();
    ASSERT_TRUE(pty) << pty.error().what;
    pty_ = std::move(*pty);
    cfg_.backend = Backend::faulhaber_serial;
    cfg_.faulhaber.device = pty_.slave_path;
    cfg_.faulhaber.pan.node = 1;
    cfg_.faulhaber.tilt.node = 2;
    cfg_.faulhaber.tilt.invert = true;
    cfg_.faulhaber.tilt.zero_count = 100;
    // Generous: the build machine is shared and loaded; a real 115200 Bd line answers in ~1 ms.
    cfg_.faulhaber.reply_timeout_ms = 150;
    cfg_.faulhaber.lost_after_timeouts = 3;
    cfg_.faulhaber.retry_ms = 200;
    cfg_.faulhaber.status_every = 5;
    ASSERT_TRUE(cfg_.validate().empty()) << skytrack::to_string(cfg_.validate());
    sim_ = std::make_unique<FaulhaberSimLine>(std::move(pty_.device),
                                              std::vector<FaulhaberSimNode>{{1, 30000.0, 0, 1}, {2, 30000.0, 100, 1}},
                                              echo, seed, clock_.now());
    sim_thread_ = std::make_unique<SimThread>(*sim_);
    auto port = open_serial(pty_.slave_path, cfg_.faulhaber.baud);
    ASSERT_TRUE(port) << port.error().what;
    driver_ = std::make_unique<FaulhaberDriver>(cfg_, std::move(*port), clock_.now());
  }
  void TearDown() override {
    sim_thread_.reset();  // joins before the sim goes away
  }
  bool poll_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto end = clock_.now() + limit;
    while (clock_.now() < end) {
      driver_->poll(clock_.now());
      if (done()) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }
  void poll_for(std::chrono::milliseconds d) {
    (void)poll_until([] { return false; }, d);
  }
  bool healthy() const { return driver_->health().state == HealthState::ok; }

  SystemClock clock_;
  GimbalConfig cfg_;
  PtyPair pty_;
  std::unique_ptr<FaulhaberSimLine> sim_;
  std::unique_ptr<SimThread> sim_thread_;
  std::unique_ptr<FaulhaberDriver> driver_;
};

TEST_F(FaulhaberLoop, EnablesBothControllersAndMovesToAngleTargets) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  EXPECT_TRUE(sim_->enabled(1));
  EXPECT_TRUE(sim_->enabled(2));
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.2, -0.05, clock_.now())));
  // Tilt is inverted around count 100: −0.05 rad → 100 + 500.
  ASSERT_TRUE(poll_until([&] { return sim_->position(1) == 2000 && sim_->position(2) == 600; }, 5s))
      << sim_->position(1) << " " << sim_->position(2);
  ASSERT_TRUE(poll_until([&] { return std::abs(driver_->attitude().pan_rad - 0.2) < 1e-9 &&
                                      std::abs(driver_->attitude().tilt_rad + 0.05) < 1e-9; }, 2s));
  EXPECT_GE(driver_->stats(Axis::pan).moves, 1u);
  EXPECT_TRUE(healthy()) << driver_->health().reason;
}

TEST_F(FaulhaberLoop, RateSetpointsMoveTheAxisSteadily) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  const auto t0 = clock_.now();
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.5, 0.0, t0)));
  poll_for(600ms);
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.0, 0.0, clock_.now())));
  const double moved_s = seconds_between(t0, clock_.now());
  poll_for(300ms);
  const double stopped_at = driver_->attitude().pan_rad;
  poll_for(300ms);
  // ~0.5 rad/s for ~0.6 s of wall time. Loose bounds: the shared machine can starve either thread;
  // what matters is that it moved the right way, by the right order, and then stopped.
  EXPECT_GT(stopped_at, 0.25 * 0.5 * moved_s) << "timeouts " << driver_->stats(Axis::pan).timeouts;
  EXPECT_LT(stopped_at, 0.5 * moved_s + 0.05);
  EXPECT_NEAR(driver_->attitude().pan_rad, stopped_at, 0.005);
  EXPECT_GT(driver_->stats(Axis::pan).moves, 5u);
}

TEST_F(FaulhaberLoop, EchoingControllerIsUnderstood) {
  start(true);
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  ASSERT_TRUE(driver_->command(Setpoint::angles(-0.1, 0.0, clock_.now())));
  EXPECT_TRUE(poll_until([&] { return sim_->position(1) == -1000; }, 5s));
  // Echoes are recognised: a mismatched line can only be a late answer after a (load-induced) timeout.
  EXPECT_LE(driver_->stats(Axis::pan).garbage, driver_->stats(Axis::pan).timeouts);
  EXPECT_TRUE(healthy()) << driver_->health().reason;
}

TEST_F(FaulhaberLoop, ControllerThatStopsAnsweringIsLostThenRecovers) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  sim_->set_behaviour(2, SimBehaviour::silent);
  ASSERT_TRUE(poll_until([&] { return driver_->health().state == HealthState::lost; }, 5s));
  EXPECT_NE(driver_->health().reason.find("tilt controller (node 2) not answering: no answer to 2"), std::string::npos)
      << driver_->health().reason;
  EXPECT_GE(driver_->stats(Axis::tilt).timeouts, 3u);
  // Commands stop for the lost axis; the other axis still obeys.
  const auto r = driver_->command(Setpoint::angles(0.1, 0.1, clock_.now()));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), DriverError::lost);
  EXPECT_TRUE(poll_until([&] { return sim_->position(1) == 1000; }, 5s));
  EXPECT_EQ(sim_->target(2), 100);  // never sent a move while lost
  sim_->set_behaviour(2, SimBehaviour::normal);
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  EXPECT_EQ(driver_->stats(Axis::tilt).recoveries, 1u);
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.1, 0.1, clock_.now())));
  EXPECT_TRUE(poll_until([&] { return sim_->position(2) == 100 - 1000; }, 5s)) << sim_->position(2);
}

TEST_F(FaulhaberLoop, ControllerAnsweringGarbageIsLost) {
  start(false, 777);
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  sim_->set_behaviour(1, SimBehaviour::garbage);
  ASSERT_TRUE(poll_until([&] { return driver_->health().state == HealthState::lost; }, 5s));
  EXPECT_NE(driver_->health().reason.find("pan controller (node 1)"), std::string::npos) << driver_->health().reason;
  EXPECT_GE(driver_->stats(Axis::pan).garbage, 3u);
  // Tilt keeps working beside the babbling controller.
  (void)driver_->command(Setpoint::angles(0.0, -0.02, clock_.now()));
  EXPECT_TRUE(poll_until([&] { return sim_->position(2) == 300; }, 5s)) << sim_->position(2);
}

TEST_F(FaulhaberLoop, PowerCycledControllerIsEnabledAgain) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  sim_->power_cycle(1);
  ASSERT_FALSE(sim_->enabled(1));
  ASSERT_TRUE(poll_until([&] { return sim_->enabled(1); }, 5s))  // GST showed it disabled
      << driver_->health().reason << " garbage " << driver_->stats(Axis::pan).garbage << " timeouts "
      << driver_->stats(Axis::pan).timeouts << " requests " << sim_->requests(1);
  ASSERT_TRUE(driver_->command(Setpoint::angles(0.03, 0.0, clock_.now())));
  EXPECT_TRUE(poll_until([&] { return sim_->position(1) == 300; }, 5s));
}

TEST_F(FaulhaberLoop, FaultFlagsDegradeTheHealthWithTheReason) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  sim_->set_faults(2, {true, false, false});
  ASSERT_TRUE(poll_until([&] { return driver_->health().state == HealthState::degraded; }, 5s));
  EXPECT_NE(driver_->health().reason.find("tilt controller (node 2) fault: overtemperature"), std::string::npos)
      << driver_->health().reason;
  sim_->set_faults(2, {});
  EXPECT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
}

TEST_F(FaulhaberLoop, SerialLineGoneIsLostNamingTheDevice) {
  start();
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  sim_thread_.reset();
  sim_.reset();  // closes the pty master: the "cable" is gone
  ASSERT_TRUE(poll_until([&] { return driver_->health().state == HealthState::lost; }, 5s));
  EXPECT_NE(driver_->health().reason.find(pty_.slave_path), std::string::npos) << driver_->health().reason;
  EXPECT_FALSE(driver_->command(Setpoint::rates(0.1, 0.1, clock_.now())));
}

}  // namespace
}  // namespace skytrack::gimbal
