// Issue 6, end-to-end test 5: manual control. The operator's ground station is the test process itself (the
// real gcs library, see operator_station.hpp) reading an SDL2 virtual joystick through gcs::SdlJoystick and
// gcs::StickInterpreter, exactly as the console wires them (poll -> interpret -> GroundStation's setpoint
// streamer -> signed uplink); the real skytrack-payload (simulated camera and gimbal) behind a real
// skytrack-link pass-through. What the gimbal does is read from the payload's GIMBAL_DEVICE_ATTITUDE_STATUS.
#include <SDL.h>
#include <gtest/gtest.h>

#include <csignal>
#include <functional>
#include <sstream>
#include <thread>

#include "skytrack/test/counters.hpp"
#include "operator_station.hpp"
#include "skytrack/gcs/joystick/sdl_joystick.hpp"
#include "skytrack/test/virtual_pad.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

// The configuration under test; every bound below is derived from these.
constexpr int kSetpointTimeoutMs = 500;   // payload watchdogs.setpoint_timeout_ms
constexpr int kGcsTimeoutMs = 10000;      // payload watchdogs.gcs_timeout_ms: beyond the freeze's bound, so only
                                          // the setpoint watchdog can stop the gimbal there
constexpr double kManRate = 0.5;          // GMB_MAN_RATE, rad/s at full deflection
constexpr double kMaxAccel = 8.0;         // GMB_MAX_ACC, rad/s^2 (the sim axes allow 10)
constexpr double kSimCommandDelayS = 0.02;
constexpr double kSimMeasurementDelayS = 0.01;
constexpr double kAttitudeHz = 50;
constexpr int kLinkLatencyMs = 30;        // skytrack-link on the uplink
constexpr double kDeadband = 0.05;        // the ground station's stick deadband (both axes)
constexpr std::int16_t kHalf = 16384;     // half deflection, raw SDL units
constexpr double kStoppedRads = 1e-3;     // |rate| below this on both axes = stopped

double shaped(std::int16_t raw) {  // QGC-style deadband rescale, what the ground station sends (|x| >= deadband)
  const double x = raw / 32767.0;
  return (std::abs(x) - kDeadband) / (1 - kDeadband) * (x < 0 ? -1 : 1);
}

// Setpoints (GIMBAL_MANAGER_SET_MANUAL_CONTROL) that left the ground station since wire index `from`.
struct SentSetpoint {
  MonoTime at;
  double pitch_rate, yaw_rate;
};
std::vector<SentSetpoint> setpoints(const std::vector<WireFrame>& wire, std::size_t from) {
  std::vector<SentSetpoint> out;
  for (std::size_t i = from; i < wire.size(); ++i) {
    if (!wire[i].outgoing) continue;
    if (auto m = wire[i].frame.as<msg::GimbalManagerSetManualControl>()) out.push_back({wire[i].at, m->pitch_rate, m->yaw_rate});
  }
  return out;
}

// What the ground station sent after the stick let go (setpoints since then): the streamer may still send
// the old deflection once (its timer can run before the next joystick read), then exactly one zero, then
// nothing. Returns the zero; fails the test otherwise.
std::optional<SentSetpoint> one_zero_then_silence(const std::vector<SentSetpoint>& sent, const char* what) {
  std::size_t zeros = 0, first_zero = sent.size();
  for (std::size_t i = 0; i < sent.size(); ++i) {
    if (sent[i].pitch_rate == 0.0 && sent[i].yaw_rate == 0.0) {
      ++zeros;
      if (first_zero == sent.size()) first_zero = i;
    }
  }
  EXPECT_EQ(zeros, 1U) << what << " sends one zero";
  EXPECT_EQ(first_zero + 1, sent.size()) << what << ": nothing after the zero";
  EXPECT_LE(first_zero, 1U) << what << ": at most one stale deflection before the zero";
  if (zeros != 1) return std::nullopt;
  return sent[first_zero];
}

// The first sample at or after `from` (payload time) from which on the gimbal stays stopped until `until`.
std::optional<MonoTime> stopped_from(const std::vector<AttitudeSample>& s, const PayloadTime& pt, MonoTime from,
                                     MonoTime until) {
  std::optional<MonoTime> first;
  for (const auto& a : s) {
    const MonoTime t = pt.at(a.boot_ms);
    if (t < from || t > until) continue;
    const bool still = std::abs(a.pan_rate) < kStoppedRads && std::abs(a.tilt_rate) < kStoppedRads;
    if (!still) first.reset();
    else if (!first) first = t;
  }
  return first;
}

