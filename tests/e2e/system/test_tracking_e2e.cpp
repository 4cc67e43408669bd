// Issue 6's end-to-end tracking scenarios, each on its own processes and free ports.
#include <gtest/gtest.h>

#include <csignal>
#include <opencv2/imgcodecs.hpp>

#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

struct Centring {
  double median = NAN, p95 = NAN;
  double tracked_fraction = 0;   // statuses in TRACKING
  double on_target_fraction = 0; // TRACKING statuses within 20 px of the truth
  std::size_t n = 0;
};

// Compares the payload's tracker statuses with the simulator's truth for the same frames.
Centring measure(const std::vector<msg::SkytrackTrackerStatus>& s, const std::map<std::uint64_t, Truth>& truth) {
  Centring c;
  std::vector<double> centre_err;
  int tracking = 0, on_target = 0, matched = 0;
  for (const auto& st : s) {
    auto it = truth.find(st.frame_id);
    if (it == truth.end()) continue;
    ++matched;
    const Truth& t = it->second;
    if (t.visible) centre_err.push_back(std::hypot(t.x - st.frame_width / 2.0, t.y - st.frame_height / 2.0));
    if (st.state == kStateTracking) {
      ++tracking;
      if (std::hypot(st.x - t.x, st.y - t.y) <= 20.0) ++on_target;
    }
  }
  c.n = static_cast<std::size_t>(matched);
  c.median = percentile(centre_err, 0.5);
  c.p95 = percentile(centre_err, 0.95);
  c.tracked_fraction = matched > 0 ? static_cast<double>(tracking) / matched : 0;
  c.on_target_fraction = tracking > 0 ? static_cast<double>(on_target) / tracking : 0;
  return c;
}

std::ostream& operator<<(std::ostream& o, const Centring& c) {
  return o << "statuses " << c.n << ", tracking " << c.tracked_fraction * 100 << " %, on target "
           << c.on_target_fraction * 100 << " %, centring error median " << c.median << " px, p95 " << c.p95
           << " px";
}

// The longest silence on the downlink between two tracker statuses received since `from`.
struct StatusGap {
  std::chrono::steady_clock::duration silence{};
  std::uint64_t last_before = 0;  // frame id of the status before the silence
  std::uint64_t first_after = 0;  // and of the one after it
};
std::optional<StatusGap> longest_status_gap(const MavPeer& peer, std::size_t from) {
  std::optional<StatusGap> gap;
  std::optional<Received> previous;
  const auto& r = peer.received();
  for (std::size_t i = from; i < r.size(); ++i) {
    const auto s = r[i].frame.as<msg::SkytrackTrackerStatus>();
    if (!s || !r[i].on_downlink) continue;
    if (previous && (!gap || r[i].at - previous->at > gap->silence)) {
      gap = StatusGap{r[i].at - previous->at, previous->frame.as<msg::SkytrackTrackerStatus>()->frame_id, s->frame_id};
    }
    previous = r[i];
  }
  return gap;
}

std::optional<msg::SkytrackTrackerStatus> latest_status(const MavPeer& peer, std::size_t from) {
  const auto& r = peer.received();
  for (std::size_t i = r.size(); i > from; --i) {
    if (const auto s = r[i - 1].frame.as<msg::SkytrackTrackerStatus>(); s && r[i - 1].on_downlink) return s;
  }
  return std::nullopt;
}

// Waits for one sampled frame to arrive whole on the downlink; returns its header.
std::optional<transfer::FrameHeader> receive_frame(MavPeer& peer, std::chrono::seconds timeout) {
  transfer::FrameReassembler r;
  std::optional<transfer::FrameHeader> got;
  (void)peer.wait_for(
      [&](const Received& x) {
        if (auto c = x.frame.as<msg::SkytrackFrameChunk>()) {
          if (auto done = r.on_chunk(*c, x.at)) {
            const cv::Mat img = cv::imdecode(done->jpeg, cv::IMREAD_UNCHANGED);
            if (!img.empty() && img.cols == done->header.width) got = done->header;
          }
        }
        return got.has_value();
      },
      timeout, peer.mark());
  return got;
}

}  // namespace

