// Issue 6, process faults: the ground station is killed (the payload notices, keeps tracking).
//
// The payload tracks the sim's car from its stored template; a real `skytrack-gcs run` process is the ground
// station, and at the moment it is SIGKILLed its stick is deflected (the mission streams a slow yaw rate, so
// the gimbal is under manual control). The only watchdog short enough to stop that stick is the ground
// station's (watchdogs.gcs_timeout_ms): the setpoint watchdogs (watchdogs.setpoint_timeout_ms, GMB_MAN_TOUT)
// are set long here. From the payload's side, over the downlink the dead ground station was listening on
// (the test binds its port once the process is gone): "link lost" within the timeout, the manual rates
// zeroed then (the tracker drives the gimbal again, the gimbal manager has no primary control), and the car
// tracked and centred for several seconds. Then a new ground station process with the same key finds the
// payload again (its signing timestamps continue past the dead one's: the payload refuses nothing).
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "skytrack/test/counters.hpp"
#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr auto kGcsHeartbeatPeriod = 1s;  // GroundStation's HEARTBEAT period (gcs/client ground_station.cpp)
constexpr std::uint8_t kModeManual = std::to_underlying(protocol::SkytrackMode::MANUAL);
constexpr std::uint8_t kModeAutonomous = std::to_underlying(protocol::SkytrackMode::AUTONOMOUS);

double seconds_after(MonoTime from, MonoTime t) { return std::chrono::duration<double>(t - from).count(); }

// A ground-station config for a `skytrack-gcs` process on `sys`'s links (no joystick: the mission drives).
std::filesystem::path write_gcs_config(const System& sys, const std::string& name) {
  const auto path = sys.dir() / (name + ".yaml");
  std::ofstream{path} << "links: {downlink: \"udpin:127.0.0.1:" << sys.ground_down_port()
                      << "\", uplink: \"udp:127.0.0.1:" << sys.ground_up_target() << "\"}\n"
                      << "signing: {key_file: \"" << sys.key_path().string() << "\"}\n"
                      << "session: {root: \"" << (sys.dir() / "gcs-sessions").string()
                      << "\", write_frames: false, write_overlays: false}\n"
                      << "joystick: {enabled: false}\n";
  return path;
}

std::unique_ptr<Process> start_gcs(const System& sys, const std::string& name, const std::string& mission) {
  const auto mission_path = sys.dir() / (name + "-mission.yaml");
  std::ofstream{mission_path} << mission;
  return std::make_unique<Process>(
      name,
      std::vector<std::string>{program("skytrack-gcs").string(), "-c", write_gcs_config(sys, name).string(),
                               "run", mission_path.string()},
      sys.dir());
}

// Set here, and every bound below derives from them.
constexpr int kGcsTimeoutMs = 2000;  // watchdogs.gcs_timeout_ms: two heartbeat periods
constexpr double kYawRate = 0.03;    // the deflected stick, normalised ...
constexpr double kManRate = 1.0;     // ... times GMB_MAN_RATE (rad/s at full deflection)
constexpr int kLinkLatencyMs = 20;   // the pass-through's latency
constexpr auto kSlack = 500ms;       // scheduling on a shared 2-core machine

SystemOptions killed_gcs_options() {
  SystemOptions o;
  o.seed = 611;
  o.autonomous = true;
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", std::to_string(kLinkLatencyMs)};
  // A slower car than the default (4 m/s, ~40 px/s at nadir): under the stick the gimbal does not follow it,
  // and the car must still be in the picture when the watchdog hands the gimbal back to the tracker.
  o.world_yaml = "target:\n  path: {speed_mps: 4.0}\n";
  o.extra_yaml =
      "watchdogs: {gcs_timeout_ms: " + std::to_string(kGcsTimeoutMs) + ", setpoint_timeout_ms: 60000}\n";
  o.gimbal_yaml =
      "{ backend: sim, control: { GMB_MAN_TOUT: 10, GMB_MAN_RATE: " + std::to_string(kManRate) + " } }";
  return o;
}