struct Rates {
  double pan = NAN, tilt = NAN;            // mean of the reported rates
  double pan_slope = NAN, tilt_slope = NAN;  // least-squares slope of the reported angles over payload time
  std::size_t n = 0;
};
Rates rates_between(const std::vector<AttitudeSample>& s, const PayloadTime& pt, MonoTime from, MonoTime until) {
  Rates r;
  double sp = 0, st = 0, sx = 0, sxx = 0, sxp = 0, sxt = 0, sap = 0, sat = 0;
  for (const auto& a : s) {
    const MonoTime t = pt.at(a.boot_ms);
    if (t < from || t > until) continue;
    const double x = seconds_between(from, t);
    ++r.n;
    sp += a.pan_rate;
    st += a.tilt_rate;
    sx += x;
    sxx += x * x;
    sap += a.pan;
    sat += a.tilt;
    sxp += x * a.pan;
    sxt += x * a.tilt;
  }
  if (r.n < 3) return r;
  const double n = static_cast<double>(r.n);
  r.pan = sp / n;
  r.tilt = st / n;
  const double den = n * sxx - sx * sx;
  r.pan_slope = (n * sxp - sx * sap) / den;
  r.tilt_slope = (n * sxt - sx * sat) / den;
  return r;
}

// The payload's configuration under test: the sim gimbal with its delays, the watchdogs, attitude often
// (time resolution) and little else, so a frozen ground station's socket holds what arrives.
SystemOptions manual_control_system() {
  SystemOptions o;
  o.seed = 605;
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", std::to_string(kLinkLatencyMs)};
  std::ostringstream gimbal;
  gimbal << "{ backend: sim, sim: { command_delay_s: " << kSimCommandDelayS << ", measurement_delay_s: "
         << kSimMeasurementDelayS << " }, control: { GMB_MAN_RATE: " << kManRate << ", GMB_MAX_ACC: " << kMaxAccel
         << " } }";
  o.gimbal_yaml = gimbal.str();
  std::ostringstream extra;
  extra << "watchdogs: { gcs_timeout_ms: " << kGcsTimeoutMs << ", setpoint_timeout_ms: " << kSetpointTimeoutMs << " }\n"
        << "telemetry: { attitude_hz: " << kAttitudeHz
        << ", tracker_status_hz: 2, tracking_status_hz: 1, manager_status_hz: 1, frames_hz: 0 }\n";
  o.extra_yaml = extra.str();
  return o;
}

// The operator's side once the payload is discovered, and the bounds derived from the configuration.
struct Operator {
  OperatorStation& op;
  VirtualPad& stick;
  std::function<void()> console_turn;  // what the console does between loop turns
  PayloadTime pt;
  double rate = 0;       // rad/s per axis at half deflection
  double margin_ms = 0;  // on the payload's reaction to a stop, link latency included
};

// --- 1. deflect: half right, half back (pitch down); returns when the stick is let go ---
void deflection_moves_the_gimbal_at_the_shaped_rate(Operator& o, MonoTime& release) {
  const std::size_t mark = o.op.wire().size();
  o.stick.set_axes(kHalf, kHalf);
  const MonoTime deflect = o.op.now();
  o.op.run_for(1500ms, o.console_turn);
  release = o.op.now();
  const auto r = rates_between(attitudes(o.op.wire(), mark), o.pt, deflect + 600ms, release);
  std::cout << "manual: deflected right+down: pan " << r.pan << " rad/s (slope " << r.pan_slope << "), tilt "
            << r.tilt << " rad/s (slope " << r.tilt_slope << "), expected +/-" << o.rate << ", " << r.n << " samples\n";
  ASSERT_GT(r.n, 20U);
  EXPECT_NEAR(r.pan, o.rate, 0.02 * o.rate) << "stick right = pan right at the shaped rate";
  EXPECT_NEAR(r.tilt, -o.rate, 0.02 * o.rate) << "stick back = pitch down at the shaped rate";
  EXPECT_NEAR(r.pan_slope, o.rate, 0.1 * o.rate) << "the reported angle moves at the reported rate";
  EXPECT_NEAR(r.tilt_slope, -o.rate, 0.1 * o.rate);
  const auto sent = setpoints(o.op.wire(), mark);
  ASSERT_FALSE(sent.empty());
  EXPECT_NEAR(sent.back().yaw_rate, shaped(kHalf), 1e-6);
  EXPECT_NEAR(sent.back().pitch_rate, -shaped(kHalf), 1e-6);
}

