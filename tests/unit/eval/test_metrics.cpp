// OTB precision and success on hand-computed cases.
#include <gtest/gtest.h>

#include "skytrack/eval/metrics.hpp"

namespace ev = skytrack::eval;

namespace {
ev::FrameRecord frame(cv::Rect2d truth, std::optional<cv::Rect2d> box, bool scored = true) {
  ev::FrameRecord f;
  f.scored = scored;
  f.truth = truth;
  f.reported = box.has_value();
  if (box) f.box = *box;
  return f;
}
}  // namespace

TEST(Metrics, IouOfKnownOverlaps) {
  EXPECT_DOUBLE_EQ(ev::iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(ev::iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(ev::iou({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(ev::iou({0, 0, 10, 10}, {2, 2, 5, 5}), 25.0 / 100.0);
  EXPECT_DOUBLE_EQ(ev::iou({0, 0, 0, 10}, {0, 0, 10, 10}), 0.0);
}

TEST(Metrics, CentreErrorIsBetweenBoxCentres) {
  EXPECT_DOUBLE_EQ(ev::centre_error_px({0, 0, 10, 10}, {3, 4, 10, 10}), 5.0);
  EXPECT_DOUBLE_EQ(ev::centre_error_px({0, 0, 10, 10}, {-5, -5, 20, 20}), 0.0);
}

TEST(Metrics, ThresholdsFollowOtb) {
  const auto p = ev::precision_thresholds_px();
  ASSERT_EQ(p.size(), 51u);
  EXPECT_EQ(p.front(), 0.0);
  EXPECT_EQ(p.back(), 50.0);
  const auto s = ev::success_thresholds();
  ASSERT_EQ(s.size(), 21u);
  EXPECT_DOUBLE_EQ(s[1], 0.05);
  EXPECT_DOUBLE_EQ(s.back(), 1.0);
}

// Four scored frames, truth {0,0,10,10} (centre 5,5):
//   a: exact                      error 0,   IoU 1
//   b: shifted 20 px in x         error 20,  IoU 0 (no overlap)
//   c: shifted 3,4                error 5,   IoU (7*6)/(200-42) = 42/158
//   d: nothing reported           miss: error inf, IoU 0
// plus one unscored frame whose (wrong) box must not count.
TEST(Metrics, PrecisionAndSuccessByHand) {
  const cv::Rect2d t{0, 0, 10, 10};
  const std::vector<ev::FrameRecord> frames{frame(t, cv::Rect2d{0, 0, 10, 10}), frame(t, cv::Rect2d{20, 0, 10, 10}),
                                            frame(t, cv::Rect2d{3, 4, 10, 10}), frame(t, std::nullopt),
                                            frame(t, cv::Rect2d{100, 100, 10, 10}, false)};
  const auto s = ev::score(frames);
  EXPECT_EQ(s.scored_frames, 4u);
  EXPECT_DOUBLE_EQ(s.precision20, 3.0 / 4.0);  // 0, 20 (<= 20 counts), 5
  EXPECT_DOUBLE_EQ(s.lost_fraction, 1.0 / 4.0);
  ASSERT_EQ(s.precision_curve.size(), 51u);
  EXPECT_DOUBLE_EQ(s.precision_curve[0], 1.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.precision_curve[4], 1.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.precision_curve[5], 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.precision_curve[19], 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.precision_curve[20], 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.precision_curve[50], 3.0 / 4.0);
  // Success: IoU > t. Frame a (1.0) passes t = 0..0.95; frame c (0.2658) passes t = 0..0.25 (6 thresholds).
  ASSERT_EQ(s.success_curve.size(), 21u);
  EXPECT_DOUBLE_EQ(s.success_curve[0], 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.success_curve[5], 2.0 / 4.0);   // t = 0.25 < 0.2658
  EXPECT_DOUBLE_EQ(s.success_curve[6], 1.0 / 4.0);   // t = 0.30
  EXPECT_DOUBLE_EQ(s.success_curve[19], 1.0 / 4.0);  // t = 0.95
  EXPECT_DOUBLE_EQ(s.success_curve[20], 0.0);        // t = 1: IoU > 1 never
  // AUC = (20 passes for a + 6 for c) / 4 frames / 21 thresholds.
  EXPECT_NEAR(s.success_auc, (20.0 + 6.0) / 4.0 / 21.0, 1e-12);
}

TEST(Metrics, PerfectTrackingGivesOneAndTwentyOneTwentyFirsts) {
  const cv::Rect2d t{10, 10, 30, 20};
  const std::vector<ev::FrameRecord> frames(5, frame(t, t));
  const auto s = ev::score(frames);
  EXPECT_DOUBLE_EQ(s.precision20, 1.0);
  EXPECT_NEAR(s.success_auc, 20.0 / 21.0, 1e-12);  // threshold 1 is never exceeded, as in OTB
  EXPECT_DOUBLE_EQ(s.lost_fraction, 0.0);
}

TEST(Metrics, NoScoredFrameGivesZeros) {
  const std::vector<ev::FrameRecord> frames{frame({0, 0, 1, 1}, cv::Rect2d{0, 0, 1, 1}, false)};
  const auto s = ev::score(frames);
  EXPECT_EQ(s.scored_frames, 0u);
  EXPECT_EQ(s.precision20, 0.0);
  EXPECT_EQ(s.success_auc, 0.0);
}

TEST(Metrics, TimingMedianAndMean) {
  const std::vector<double> odd{5.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(ev::timing(odd).median_ms, 3.0);
  EXPECT_DOUBLE_EQ(ev::timing(odd).mean_ms, 3.0);
  const std::vector<double> even{4.0, 1.0, 2.0, 10.0};
  EXPECT_DOUBLE_EQ(ev::timing(even).median_ms, 3.0);
  EXPECT_DOUBLE_EQ(ev::timing(even).mean_ms, 4.25);
  EXPECT_EQ(ev::timing({}).median_ms, 0.0);
}

// Box, box, nothing (hidden, unscored), nothing, off-target box, on-target box: one re-acquisition; then
// nothing and on target again: two. The frames before the first box (the start) do not count.
TEST(Metrics, ReacquisitionsCountReturnsToTheTargetAfterFramesWithoutABox) {
  const cv::Rect2d truth{100, 100, 20, 20};
  auto frame = [&](bool scored, bool reported, double dx) {
    ev::FrameRecord f;
    f.scored = scored;
    f.reported = reported;
    f.truth = truth;
    f.box = cv::Rect2d{truth.x + dx, truth.y, truth.width, truth.height};
    return f;
  };
  const std::vector<ev::FrameRecord> frames{frame(false, false, 0), frame(true, true, 0),  frame(true, true, 0),
                                            frame(false, false, 0), frame(true, false, 0), frame(true, true, 50),
                                            frame(true, true, 5),   frame(true, true, 0),  frame(true, false, 0),
                                            frame(true, true, 0)};
  EXPECT_EQ(ev::score(frames).reacquisitions, 2u);
  const std::vector<ev::FrameRecord> steady{frame(true, true, 0), frame(true, true, 0)};
  EXPECT_EQ(ev::score(steady).reacquisitions, 0u);
}
