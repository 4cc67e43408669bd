// Issue 12, a selection that cannot miss: the operator draws the box 10 s after the sampled frame arrived.
// The real payload (sim world), skytrack-link as the serial pass-through (byte faults), and the operator's
// ground station (the real gcs library, operator_station.hpp). Once with the default ring, which keeps the
// frames it sent down for keep_s (30 s): the payload cuts the patch from its own copy. Once with a ring that
// has forgotten the frame (keep_s 3): the payload answers UNKNOWN_FRAME and the ground station falls back by
// itself to the paper's way, uploading the patch from its own JPEG with where it was cut. Both must lock on
// the car the operator boxed (the simulator's truth), not merely on something.
#include <gtest/gtest.h>

#include "operator_station.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr auto kOperatorDelay = 10s;

struct LateSelection {
  gcs::SelectionOutcome outcome;
  double on_target = 0;  // TRACKING statuses within 20 px of the truth, over the 4 s after the outcome
  std::size_t statuses = 0;
};

LateSelection select_late(System& sys, OperatorStation& op) {
  auto& gs = op.gs();
  LateSelection out;
  const auto truth_has = [&](std::uint32_t id) { return sys.truth().contains(id); };
  EXPECT_TRUE(op.run_until([&] { return gs.latest_frame() && gs.view().tracker.frame_w > 0 &&
                                        truth_has(gs.latest_frame()->header.frame_id); }, 40s))
      << "no frame from the payload\n" << sys.payload().stderr_text();
  if (!gs.latest_frame()) return out;
  const gcs::ReceivedFrame frame = *gs.latest_frame();
  const Truth t = sys.truth().at(frame.header.frame_id);
  EXPECT_TRUE(t.visible);
  const double k = static_cast<double>(frame.header.width) / gs.view().tracker.frame_w;  // shown / camera
  const gcs::PixelRect box{static_cast<int>(std::lround(t.box_x * k)), static_cast<int>(std::lround(t.box_y * k)),
                           static_cast<int>(std::lround(t.box_w * k)), static_cast<int>(std::lround(t.box_h * k))};
  std::cout << "frame " << frame.header.frame_id << " received; the operator boxes the car at " << box.x << ","
            << box.y << " " << box.w << "x" << box.h << " on it " << kOperatorDelay.count() << " s later\n";
  op.run_for(kOperatorDelay);
  const auto request = gs.select(frame.header.frame_id, box, frame.header.width, frame.header.height);
  EXPECT_TRUE(op.run_until([&] { return gs.selection_outcome(request).has_value(); }, 40s))
      << sys.payload().stderr_text();
  if (!gs.selection_outcome(request)) return out;
  out.outcome = *gs.selection_outcome(request);
  const auto from = op.wire().size();
  op.run_for(4s);
  const auto truth = sys.truth();
  int good = 0;
  for (std::size_t i = from; i < op.wire().size(); ++i) {
    const auto& w = op.wire()[i];
    const auto s = w.outgoing ? std::nullopt : w.frame.as<msg::SkytrackTrackerStatus>();
    if (!s || !truth.contains(s->frame_id)) continue;
    ++out.statuses;
    const Truth& at = truth.at(s->frame_id);
    if (s->state == kStateTracking && std::hypot(s->x - at.x, s->y - at.y) <= 20.0) ++good;
    if (out.statuses % 10 == 1) {
      std::cout << "  frame " << s->frame_id << " state " << int{s->state} << " at " << s->x << "," << s->y
                << ", truth " << at.x << "," << at.y << (at.visible ? "" : " (not visible)") << "\n";
    }
  }
  out.on_target = out.statuses > 0 ? static_cast<double>(good) / static_cast<double>(out.statuses) : 0.0;
  std::cout << "outcome: " << out.outcome.describe() << "; on target in " << out.on_target * 100 << " % of "
            << out.statuses << " statuses\n";
  return out;
}

SystemOptions late_selection_system(std::uint32_t seed, const std::string& extra_yaml) {
  SystemOptions o;
  o.seed = seed;
  // The serial pass-through loses, changes and adds bytes inside frames (a few % of them arrive mangled).
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "60", "--loss-pct", "0.03", "--corrupt-pct", "0.02"};
  o.extra_yaml = extra_yaml;
  // A small loop under the still camera: the car is in view 10 s later, but far from where it was boxed.
  o.world_yaml = "target:\n  path: {kind: ellipse, centre_x_m: 0, centre_y_m: 0, radius_x_m: 16, radius_y_m: 10, speed_mps: 4}\n";
  return o;
}

}  // namespace

TEST(EndToEnd, ASelectionTenSecondsLateIsCutFromThePayloadsOwnCopy) {
  System sys{late_selection_system(1201, "")};
  OperatorStation op{operator_config(sys)};
  const auto r = select_late(sys, op);
  EXPECT_TRUE(r.outcome.accepted()) << r.outcome.describe();
  EXPECT_FALSE(r.outcome.fell_back) << "the ring keeps sampled frames 30 s: no fallback needed";
  EXPECT_GT(r.on_target, 0.8);
}

TEST(EndToEnd, ASelectionWhoseFrameIsGoneFallsBackToTheGroundsPatchAndLocks) {
  System sys{late_selection_system(1202, "frame_buffer: { keep_s: 3 }\n")};
  OperatorStation op{operator_config(sys)};
  const auto r = select_late(sys, op);
  EXPECT_EQ(r.outcome.result, static_cast<std::uint8_t>(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME))
      << r.outcome.describe();
  EXPECT_TRUE(r.outcome.fell_back) << r.outcome.describe();
  EXPECT_TRUE(r.outcome.accepted()) << r.outcome.describe();
  EXPECT_GT(r.on_target, 0.8);
}