// --- 2. release: the stick back to centre; one zero setpoint goes out, the gimbal stops ---
void release_sends_one_zero_and_stops_the_gimbal(Operator& o, MonoTime release) {
  const std::size_t mark = o.op.wire().size();
  o.stick.set_axes(0, 0);
  o.op.run_for(1500ms, o.console_turn);
  ASSERT_TRUE(one_zero_then_silence(setpoints(o.op.wire(), mark), "release"));
  const auto stop = stopped_from(attitudes(o.op.wire(), mark), o.pt, release, o.op.now());
  ASSERT_TRUE(stop) << "the gimbal did not stop after release";
  std::cout << "manual: release -> gimbal stopped in " << ms_between(release, *stop) << " ms (watchdog "
            << kSetpointTimeoutMs << " ms)\n";
  EXPECT_LT(ms_between(release, *stop), kSetpointTimeoutMs) << "release stops it within the watchdog time";
}

// --- 3. freeze mid-deflection: half left, half forward, then the ground station stops (no joystick
// polling, no streamer, nothing sent: the whole console hangs), the payload's setpoint watchdog stops it ---
void a_frozen_ground_station_is_stopped_by_the_setpoint_watchdog(Operator& o) {
  const std::size_t mark = o.op.wire().size();
  o.stick.set_axes(-kHalf, -kHalf);
  const MonoTime deflect = o.op.now();
  o.op.run_for(1000ms, o.console_turn);
  const auto before_freeze = setpoints(o.op.wire(), mark);
  ASSERT_FALSE(before_freeze.empty());
  const MonoTime last_sent = before_freeze.back().at;
  EXPECT_NEAR(before_freeze.back().yaw_rate, -shaped(kHalf), 1e-6);
  EXPECT_NEAR(before_freeze.back().pitch_rate, shaped(kHalf), 1e-6);
  const MonoTime freeze = o.op.now();
  std::this_thread::sleep_for(std::chrono::milliseconds{kSetpointTimeoutMs} +
                              std::chrono::milliseconds{static_cast<int>(o.margin_ms)} + 500ms);
  const MonoTime thaw = o.op.now();
  o.op.station().spin(0ms);  // read what queued up in the downlink socket (no joystick turn)
  o.op.run_for(30ms);        // (the streamer resumes here: that is the thawed console, after the measurement)
  const auto r = rates_between(attitudes(o.op.wire(), mark), o.pt, deflect + 600ms, freeze);
  std::cout << "manual: deflected left+up: pan " << r.pan << " rad/s, tilt " << r.tilt << " rad/s\n";
  EXPECT_NEAR(r.pan, -o.rate, 0.02 * o.rate) << "stick left = pan left";
  EXPECT_NEAR(r.tilt, o.rate, 0.02 * o.rate) << "stick forward = pitch up";
  const auto stop = stopped_from(attitudes(o.op.wire(), mark), o.pt, last_sent, thaw);
  ASSERT_TRUE(stop) << "the payload's watchdog did not stop the gimbal while no setpoints came";
  const double t = ms_between(last_sent, *stop);
  std::cout << "manual: frozen mid-deflection -> gimbal stopped " << t << " ms after the last setpoint left "
            << "(watchdog " << kSetpointTimeoutMs << " ms, bound " << kSetpointTimeoutMs + o.margin_ms << " ms)\n";
  EXPECT_GE(t, kSetpointTimeoutMs) << "it kept the last rate until the watchdog fired";
  EXPECT_LE(t, kSetpointTimeoutMs + o.margin_ms) << "the watchdog stops it within its time plus latency";
}

