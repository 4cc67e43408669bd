// Issue 12, a selection that cannot miss. The real payload (sim world), skytrack-link as the serial
// pass-through (byte faults), and the operator's ground station (the real gcs library,
// operator_station.hpp); the payload keeps the frames it sent down for keep_s = 6 s. First the operator
// draws the box 10 s after the sampled frame arrived: the payload has forgotten that frame and answers
// UNKNOWN_FRAME, and the ground station falls back by itself to the paper's way, uploading the patch from
// its own JPEG with where it was cut. Then, tracking stopped, a box drawn 4 s late: the payload still has
// that frame and cuts the patch from its own copy. Each must lock on the car the operator boxed (the
// simulator's truth), not merely on something.
#include <gtest/gtest.h>

#include "operator_station.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {


struct LateSelection {
  gcs::SelectionOutcome outcome;
  double on_target = 0;  // TRACKING statuses within 20 px of the truth, over the 3 s after the outcome
  std::size_t statuses = 0;
};

LateSelection select_late(System& sys, OperatorStation& op, std::chrono::seconds delay) {
  auto& gs = op.gs();
  LateSelection out;
  const auto truth_has = [&](std::uint32_t id) { return sys.truth().contains(id); };
  const auto since = op.now();
  EXPECT_TRUE(op.run_until([&] { return gs.latest_frame() && gs.latest_frame()->received >= since &&
                                        gs.view().tracker.frame_w > 0 &&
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
            << box.y << " " << box.w << "x" << box.h << " on it " << delay.count() << " s later\n";
  op.run_for(delay);
  const auto request = gs.select(frame.header.frame_id, box, frame.header.width, frame.header.height);
  EXPECT_TRUE(op.run_until([&] { return gs.selection_outcome(request).has_value(); }, 40s))
      << sys.payload().stderr_text();
  if (!gs.selection_outcome(request)) return out;
  out.outcome = *gs.selection_outcome(request);
  const auto from = op.wire().size();
  op.run_for(3s);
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

}  // namespace

TEST(EndToEnd, ASelectionTenSecondsLateFallsBackToTheGroundsPatchAndOneFourSecondsLateIsCutOnBoard) {
  SystemOptions o;
  o.seed = 1201;
  // The serial pass-through loses and changes bytes inside frames (a few % of them arrive mangled).
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "60", "--loss-pct", "0.03", "--corrupt-pct", "0.02"};
  o.extra_yaml = "frame_buffer: { keep_s: 6 }\n";
  // A small loop under the still camera: the car is in view seconds later, but far from where it was boxed.
  o.world_yaml = "target:\n  path: {kind: ellipse, centre_x_m: 0, centre_y_m: 0, radius_x_m: 16, radius_y_m: 10, speed_mps: 4}\n";
  System sys{o};
  OperatorStation op{operator_config(sys)};

  const auto gone = select_late(sys, op, 10s);
  EXPECT_EQ(gone.outcome.result, static_cast<std::uint8_t>(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME))
      << gone.outcome.describe();
  EXPECT_TRUE(gone.outcome.fell_back) << gone.outcome.describe();
  EXPECT_TRUE(gone.outcome.accepted()) << gone.outcome.describe();
  EXPECT_GT(gone.on_target, 0.8);

  const auto stop = op.gs().stop_tracking(10.0);
  ASSERT_TRUE(op.run_until([&] { return op.gs().command_outcome(stop).has_value(); }, 15s));
  const auto kept = select_late(sys, op, 4s);
  EXPECT_TRUE(kept.outcome.accepted()) << kept.outcome.describe();
  EXPECT_FALSE(kept.outcome.fell_back) << "the ring keeps sampled frames 6 s: no fallback needed";
  EXPECT_GT(kept.on_target, 0.8);
}
