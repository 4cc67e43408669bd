// Re-acquisition on real footage: a wakeboarder (UAV123 wakeboard4, 10 fps) tracked through the whole
// sequence, then the sequence again from its first frame, as a looping `images:` camera plays it. At the
// wrap the target jumps 450 px and looks again as it was selected, while the filter has spent 23 s
// learning it in spray and turns. The tracker must go LOST, then find it again; with the learnt filter
// alone (Params::redetect_initial_model off) it stayed lost for the whole second pass.
#include <gtest/gtest.h>

#include <skytrack/tracking/tracker.hpp>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "skytrack/test/paths.hpp"

namespace {

using skytrack::tracking::Params;
using skytrack::tracking::Tracker;
using skytrack::tracking::TrackState;

constexpr double kFps = 10.0;
constexpr int kSecondPass = 60;  // frames of the second pass scored

std::vector<cv::Rect2d> read_truth(const std::filesystem::path& file) {
  std::vector<cv::Rect2d> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::stringstream s(line);
    double x = NAN, y = NAN, w = NAN, h = NAN;
    char c = 0;
    s >> x >> c >> y >> c >> w >> c >> h;
    out.emplace_back(x, y, w, h);
  }
  return out;
}

cv::Mat frame(const std::filesystem::path& dir, int one_based) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d.jpg", one_based);
  return cv::imread((dir / "img" / name).string(), cv::IMREAD_COLOR);
}

double centre_error(const cv::Point2d& p, const cv::Rect2d& truth) {
  return std::hypot(p.x - (truth.x + 0.5 * truth.width), p.y - (truth.y + 0.5 * truth.height));
}

TEST(Reacquisition, ATargetThatReappearsAsItWasSelectedIsFoundAgainAfterTheModelDrifted) {
  SKYTRACK_REQUIRE_DATA(dir, "sequences/UAV123_10fps_wakeboard4");
  const std::vector<cv::Rect2d> truth = read_truth(dir / "groundtruth_rect.txt");
  const int n = static_cast<int>(truth.size());
  ASSERT_GT(n, kSecondPass) << "groundtruth_rect.txt of " << dir;

  Tracker tracker(Params::defaults());
  const cv::Mat first = frame(dir, 1);
  ASSERT_FALSE(first.empty()) << dir / "img/000001.jpg";
  ASSERT_TRUE(tracker.init(first, cv::Rect(truth[0]), 0.0).has_value());
  int k = 0;
  for (int i = 2; i <= n; ++i) ASSERT_TRUE(tracker.update(frame(dir, i), ++k / kFps).has_value()) << "frame " << i;

  bool lost = false;
  int reacquired_at = -1;  // first frame of the second pass tracked within 20 px after being LOST
  int within = 0;
  for (int i = 1; i <= kSecondPass; ++i) {
    const auto r = tracker.update(frame(dir, i), ++k / kFps);
    ASSERT_TRUE(r.has_value()) << "second pass, frame " << i;
    const double error = centre_error(r->position, truth[static_cast<std::size_t>(i - 1)]);
    lost = lost || r->state == TrackState::Lost;
    if (lost && reacquired_at < 0 && r->state == TrackState::Tracking && error <= 20.0) reacquired_at = i;
    if (r->found && error <= 20.0) ++within;
  }
  EXPECT_TRUE(lost) << "the wrap moved the target 450 px: the filter cannot have followed it";
  ASSERT_GT(reacquired_at, 0) << "never re-acquired in the " << kSecondPass << " frames of the second pass";
  EXPECT_LE(reacquired_at, 10) << "re-acquired only at frame " << reacquired_at << " of the second pass";
  // Measured: 59 of 60 (lost for one frame at the wrap); without the initial model, 0.
  EXPECT_GE(within, kSecondPass * 8 / 10) << within << " of " << kSecondPass << " frames within 20 px";
}

// The other side of re-detection: the same wakeboarder, but the footage cuts from frame 40 to frame 150,
// where it is elsewhere and further off. Once LOST, the tracker may stay lost or find the wakeboarder;
// it must not re-acquire on the water. (With the frame-to-frame confidence rule for the initial filter's
// candidates, it re-acquired on a wave 330 px off one frame after going LOST.)
TEST(Reacquisition, AfterACutTheLostTrackerLocksOntoNothingButTheTarget) {
  SKYTRACK_REQUIRE_DATA(dir, "sequences/UAV123_10fps_wakeboard4");
  const std::vector<cv::Rect2d> truth = read_truth(dir / "groundtruth_rect.txt");
  ASSERT_GE(truth.size(), 233u) << "groundtruth_rect.txt of " << dir;
  std::vector<int> frames;
  for (int i = 1; i <= 40; ++i) frames.push_back(i);
  for (int i = 150; i <= 233; ++i) frames.push_back(i);

  Tracker tracker(Params::defaults());
  ASSERT_TRUE(tracker.init(frame(dir, 1), cv::Rect(truth[0]), 0.0).has_value());
  bool lost = false;
  int wrong = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const int i = frames[k];
    const auto r = tracker.update(frame(dir, i), static_cast<double>(k) / kFps);
    ASSERT_TRUE(r.has_value()) << "frame " << i;
    lost = lost || r->state == TrackState::Lost;
    const double error = centre_error(r->position, truth[static_cast<std::size_t>(i - 1)]);
    if (lost && r->state == TrackState::Tracking && error > 40.0) {
      ++wrong;
      ADD_FAILURE() << "frame " << i << ": re-acquired " << error << " px from the target";
    }
    if (wrong >= 3) break;
  }
  EXPECT_TRUE(lost) << "the cut moved the target 650 px: the filter cannot have followed it";
}

}  // namespace