TEST(EndToEnd, AutonomousStoredTemplateTracksWithNoGroundStation) {
  SystemOptions o;
  o.autonomous = true;
  o.uplink_through_link = false;
  o.seed = 601;
  System sys{o};
  auto& peer = sys.peer();  // listens only: nothing is ever sent to the payload
  const auto t0 = std::chrono::steady_clock::now();
  const auto lock = peer.wait_message<msg::SkytrackTrackerStatus>(40s, [](const auto& s) { return s.state == kStateTracking; });
  ASSERT_TRUE(lock) << sys.payload().stderr_text();
  const double time_to_lock = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto from = peer.mark();
  peer.idle(15s);
  const auto c = measure(statuses(peer, from), sys.truth());
  std::cout << "autonomous: time to first lock " << time_to_lock << " s (process start to TRACKING); " << c << "\n";
  EXPECT_GT(c.n, 50U);
  EXPECT_GT(c.tracked_fraction, 0.8);
  EXPECT_GT(c.on_target_fraction, 0.9);
  EXPECT_LT(c.median, 40.0);
}

TEST(EndToEnd, OperatorSelectionOverTheSlowLinkLocksOnTheTargetNotTheDecoy) {
  SystemOptions o;
  o.seed = 602;
  // Bytes lost, changed and added on the serial pass-through: about 5 % of 48-byte frames are cut or mangled.
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "80",   "--jitter-ms",  "20",
                    "--loss-pct", "0.06",  "--corrupt-pct", "0.02", "--insert-pct", "0.02"};
  // A look-alike (same car, slightly other tint) driving the same loop 3 s behind the target.
  o.world_yaml = "decoys:\n  - {follow_path: true, lag_s: 3, tint_bgr: [0.92, 0.95, 1.08]}\n";
  System sys{o};
  ASSERT_TRUE(sys.wait_for_payload());
  auto& peer = sys.peer();
  const auto frame = receive_frame(peer, 20s);
  ASSERT_TRUE(frame) << "no sampled frame arrived";
  const auto truth = sys.truth();
  ASSERT_TRUE(truth.contains(frame->frame_id));
  const Truth t = truth.at(frame->frame_id);
  ASSERT_TRUE(t.visible);
  // The operator draws the box on the frame as received (sampled down); the selection carries it in the
  // camera's pixels, as a ground station scales it.
  const auto sel = selection(77, frame->frame_id, t.box_x, t.box_y, t.box_w, t.box_h);
  std::optional<msg::SkytrackSelectionResult> result;
  for (int attempt = 0; attempt < 5 && !result; ++attempt) {  // the link loses frames: retry like a GCS
    peer.send(sel);
    result = peer.wait_message<msg::SkytrackSelectionResult>(3s, [](const auto& r) { return r.request_id == 77; });
  }
  ASSERT_TRUE(result) << sys.payload().stderr_text();
  EXPECT_EQ(result->result, std::to_underlying(protocol::SkytrackSelectionStatus::ACCEPTED)) << "selection refused";
  ASSERT_TRUE(peer.wait_message<msg::SkytrackTrackerStatus>(15s, [](const auto& s) { return s.state == kStateTracking; }));
  const auto from = peer.mark();
  peer.idle(12s);
  const auto c = measure(statuses(peer, from), sys.truth());
  std::cout << "selection over 57600 bit/s with a decoy: " << c << "\n";
  EXPECT_GT(c.tracked_fraction, 0.8);
  EXPECT_GT(c.on_target_fraction, 0.9);  // on the selected car, not the look-alike behind it
}

TEST(EndToEnd, LinkOutageTheTrackerKeepsTheTargetCentredAndTelemetryReturns) {
  SystemOptions o;
  o.seed = 603;
  o.autonomous = true;
  o.uplink_flags = {"--rate-bps", "57600", "--outage", "12:32"};
  o.downlink_through_link = true;
  o.downlink_flags = {"--outage", "12:32"};
  System sys{o};
  ASSERT_TRUE(sys.wait_for_autonomous_tracking());
  auto& peer = sys.peer();
  // The ground station keeps sending its 1 Hz heartbeat; during the outage none arrives, so the payload
  // counts the ground station gone (joystick rates zeroed) and goes on tracking by itself.
  // The link's clock starts before the payload does, so how long the loop must run to outlast the outage
  // depends on start-up: it runs until telemetry comes back after a silence, and a few heartbeats more,
  // so the payload hears the ground station again.
  const auto from = peer.mark();
  const auto start = std::chrono::steady_clock::now();
  std::optional<msg::SkytrackTrackerStatus> back;  // the latest status once the silence has ended
  for (int after = 0; std::chrono::steady_clock::now() - start < 60s && after < 3;) {
    peer.send(gcs_heartbeat());
    peer.idle(1s);
    if (const auto gap = longest_status_gap(peer, from); gap && gap->silence > 15s) {
      back = latest_status(peer, from);
      ++after;
    }
  }
  ASSERT_TRUE(back) << "no telemetry after the link came back";
  EXPECT_EQ(back->state, kStateTracking);

  // The outage as the ground saw it: the longest silence between two tracker statuses. The frames the
  // payload captured in between are the ones nobody on the ground saw.
  const auto gap = longest_status_gap(peer, from);
  ASSERT_TRUE(gap) << "no tracker statuses around the outage";
  EXPECT_GT(gap->silence, 15s) << "the 20 s outage did not show on the downlink";
  std::vector<double> err;
  std::size_t captured = 0;
  for (const auto& [id, t] : sys.truth()) {
    if (id <= gap->last_before || id >= gap->first_after) continue;
    ++captured;
    if (t.visible) err.push_back(std::hypot(t.x - 320.0, t.y - 240.0));
  }
  std::cout << "outage: " << captured << " frames captured unseen (frames " << gap->last_before << " to "
            << gap->first_after << "), the target in view in " << err.size() << "; centring error median "
            << percentile(err, 0.5) << " px, p95 " << percentile(err, 0.95) << " px\n";
  ASSERT_GT(captured, 100U) << "the payload did not go on capturing during the outage";
  EXPECT_GE(err.size(), captured * 95 / 100) << "the target left the view during the outage";
  EXPECT_LT(percentile(err, 0.5), 40.0);

  // The payload said it lost the ground station (its own event, not "target lost"), and then that it
  // came back.
  sys.payload().signal(SIGINT);
  (void)sys.payload().wait(10s);
  const auto log = sys.payload().stderr_text();
  const auto lost = log.find("event: link lost");
  ASSERT_NE(lost, std::string::npos) << log;
  EXPECT_NE(log.find("event: link back", lost), std::string::npos) << log;
}

