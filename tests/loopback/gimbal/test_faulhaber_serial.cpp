// The faulhaber-serial backend against simulated FAULHABER controllers answering on a
// pseudo-terminal (the driver opens /dev/pts/N like a real port): enable and moves, rate setpoints,
// echo, a controller that stops answering (lost, commands stop, recovery), one that answers
// garbage, a power-cycled controller, fault flags, the cable pulled.
//
// Time is a FakeClock. The driver and the simulated line take turns, and before the clock moves on
// every byte one side wrote has been read by the other: the bytes cross a real pty, but what the
// driver sees is what a line answering within a millisecond gives, whatever the machine's load.
#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <functional>
#include <iostream>

#include <skytrack/gimbal/faulhaber_driver.hpp>
#include <skytrack/gimbal/testing/faulhaber_sim.hpp>
#include <skytrack/shared/serial.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;
using testing::FaulhaberSimLine;
using testing::FaulhaberSimNode;
using testing::SimBehaviour;

// Counts the bytes that pass through a transport, so the test knows when a write has been read.
class CountedTransport final : public link::Transport {
 public:
  struct Counts {
    std::uint64_t read = 0;
    std::uint64_t written = 0;
  };
  CountedTransport(std::unique_ptr<link::Transport> inner, Counts& counts)
      : inner_{std::move(inner)}, counts_{counts} {}
  [[nodiscard]] expected<std::size_t, link::LinkError> read(std::span<std::uint8_t> buffer) override {
    auto n = inner_->read(buffer);
    if (n) counts_.read += *n;
    return n;
  }
  [[nodiscard]] expected<std::size_t, link::LinkError> write(std::span<const std::uint8_t> bytes) override {
    auto n = inner_->write(bytes);
    if (n) counts_.written += *n;
    return n;
  }
  [[nodiscard]] int fd() const override { return inner_->fd(); }
  void close() override { inner_->close(); }
  [[nodiscard]] bool is_datagram() const override { return false; }
  [[nodiscard]] std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<link::Transport> inner_;
  Counts& counts_;
};

bool wait_readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 1000) > 0;
}