// --- 4. unplug while deflected: the ground station sends one zero at once ---
void unplugging_sends_one_zero_at_once(Operator& o, gcs::SdlJoystick& reader) {
  o.stick.set_axes(kHalf, kHalf);
  o.op.run_for(800ms, o.console_turn);
  const std::size_t mark = o.op.wire().size();
  ASSERT_NE(setpoints(o.op.wire(), 0).back().yaw_rate, 0.0);
  ASSERT_TRUE(o.stick.unplug()) << SDL_GetError();
  const MonoTime unplugged = o.op.now();
  o.op.run_for(1500ms, o.console_turn);
  const auto zero = one_zero_then_silence(setpoints(o.op.wire(), mark), "unplug");
  ASSERT_TRUE(zero);
  MonoTime last_nonzero{};
  for (const auto& sp : setpoints(o.op.wire(), 0)) {
    if (sp.at < zero->at) last_nonzero = sp.at;
  }
  const auto stop = stopped_from(attitudes(o.op.wire(), mark), o.pt, unplugged, o.op.now());
  ASSERT_TRUE(stop) << "the gimbal did not stop after unplug";
  const double t = ms_between(unplugged, *stop);
  std::cout << "manual: unplug (SDL_JoystickDetachVirtual) -> zero sent " << ms_between(unplugged, zero->at)
            << " ms later, gimbal stopped in " << t << " ms\n";
  // Stopped by the zero, before the watchdog could have fired on the last non-zero setpoint.
  EXPECT_LT(ms_between(last_nonzero, *stop), kSetpointTimeoutMs);
  EXPECT_FALSE(reader.poll().connected);
}

}  // namespace

TEST(EndToEnd, ManualControlVirtualJoystickMovesTheGimbalAndEveryWayOfLettingGoStopsIt) {
  System sys{manual_control_system()};

  // The ground station, its joystick reader and the virtual stick (SDL's joystick subsystem, no display).
  auto cfg = operator_config(sys);
  cfg.joystick.device = "skytrack virtual";
  cfg.joystick.yaw = {0, kDeadband, 0.0, false};
  cfg.joystick.pitch = {1, kDeadband, 0.0, true};  // stick forward (negative y) = pitch up
  OperatorStation op{cfg};
  auto reader = gcs::SdlJoystick::open(cfg.joystick.device);
  ASSERT_TRUE(reader.has_value()) << reader.error();
  skytrack::test::VirtualPad stick;
  ASSERT_TRUE(stick.plug()) << SDL_GetError();
  gcs::StickInterpreter interpreter{cfg.joystick};
  const auto console_turn = [&] { op.gs().set_manual_rates(interpreter.interpret((*reader)->poll()).rates); };

  ASSERT_TRUE(op.run_until([&] { return op.gs().view().camera_information && attitudes(op.wire()).size() > 20; }, 40s,
                           console_turn))
      << "the payload was not discovered:\n" << sys.payload().stderr_text();
  double fps = 0;
  ASSERT_TRUE(op.run_until([&] { return (fps = op.gs().view().tracker.fps) > 0; }, 10s, console_turn));

  // The bounds, from the configuration: after the payload decides to stop, the gimbal's rate is zero within
  // one frame (the loop commands once per frame), the slew from the commanded rate down (the law's rate
  // slew limit), the sim's command and measurement delays and one attitude period.
  const double rate = shaped(kHalf) * kManRate;
  const double react_ms = (1.0 / fps + rate / kMaxAccel + kSimCommandDelayS + kSimMeasurementDelayS + 1.0 / kAttitudeHz) * 1e3;
  Operator o{op, stick, console_turn, PayloadTime{attitudes(op.wire())}, rate, 3 * (react_ms + kLinkLatencyMs)};
  std::cout << "manual: camera " << fps << " fps, expected rate " << rate << " rad/s per axis, payload reaction "
            << react_ms << " ms + link " << kLinkLatencyMs << " ms, watchdog " << kSetpointTimeoutMs
            << " ms, margin " << o.margin_ms << " ms\n";  // margin generous: shared, loaded machine

  MonoTime release{};
  ASSERT_NO_FATAL_FAILURE(deflection_moves_the_gimbal_at_the_shaped_rate(o, release));
  ASSERT_NO_FATAL_FAILURE(release_sends_one_zero_and_stops_the_gimbal(o, release));
  ASSERT_NO_FATAL_FAILURE(a_frozen_ground_station_is_stopped_by_the_setpoint_watchdog(o));
  ASSERT_NO_FATAL_FAILURE(unplugging_sends_one_zero_at_once(o, **reader));

  sys.payload().signal(SIGINT);
  ASSERT_TRUE(sys.payload().wait(15s));
  const auto c = uplink_refusals(sys.payload().stderr_text());
  std::cout << "manual: payload uplink accepted " << c.accepted << " frames, refused unsigned " << c.unsigned_frames
            << ", bad signature " << c.bad_signature << ", replay " << c.replay << "; " << op.gs().setpoints_sent()
            << " setpoints sent\n";
  EXPECT_GT(c.accepted, 0);
  EXPECT_EQ(c.unsigned_frames + c.bad_signature + c.replay, 0) << "the operator's own frames were refused";
}