// Half the sensor's frames are dropped (seeded): which frames a real-time payload sees depends on the
// machine's load (the pacer skips what a slow reader missed), and this is where that once decided the
// outcome. With the tracker's decisions counted in frames and its estimate running on at the last
// velocity when LOST, a false match during the occlusion sent the estimate — and the gimbal following
// it — away from the target, out of view for good ("never re-detected", 1 fresh-clone run in 4). With
// drop_probability 0.5 the old tracker failed this test every time; misses counted in frame periods and
// the estimate held when LOST (Params::stop_when_lost) make it pass whatever frames arrive.
TEST(EndToEnd, OcclusionAndVibrationTheTrackerCoastsLosesAndReDetects) {
  SystemOptions o;
  o.seed = 604;
  o.autonomous = true;
  o.uplink_through_link = false;
  o.world_yaml =
      "effects:\n"
      "  drop_probability: 0.5\n"
      "  occluders:\n    - {window: {start_s: 14, duration_s: 2}, radius_m: 6}\n"
      "  vibration:\n    bursts: [{start_s: 16, duration_s: 1.0}]\n";
  System sys{o};
  auto& peer = sys.peer();
  ASSERT_TRUE(peer.wait_message<msg::SkytrackTrackerStatus>(40s, [](const auto& s) { return s.state == kStateTracking; }));
  const auto from = peer.mark();
  peer.idle(28s);
  const auto all = statuses(peer, from);
  const auto truth = sys.truth();
  bool missed = false;
  double hidden_end = -1, reacquired = -1;
  std::ostringstream trace;  // what the payload said, around the occlusion, for a failure's message
  for (const auto& s : all) {
    auto it = truth.find(s.frame_id);
    if (it == truth.end()) continue;
    if (it->second.time_s > 0.0 && it->second.time_s < 22.0)
      trace << "t=" << it->second.time_s << " state=" << int{s.state} << " at " << s.x << "," << s.y << " truth "
            << it->second.x << "," << it->second.y << (it->second.visible ? "" : " out-of-view")
            << (it->second.occluded ? " occluded" : "") << " v=" << s.velocity_x << "," << s.velocity_y
            << " fps=" << s.fps << "\n";
    if (it->second.occluded) {
      hidden_end = it->second.time_s;
      if (s.state == kStateCoasting || s.state == kStateLost) missed = true;
    } else if (hidden_end > 0 && reacquired < 0 && s.state == kStateTracking &&
               std::hypot(s.x - it->second.x, s.y - it->second.y) < 20) {
      reacquired = it->second.time_s;
    }
  }
  std::cout << "occlusion: hidden until t=" << hidden_end << " s, re-acquired at t=" << reacquired
            << " s: re-acquire time " << reacquired - hidden_end << " s (simulated)\n";
  ASSERT_GT(hidden_end, 0) << "the occluder never covered the target";
  EXPECT_TRUE(missed) << "the tracker never coasted or lost the hidden target:\n" << trace.str();
  ASSERT_GT(reacquired, 0) << "never re-detected:\n" << trace.str();
  EXPECT_LT(reacquired - hidden_end, 5.0);
}