// What the payload reported on the downlink around the moment it noticed ('link lost').
struct AroundTheWatchdog {
  int statuses_before = 0, manual_before = 0, tracking_before = 0;  // until 'link lost'
  std::optional<MonoTime> last_manual;
  std::vector<double> pan_rate_under_stick;                         // from the kill to 'link lost'
  int statuses_after = 0, manual_after = 0, tracking_after = 0;     // once the watchdog has acted
  int control_reports_after = 0, control_kept_after = 0;            // GIMBAL_MANAGER_STATUS then
  // From 2 s after the watchdog (the gimbal re-centred) to the end.
  std::size_t settled = 0;
  int settled_tracking = 0, autonomous = 0, on_target = 0;
  std::vector<double> reported_err, truth_err;
};

void tally_settled(AroundTheWatchdog& a, const msg::SkytrackTrackerStatus& s, const std::map<std::uint64_t, Truth>& truth) {
  ++a.settled;
  if (s.mode == kModeAutonomous) ++a.autonomous;
  if (s.state != kStateTracking) return;
  ++a.settled_tracking;
  a.reported_err.push_back(std::hypot(s.x - s.frame_width / 2.0, s.y - s.frame_height / 2.0));
  if (auto it = truth.find(s.frame_id); it != truth.end() && it->second.visible) {
    a.truth_err.push_back(std::hypot(it->second.x - s.frame_width / 2.0, it->second.y - s.frame_height / 2.0));
    if (std::hypot(s.x - it->second.x, s.y - it->second.y) <= 20.0) ++a.on_target;
  }
}

AroundTheWatchdog tally(const std::vector<Received>& rx, MonoTime killed, MonoTime lost,
                        const std::map<std::uint64_t, Truth>& truth) {
  AroundTheWatchdog a;
  const MonoTime zeroed_by = lost + 300ms;  // the next frame applies it (33 ms), the next status reports it (100 ms)
  for (const auto& r : rx) {
    if (auto s = r.frame.as<msg::SkytrackTrackerStatus>()) {
      if (r.at < lost) {
        ++a.statuses_before;
        a.tracking_before += s->state == kStateTracking;
        if (s->mode == kModeManual) {
          ++a.manual_before;
          a.last_manual = r.at;
        }
      } else if (r.at > zeroed_by) {
        ++a.statuses_after;
        a.manual_after += s->mode == kModeManual;
        a.tracking_after += s->state == kStateTracking;
        if (r.at > lost + 2s) tally_settled(a, *s, truth);
      }
    } else if (auto att = r.frame.as<msg::GimbalDeviceAttitudeStatus>()) {
      if (r.at > killed + 200ms && r.at < lost) a.pan_rate_under_stick.push_back(att->angular_velocity_z);
    } else if (auto m = r.frame.as<msg::GimbalManagerStatus>(); m && r.at > zeroed_by) {
      ++a.control_reports_after;
      a.control_kept_after += m->primary_control_sysid != 0;
    }
  }
  return a;
}

void print(const AroundTheWatchdog& a, MonoTime lost) {
  std::cout << "gcs killed: under the dead ground station's stick until 'link lost': " << a.manual_before << "/"
            << a.statuses_before << " statuses MANUAL (" << a.tracking_before << " TRACKING), the last "
            << (a.last_manual ? seconds_after(*a.last_manual, lost) : NAN) << " s before it, pan rate median "
            << percentile(a.pan_rate_under_stick, 0.5) << " rad/s (stick " << kYawRate * kManRate << " rad/s)\n"
            << "gcs killed: after 'link lost': " << a.manual_after << "/" << a.statuses_after << " statuses MANUAL, "
            << a.tracking_after << " TRACKING; gimbal manager primary control still held in " << a.control_kept_after
            << "/" << a.control_reports_after << " reports\n"
            << "gcs killed: from 2 s after 'link lost' (" << a.settled << " statuses): " << a.settled_tracking
            << " TRACKING, " << a.autonomous << " AUTONOMOUS, on the car (20 px) " << a.on_target
            << "; centring error median " << percentile(a.reported_err, 0.5) << " px (tracker-reported), "
            << percentile(a.truth_err, 0.5) << " px (sim truth), p95 " << percentile(a.truth_err, 0.95) << " px\n";
}

