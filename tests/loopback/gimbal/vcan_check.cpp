// gimbal_vcan_check: the canopen backend against two simulated CiA 402 drives on real SocketCAN
// (three CAN_RAW sockets on vcan0), on the real clock. Run inside the QEMU guest by qemu_vcan.sh
// (test_vcan_qemu.cpp); prints PASS, or FAIL with the step that failed, and exits 0/1.
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include <skytrack/gimbal/can_bus.hpp>
#include <skytrack/gimbal/canopen_driver.hpp>
#include <skytrack/gimbal/testing/cia402_sim.hpp>

using namespace skytrack;
using namespace skytrack::gimbal;
using namespace std::chrono_literals;

namespace {

int fail(const std::string& what) {
  std::printf("FAIL: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string ifname = argc > 1 ? argv[1] : "vcan0";
  auto open = [&](const char* who) {
    auto bus = open_socketcan(ifname);
    if (!bus) std::printf("FAIL: %s socket on %s: %s\n", who, ifname.c_str(), bus.error().what.c_str());
    return bus;
  };
  auto b_driver = open("driver");
  auto b_pan = open("pan drive");
  auto b_tilt = open("tilt drive");
  if (!b_driver || !b_pan || !b_tilt) return 1;

  SystemClock clock;
  GimbalConfig cfg;
  cfg.backend = Backend::canopen;
  cfg.canopen.interface = ifname;
  cfg.canopen.pan.node = 5;
  cfg.canopen.tilt.node = 6;
  // Generous for software emulation: a real drive answers an SDO within a few ms.
  cfg.canopen.sdo_timeout_ms = 300;
  cfg.canopen.heartbeat_period_ms = 100;
  cfg.canopen.heartbeat_timeout_ms = 600;
  if (auto bad = cfg.validate(); !bad.empty()) return fail(skytrack::to_string(bad));

  testing::Cia402SimDrive pan{std::move(*b_pan), {5, 2, 10, 0, 1e6}, clock.now()};
  testing::Cia402SimDrive tilt{std::move(*b_tilt), {6, 2, 10, 0, 1e6}, clock.now()};
  CanopenDriver driver{cfg, std::move(*b_driver), clock.now()};

  auto run_until = [&](const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto end = clock.now() + limit;
    while (clock.now() < end) {
      const auto now = clock.now();
      driver.poll(now);
      pan.step(now);
      tilt.step(now);
      if (done()) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  };
  auto healthy = [&] { return driver.health().state == HealthState::ok; };

  if (!run_until(healthy, 10s)) return fail("bring-up over " + ifname + ": " + driver.health().reason);
  std::printf("ok: both drives operation enabled over %s\n", ifname.c_str());

  if (!driver.command(Setpoint::angles(0.3, -0.2, clock.now()))) return fail("command refused");
  if (!run_until([&] { return pan.position_counts() == 3000 && tilt.position_counts() == -2000; }, 10s))
    return fail("move: pan " + std::to_string(pan.position_counts()) + " tilt " + std::to_string(tilt.position_counts()));
  std::printf("ok: profile-position move, %u set-points acknowledged\n", driver.stats(Axis::pan).setpoints_acked);

  tilt.set_silent(true);
  if (!run_until([&] { return driver.health().state == HealthState::lost; }, 10s)) return fail("silent drive not detected");
  std::printf("ok: silent drive lost: %s\n", driver.health().reason.c_str());
  tilt.set_silent(false);
  if (!run_until(healthy, 10s)) return fail("recovery after silence: " + driver.health().reason);
  std::printf("ok: recovered\n");

  pan.inject_fault(0x8611);
  if (!run_until([&] { return driver.health().state == HealthState::lost; }, 5s)) return fail("EMCY not noticed");
  std::printf("ok: %s\n", driver.health().reason.c_str());
  if (!run_until(healthy, 10s)) return fail("fault reset: " + driver.health().reason);
  std::printf("PASS: canopen backend over real SocketCAN (%s)\n", ifname.c_str());
  return 0;
}
