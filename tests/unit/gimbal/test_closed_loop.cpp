// The control law closing the loop through the simulated gimbal and a pinhole camera: a static
// target is centred without overshooting a hard stop, a moving one is followed, and feed-forward
// shrinks the following error. Pure simulation on injected time (30 fps, sim delays on).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/gimbal/sim_gimbal.hpp>

namespace skytrack::gimbal {
namespace {

using namespace std::chrono_literals;

struct Loop {
  GimbalConfig cfg;
  CameraModel cam{640, 480, 1.0};
  ControlParams params;
  Loop() {
    cfg.pan = {-1.0, 1.0, 2.0, 10.0};
    cfg.tilt = {-0.8, 0.3, 2.0, 10.0};
    cfg.sim.command_delay_s = 0.02;
    cfg.sim.measurement_delay_s = 0.01;
  }
  // Where a target at world direction (pan, tilt) appears for a gimbal at `g`.
  [[nodiscard]] PixelPoint project(double pan, double tilt, const Attitude& g) const {
    const double f = cam.focal_px();
    return {cam.width_px / 2.0 + f * std::tan(pan - g.pan_rad), cam.height_px / 2.0 - f * std::tan(tilt - g.tilt_rad)};
  }
  // Runs `seconds` at 30 fps; returns the last centring error in px; `target` gives the world
  // direction at a time; velocity is the exact image velocity (what a converged Kalman would give).
  template <class Target>
  double run(double seconds, Target target, double* worst_pan_rad = nullptr) {
    MonoTime t{std::chrono::seconds{5}};
    SimGimbal sim{cfg, t};
    ControlLaw law{params, cam, sim.capabilities()};
    double err_px = 0.0;
    const auto frame = std::chrono::microseconds{33333};
    PixelPoint last_p{};
    bool have_last = false;
    for (int i = 0; i < static_cast<int>(seconds * 30); ++i) {
      const MonoTime capture = t;
      const Attitude at_capture = sim.true_attitude();
      const auto [pan, tilt] = target(seconds_between(MonoTime{std::chrono::seconds{5}}, capture));
      const PixelPoint p = project(pan, tilt, at_capture);
      std::optional<PixelVelocity> v;
      if (have_last) v = PixelVelocity{(p.x_px - last_p.x_px) * 30.0, (p.y_px - last_p.y_px) * 30.0};
      last_p = p;
      have_last = true;
      err_px = std::hypot(p.x_px - cam.width_px / 2.0, p.y_px - cam.height_px / 2.0);
      t += 15ms;  // processing latency between capture and command
      sim.step(t);
      const auto out = law.track({p, v, capture, sim.attitude()}, sim.attitude(), t);
      EXPECT_TRUE(sim.command(out.setpoint));
      t = capture + frame;
      sim.step(t);
      if (worst_pan_rad) *worst_pan_rad = std::max(*worst_pan_rad, sim.true_attitude().pan_rad);
    }
    return err_px;
  }
};

TEST(ClosedLoop, StaticTargetIsCentred) {
  Loop loop;
  const double err = loop.run(4.0, [](double) { return std::pair{0.3, -0.15}; });
  EXPECT_LT(err, 2.0);
}

TEST(ClosedLoop, TargetBeyondTheStopEndsAtTheSoftStop) {
  Loop loop;
  double worst = -10.0;
  (void)loop.run(4.0, [](double) { return std::pair{1.3, 0.0}; }, &worst);
  EXPECT_LE(worst, 1.0 - loop.params.soft_margin_rad + 1e-3);  // never reached the hard stop
  EXPECT_GT(worst, 1.0 - loop.params.soft_margin_rad - 0.01);
}

TEST(ClosedLoop, FeedForwardShrinksTheFollowingError) {
  auto moving = [](double s) { return std::pair{-0.4 + 0.25 * s, -0.2 + 0.05 * std::sin(s)}; };
  Loop with_ff;
  with_ff.params.ff_gain = 1.0;
  const double err_ff = with_ff.run(4.0, moving);
  Loop without_ff;
  without_ff.params.ff_gain = 0.0;
  const double err_plain = without_ff.run(4.0, moving);
  std::cout << "following error: " << err_ff << " px with feed-forward, " << err_plain << " px without\n";
  EXPECT_LT(err_ff, 0.5 * err_plain);
  EXPECT_LT(err_ff, 6.0);
}

}  // namespace
}  // namespace skytrack::gimbal
