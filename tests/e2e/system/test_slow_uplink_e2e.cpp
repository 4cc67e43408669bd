// Issue 12, the budget-aware uplink: the pass-through at 2400 bit/s, the slowest the issue names. The real
// payload (sim world, answering at 2400 bit/s too), skytrack-link as the serial pass-through (bytes, 60 ms),
// and the operator's ground station (the real gcs library, operator_station.hpp) with the budget told the
// rate. While a template upload wants the whole link, the operator moves the stick and stops the tracker:
// each class must get through in its share, the heartbeats must keep the payload's watchdog fed, and the
// link must never hold more than a fraction of a second of the line.
#include <gtest/gtest.h>

#include <csignal>
#include <random>

#include "operator_station.hpp"
#include "skytrack/test/counters.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;

namespace {

constexpr double kBps = 2400;
constexpr int kLinkLatencyMs = 60;

// A 32x32 grey patch with texture (the payload checks its variance); 12 chunks of 88 bytes at 2400 bit/s.
transfer::TemplateImage noise_patch(std::uint32_t seed) {
  transfer::TemplateImage t{32, 32, protocol::SkytrackPixelFormat::GREY8, std::vector<std::uint8_t>(32 * 32)};
  std::mt19937 rng{seed};
  for (auto& b : t.bytes) b = static_cast<std::uint8_t>(rng() & 0xFF);
  return t;
}

// When the gimbal's reported pan rate first reached half of `rate` after `from` (payload time).
std::optional<MonoTime> moving_from(const std::vector<AttitudeSample>& s, const PayloadTime& pt, MonoTime from,
                                    double rate) {
  for (const auto& a : s) {
    const MonoTime t = pt.at(a.boot_ms);
    if (t >= from && std::abs(a.pan_rate) >= 0.5 * rate) return t;
  }
  return std::nullopt;
}

}  // namespace

TEST(EndToEnd, At2400BitsPerSecondTheStickAndAStopGetThroughAnUploadAndNothingQueuesForTheLine) {
  SystemOptions o;
  o.seed = 1203;
  o.uplink_flags = {"--rate-bps", "2400", "--latency-ms", std::to_string(kLinkLatencyMs)};
  o.payload_uplink_bps = kBps;
  o.gimbal_yaml = "{ backend: sim, control: { GMB_MAN_RATE: 0.5 } }";
  // The joystick's share carries a setpoint every 500 ms: the keepalive (600 ms) stays under this watchdog.
  o.extra_yaml = "watchdogs: { setpoint_timeout_ms: 1000 }\n"
                 "telemetry: { attitude_hz: 50, frames_hz: 0 }\n";
  System sys{o};
  auto cfg = operator_config(sys);
  cfg.links.uplink_bits_per_second = kBps;
  cfg.joystick.keepalive_ms = 600;
  OperatorStation op{cfg};
  auto& gs = op.gs();
  ASSERT_TRUE(op.run_until([&] { return gs.view().camera_information && attitudes(op.wire()).size() > 20; }, 40s))
      << "the payload was not discovered over 2400 bit/s:\n" << sys.payload().stderr_text();
  const PayloadTime pt{attitudes(op.wire())};

  // The upload wants the whole line (it is pulled whenever its queue empties).
  const auto upload_start = op.now();
  ASSERT_TRUE(gs.upload_template(noise_patch(o.seed), 0));
  op.run_for(1s);
  const auto stop = gs.stop_tracking(10.0);
  op.run_for(1s);
  std::size_t mark = op.wire().size();
  const auto deflect = op.now();
  gs.set_manual_rates({0.0, 0.5});  // half right
  op.run_for(1500ms);
  gs.set_manual_rates({});
  const bool upload_running = gs.view().upload.active;
  ASSERT_TRUE(op.run_until([&] { return gs.view().upload.state == "complete"; }, 40s)) << gs.view().upload.state;
  const double upload_s = seconds_between(upload_start, op.now());

  const auto outcome = gs.command_outcome(stop);
  ASSERT_TRUE(outcome && outcome->acked) << "the stop command got no answer";
  const auto moving = moving_from(attitudes(op.wire(), mark), pt, deflect, 0.5 * 0.5);  // GMB_MAN_RATE 0.5 rad/s
  if (!moving) {
    std::size_t setpoints = 0;
    double fastest = 0;
    for (std::size_t i = mark; i < op.wire().size(); ++i) {
      setpoints += op.wire()[i].outgoing && op.wire()[i].frame.as<protocol::msg::GimbalManagerSetManualControl>();
    }
    for (const auto& a : attitudes(op.wire(), mark)) fastest = std::max(fastest, std::abs(a.pan_rate));
    FAIL() << "the stick did not move the gimbal during the upload: " << setpoints << " setpoints left, fastest pan "
           << fastest << " rad/s\n" << sys.payload().stderr_text();
  }
  const double stick_ms = ms_between(deflect, *moving);
  const auto classes = gs.view().link.uplink_class_bps;

  sys.link("link-up").signal(SIGUSR1);
  ASSERT_TRUE(sys.link("link-up").wait_for_output("line_wait_max_ms=", 5s));
  const auto link_out = sys.link("link-up").stdout_text() + sys.link("link-up").stderr_text();
  const auto line_wait_ms = link_counter(link_out, "a_to_b", "line_wait_max_ms");
  sys.payload().signal(SIGINT);
  ASSERT_TRUE(sys.payload().wait(15s));
  const auto log = sys.payload().stderr_text();

  std::cout << "2400 bit/s: 32x32 upload " << upload_s << " s, stop answered after " << outcome->attempts
            << " attempt(s), stick to gimbal " << stick_ms << " ms during the upload, longest wait for the line in the link "
            << line_wait_ms << " ms; classes (bit/s over 5 s): "
            << gcs::share_line(kBps, classes) << "\n";
  EXPECT_TRUE(upload_running) << "the stick was not moved during the upload: nothing tested";
  // The chunk on the line and the next one, which outranks the joystick (0.5 s each at most), the
  // setpoint's own 0.2 s, 60 ms, a camera frame and the sim: the whole upload (8 s) without the shares.
  EXPECT_LT(stick_ms, 1600.0) << "the joystick waited behind the upload";
  EXPECT_EQ(outcome->attempts, 1) << "the stop waited (or was lost) behind the upload";
  // The ground station feeds the line as it empties (a shallow bucket at the line's rate): what waits in the
  // link for the line is at most the bucket's tenth of max_queue_s; a sender that feeds the line faster
  // than it drains (8 bits a byte on a UART's 10, a deep bucket) makes that grow by the second.
  EXPECT_LT(line_wait_ms, 250U) << "the link queued a quarter of a second or more before the line";
  EXPECT_EQ(log.find("link lost"), std::string::npos) << "the heartbeats starved behind the upload:\n" << log;
  EXPECT_LT(upload_s, 30.0);
}