// The first STATUSTEXT 'link lost' received, and when.
std::optional<MonoTime> link_lost_at(const std::vector<Received>& rx) {
  for (const auto& r : rx) {
    if (auto t = r.frame.as<msg::Statustext>(); t && protocol::wire::text(t->text).find("link lost") != std::string::npos)
      return r.at;
  }
  return std::nullopt;
}

// A new ground station process with the same key finds the payload (its requests answered through the
// pass-through, so its signed uplink is accepted) and sees the car tracked; the payload refused nothing.
void expect_a_new_ground_station_finds_the_payload(System& sys) {
  const std::size_t payload_log_before_new = sys.payload().stderr_text().size();
  auto again = start_gcs(sys, "gcs-2",
                         "name: after_the_crash\nsteps:\n"
                         "  - wait_for_payload: {timeout_s: 30}\n"
                         "  - wait_for_state: {state: TRACKING, timeout_s: 30}\n"
                         "  - hold: {duration_s: 5}\n"
                         "  - assert_telemetry: {max_error_px: 40, min_percent: 80}\n");
  const auto again_code = again->wait(120s);
  std::cout << "gcs killed: the new ground station's mission:\n" << again->stdout_text();
  ASSERT_TRUE(again_code) << "the new ground station hung\n" << again->stderr_text();
  EXPECT_EQ(*again_code, 0) << again->stderr_text();
  EXPECT_NE(sys.payload().stderr_text().find("event: link back", payload_log_before_new), std::string::npos)
      << sys.payload().stderr_text();

  sys.payload().signal(SIGINT);
  ASSERT_TRUE(sys.payload().wait(15s));
  const auto refused = uplink_refusals(sys.payload().stderr_text());
  std::cout << "gcs killed: the payload accepted " << refused.accepted << " uplink frames from both ground stations; "
            << "refused replay " << refused.replay << ", too old " << refused.too_old << ", bad signature "
            << refused.bad_signature << ", unsigned " << refused.unsigned_frames << "\n";
  ASSERT_GE(refused.accepted, 0) << sys.payload().stderr_text();
  EXPECT_EQ(refused.replay + refused.too_old, 0) << "the new ground station's signing timestamps were refused";
  EXPECT_EQ(refused.bad_signature + refused.unsigned_frames, 0);
}

}  // namespace