class FaulhaberLoop : public ::testing::Test {
 protected:
  void start(bool echo = false, std::uint32_t seed = 4242) {
    std::cout << "seed=" << seed << "\n";
    auto pty = link::PtyPair::open();
    ASSERT_TRUE(pty) << pty.error().message();
    pty_ = std::make_unique<link::PtyPair>(std::move(*pty));
    cfg_.backend = Backend::faulhaber_serial;
    cfg_.faulhaber.device = pty_->slave_path();
    cfg_.faulhaber.pan.node = 1;
    cfg_.faulhaber.tilt.node = 2;
    cfg_.faulhaber.tilt.invert = true;
    cfg_.faulhaber.tilt.zero_count = 100;
    cfg_.faulhaber.reply_timeout_ms = 50;
    cfg_.faulhaber.lost_after_timeouts = 3;
    cfg_.faulhaber.retry_ms = 200;
    cfg_.faulhaber.status_every = 5;
    ASSERT_TRUE(cfg_.validate().empty()) << skytrack::to_string(cfg_.validate());
    sim_fd_ = pty_->master().fd();
    sim_ = std::make_unique<FaulhaberSimLine>(std::make_unique<CountedTransport>(pty_->take_master(), to_sim_),
                                              std::vector<FaulhaberSimNode>{{1, 30000.0, 0, 1}, {2, 30000.0, 100, 1}},
                                              echo, seed, clock_.now());
    auto port = link::open_serial(pty_->slave_path(), static_cast<std::uint32_t>(cfg_.faulhaber.baud));
    ASSERT_TRUE(port) << port.error().message();
    driver_fd_ = (*port)->fd();
    driver_ = std::make_unique<FaulhaberDriver>(cfg_, std::make_unique<CountedTransport>(std::move(*port), to_driver_),
                                                clock_.now());
  }
  // One millisecond of the line: the driver polls, then both sides answer until no byte is in flight.
  void step() {
    driver_->poll(clock_.now());
    for (int turn = 0; turn < 64; ++turn) {
      const bool to_sim = sim_ && to_driver_.written > to_sim_.read;
      const bool to_driver = sim_ && to_sim_.written > to_driver_.read;
      if (!to_sim && !to_driver) break;
      if (to_sim && wait_readable(sim_fd_)) sim_->step(clock_.now());
      if (to_driver && wait_readable(driver_fd_)) driver_->poll(clock_.now());
    }
    clock_.advance(1ms);
  }
  bool poll_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto end = clock_.now() + limit;
    while (clock_.now() < end) {
      step();
      if (done()) return true;
    }
    return false;
  }
  void poll_for(std::chrono::milliseconds d) {
    (void)poll_until([] { return false; }, d);
  }
  bool healthy() const { return driver_->health().state == HealthState::ok; }

  FakeClock clock_;
  GimbalConfig cfg_;
  std::unique_ptr<link::PtyPair> pty_;  // holds the slave open, so the master never sees a hang-up
  CountedTransport::Counts to_sim_;     // the simulated line's end (the pty master)
  CountedTransport::Counts to_driver_;  // the driver's end (the slave, opened by path)
  int sim_fd_ = -1;
  int driver_fd_ = -1;
  std::unique_ptr<FaulhaberSimLine> sim_;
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
  const double start_rad = driver_->attitude().pan_rad;
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.5, 0.0, clock_.now())));
  poll_for(200ms);
  const double steady_from_rad = driver_->attitude().pan_rad;
  poll_for(300ms);  // fifteen whole cycles: both readings at the same phase of the cycle
  const double steady_rate_rads = (driver_->attitude().pan_rad - steady_from_rad) / 0.3;
  poll_for(100ms);
  ASSERT_TRUE(driver_->command(Setpoint::rates(0.0, 0.0, clock_.now())));
  poll_for(300ms);
  const double stopped_at = driver_->attitude().pan_rad;
  poll_for(300ms);
  // Between readings fifteen cycles apart the axis moves at the commanded rate, to within 2 %.
  EXPECT_NEAR(steady_rate_rads, 0.5, 0.5 * 0.02);
  // In all, 0.5 rad/s for 0.6 s is 0.3 rad. The target is integrated once a cycle from the first cycle after
  // the command (up to a cycle early or late), and when the rate drops to zero it stops where the axis
  // was last measured: a position read the cycle before, of the target sent the cycle before that.
  // So the axis ends at most three cycles of motion short and at most one cycle long.
  const double moved_rad = stopped_at - start_rad;
  const double cycle_rad = 0.5 * cfg_.faulhaber.cycle_ms / 1000.0;
  const double encoder_slack_rad = 2.0 * cfg_.encoder_rad_per_count;
  EXPECT_GE(moved_rad, 0.3 - 3.0 * cycle_rad - encoder_slack_rad) << "timeouts " << driver_->stats(Axis::pan).timeouts;
  EXPECT_LE(moved_rad, 0.3 + cycle_rad + encoder_slack_rad);
  EXPECT_NEAR(driver_->attitude().pan_rad, stopped_at, 1e-9) << "it must hold still once the rate is zero";
  EXPECT_EQ(driver_->stats(Axis::pan).timeouts, 0u);
  EXPECT_GE(driver_->stats(Axis::pan).moves, 600u / static_cast<unsigned>(cfg_.faulhaber.cycle_ms) - 2u);
}

TEST_F(FaulhaberLoop, EchoingControllerIsUnderstood) {
  start(true);
  ASSERT_TRUE(poll_until([&] { return healthy(); }, 5s)) << driver_->health().reason;
  ASSERT_TRUE(driver_->command(Setpoint::angles(-0.1, 0.0, clock_.now())));
  EXPECT_TRUE(poll_until([&] { return sim_->position(1) == -1000; }, 5s));
  // Echoes are recognised, never taken for answers.
  EXPECT_EQ(driver_->stats(Axis::pan).garbage, 0u);
  EXPECT_EQ(driver_->stats(Axis::pan).timeouts, 0u);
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
  sim_.reset();  // closes the pty master: the "cable" is gone
  ASSERT_TRUE(poll_until([&] { return driver_->health().state == HealthState::lost; }, 5s));
  EXPECT_NE(driver_->health().reason.find(pty_->slave_path()), std::string::npos) << driver_->health().reason;
  EXPECT_FALSE(driver_->command(Setpoint::rates(0.1, 0.1, clock_.now())));
}

}  // namespace
}  // namespace skytrack::gimbal