TEST(EndToEnd, GroundStationKilledThePayloadNoticesZeroesTheStickAndKeepsTracking) {
  System sys{killed_gcs_options()};
  // The first ground station finds the payload, sees the lock, holds, then deflects the stick for good.
  auto gcs = start_gcs(sys, "gcs-1",
                       "name: killed_mid_stick\nsteps:\n"
                       "  - wait_for_payload: {timeout_s: 40}\n"
                       "  - wait_for_state: {state: TRACKING, timeout_s: 40}\n"
                       "  - hold: {duration_s: 3}\n"
                       "  - point_gimbal: {yaw_rate: " +
                           std::to_string(kYawRate) + ", duration_s: 600}\n");
  ASSERT_TRUE(gcs->wait_for_output("[3/4]", 90s))
      << gcs->stdout_text() << gcs->stderr_text() << "\npayload:\n" << sys.payload().stderr_text();
  std::this_thread::sleep_for(1s);  // the stick is deflected: setpoints stream at 20 Hz
  ASSERT_TRUE(gcs->running()) << gcs->stdout_text() << gcs->stderr_text();

  // The fault.
  SystemClock clock;
  gcs->signal(SIGKILL);
  const MonoTime killed = clock.now();
  const auto code = gcs->wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 128 + SIGKILL);
  std::cout << "gcs killed: its mission had printed\n" << gcs->stdout_text();
  const std::size_t payload_log_at_kill = sys.payload().stderr_text().size();

  // The payload's telemetry still comes to the dead ground station's port: receive it here.
  std::vector<Received> rx;
  {
    MavPeer down{sys.ground_down_port(), sys.ground_up_target(), e2e_key()};  // listens only
    down.idle(std::chrono::milliseconds{kGcsTimeoutMs} + 9s);
    rx = down.received();
  }
  const auto lost = link_lost_at(rx);
  ASSERT_TRUE(lost) << "no STATUSTEXT 'link lost' on the downlink\n" << sys.payload().stderr_text();
  EXPECT_NE(sys.payload().stderr_text().find("event: link lost", payload_log_at_kill), std::string::npos);
  const double noticed_s = seconds_after(killed, *lost);
  const double heartbeat_s = std::chrono::duration<double>(kGcsHeartbeatPeriod).count();
  const double slack_s = std::chrono::duration<double>(kSlack).count();
  std::cout << "gcs killed: the payload noticed after " << noticed_s << " s (gcs_timeout_ms " << kGcsTimeoutMs
            << ", heartbeats every " << heartbeat_s << " s)\n";
  const auto a = tally(rx, killed, *lost, sys.truth());
  print(a, *lost);

  // It noticed by its watchdog: not before the timeout could have run out after the last heartbeat, and
  // within the timeout (+ the heartbeat's trip through the pass-through and scheduling) of the kill.
  EXPECT_GT(noticed_s, kGcsTimeoutMs / 1e3 - heartbeat_s - slack_s);
  EXPECT_LT(noticed_s, kGcsTimeoutMs / 1e3 + kLinkLatencyMs / 1e3 + slack_s);
  // The stick was deflected when the ground station died, and stayed so until the watchdog: nothing else
  // zeroes it within this test's setpoint timeouts.
  ASSERT_GT(a.statuses_before, 5);
  EXPECT_GE(a.manual_before, a.statuses_before * 9 / 10) << "the stick was not deflected when the ground station died";
  EXPECT_GE(a.tracking_before, a.statuses_before * 9 / 10) << "the tracker lost the car under the stick";
  const double stick_rate = percentile(a.pan_rate_under_stick, 0.5);
  EXPECT_GT(std::abs(stick_rate), 0.5 * kYawRate * kManRate);
  EXPECT_LT(std::abs(stick_rate), 1.5 * kYawRate * kManRate);
  // The watchdog zeroed the joystick rates: no manual control after it, the tracker drives the gimbal again.
  ASSERT_GT(a.statuses_after, 50);
  EXPECT_EQ(a.manual_after, 0) << "joystick rates still applied after the payload noticed the ground station gone";
  ASSERT_GT(a.control_reports_after, 10);
  EXPECT_EQ(a.control_kept_after, 0) << "the dead ground station still holds the gimbal manager's primary control";
  // And it kept tracking, centred, for the seconds after.
  ASSERT_GT(a.settled, 50U);
  EXPECT_GE(a.tracking_after, a.statuses_after * 9 / 10);
  EXPECT_GE(a.settled_tracking, static_cast<int>(a.settled) * 9 / 10);
  EXPECT_EQ(a.autonomous, static_cast<int>(a.settled));
  EXPECT_GE(a.on_target, a.settled_tracking * 9 / 10);
  EXPECT_LT(percentile(a.reported_err, 0.5), 40.0);
  EXPECT_LT(percentile(a.truth_err, 0.5), 40.0);

  expect_a_new_ground_station_finds_the_payload(sys);
}
