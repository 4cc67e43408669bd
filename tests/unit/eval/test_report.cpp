// CSV and table format, mean rows, boxes files; the lock-step runner and the plots on a synthetic
// sequence with OpenCV's KCF and CSRT (real trackers, real files).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "skytrack/eval/dataset.hpp"
#include "skytrack/eval/plots.hpp"
#include "skytrack/eval/report.hpp"
#include "skytrack/eval/runner.hpp"
#include "skytrack/eval/trackers.hpp"
#include "skytrack/test/paths.hpp"
#include "synthetic.hpp"

namespace ev = skytrack::eval;

namespace {

// A run whose frames alternate between an exact box and nothing.
ev::TrackerRun fake_run(const std::string& tracker, std::size_t frames, std::vector<double> ms) {
  ev::TrackerRun run;
  run.tracker = tracker;
  for (std::size_t i = 0; i < frames; ++i) {
    ev::FrameRecord f;
    f.scored = true;
    f.truth = cv::Rect2d{10, 10, 20, 20};
    f.reported = i % 2 == 0;
    if (f.reported) f.box = f.truth;
    run.frames.push_back(f);
  }
  run.update_ms = std::move(ms);
  return run;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in{text};
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(Report, CsvHasHeaderRowsAndMeanRows) {
  ev::SequenceRun a{"SeqA", {}, {fake_run("t1", 4, {1.0, 2.0, 3.0}), fake_run("t2", 4, {10.0})}, {}};
  ev::SequenceRun b{"SeqB", {}, {fake_run("t1", 2, {5.0}), fake_run("t2", 2, {20.0, 40.0})}, {}};
  const auto rows = ev::summarise({a, b});
  ASSERT_EQ(rows.size(), 6u);
  const auto csv = lines(ev::to_csv(rows));
  ASSERT_EQ(csv.size(), 7u);
  EXPECT_EQ(csv[0],
            "tracker,sequence,frames,precision20,success_auc,lost_fraction,reacquisitions,ms_median,ms_mean");
  // 4 frames, 2 exact: P20 0.5, AUC 0.5 * 20/21, lost 0.5, 1 re-acquisition (frame 2 after frame 1);
  // ms median 2, mean 2. The mean row sums frames and re-acquisitions.
  EXPECT_EQ(csv[1], "t1,SeqA,4,0.5000,0.4762,0.5000,1,2.000,2.000");
  EXPECT_EQ(csv[2], "t1,SeqB,2,0.5000,0.4762,0.5000,0,5.000,5.000");
  EXPECT_EQ(csv[3], "t1,mean,6,0.5000,0.4762,0.5000,1,3.500,3.500");
  EXPECT_EQ(csv[4], "t2,SeqA,4,0.5000,0.4762,0.5000,1,10.000,10.000");
  EXPECT_EQ(csv[6], "t2,mean,6,0.5000,0.4762,0.5000,1,20.000,20.000");
}

TEST(Report, TableAlignsColumns) {
  ev::SequenceRun a{"LongSequenceName", {}, {fake_run("skytrack", 4, {1.0})}, {}};
  const auto table = lines(ev::to_table(ev::summarise({a})));
  ASSERT_GE(table.size(), 4u);
  EXPECT_EQ(table[0].find("tracker"), 0u);
  EXPECT_EQ(table[1].find_first_not_of('-'), std::string::npos);  // the rule
  // Right-aligned numbers end in the same column on every row.
  EXPECT_EQ(table[0].size(), table[2].size());
  EXPECT_EQ(table[2].size(), table[3].size());
  EXPECT_EQ(table[0].find("sequence"), table[2].find("LongSequenceName"));
}

TEST(Report, BoxesTextHasOneLinePerFrameWithZerosForMisses) {
  auto run = fake_run("t", 3, {});
  run.frames[2].reported = true;
  run.frames[2].box = cv::Rect2d{1.5, 2.25, 3, 4};
  EXPECT_EQ(ev::boxes_text(run), "10.00,10.00,20.00,20.00\n0,0,0,0\n1.50,2.25,3.00,4.00\n");
}

TEST(Report, WriteBoxesMakesTrackerFolders) {
  skytrack::test::TempDir dir;
  ev::SequenceRun a{"SeqA", {}, {fake_run("t1", 2, {}), fake_run("t2", 2, {})}, {}};
  ASSERT_TRUE(ev::write_boxes(dir.path(), a));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "t1/SeqA.txt"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "t2/SeqA.txt"));
}

TEST(Trackers, UnknownNameIsAnErrorListingTheKnownOnes) {
  const auto t = ev::make_tracker("nonsense");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, ev::TrackerError::UnknownName);
  EXPECT_NE(t.error().detail.find("csrt"), std::string::npos);
  for (const char* name : {"csrt", "kcf", "mosse", "mil"}) EXPECT_TRUE(ev::make_tracker(name)) << name;
}

TEST(Trackers, PresetsTakeParamsFieldsByName) {
  EXPECT_TRUE(ev::make_tracker("skytrack:kalman_sigma=4:lost_after_misses=20"));
  EXPECT_TRUE(ev::make_tracker("paper:match_threshold=0.8"));
  const auto key = ev::make_tracker("skytrack:no_such_field=1");
  ASSERT_FALSE(key);
  EXPECT_NE(key.error().detail.find("'no_such_field' is not an overridable field"), std::string::npos) << key.error().detail;
  const auto value = ev::make_tracker("skytrack:kalman_sigma=fast");
  ASSERT_FALSE(value);
  EXPECT_NE(value.error().detail.find("kalman_sigma: 'fast' is not a number"), std::string::npos) << value.error().detail;
  const auto integer = ev::make_tracker("skytrack:lost_after_misses=2.5");
  ASSERT_FALSE(integer);
  EXPECT_NE(integer.error().detail.find("lost_after_misses: want an integer"), std::string::npos);
  const auto range = ev::make_tracker("skytrack:kalman_sigma=-1");  // Params::validate() names it
  ASSERT_FALSE(range);
  EXPECT_NE(range.error().detail.find("kalman_sigma: must be > 0"), std::string::npos) << range.error().detail;
  const auto base = ev::make_tracker("csrt:kalman_sigma=1");
  ASSERT_FALSE(base);
  EXPECT_NE(base.error().detail.find("'csrt' is not a skytrack preset"), std::string::npos);
}

// The synthetic sliding target ("Slide", `frames` frames) written under `root` and loaded back.
ev::Sequence synthetic_slide(const skytrack::test::TempDir& root, int frames) {
  ev::testing::write_synthetic_sequence(root.path(), "Slide", frames);
  auto sequence = ev::load_sequence(root / "Slide");
  if (!sequence) throw std::runtime_error("synthetic sequence: " + sequence.error().message());
  return std::move(*sequence);
}

TEST(Runner, TracksASyntheticTargetAndScoresInOriginalPixels) {
  skytrack::test::TempDir root;
  const auto sequence = synthetic_slide(root, 20);
  for (const double scale : {1.0, 0.5}) {
    ev::RunOptions options;
    options.scale = scale;
    options.snapshots = 2;
    std::size_t calls = 0;
    const auto run = ev::run_sequence(sequence, {"kcf", "csrt"}, options, [&](const ev::Progress& p) {
      ++calls;
      EXPECT_EQ(p.frames_total, 20u);
    });
    ASSERT_TRUE(run) << run.error().message();
    EXPECT_EQ(calls, 20u);
    EXPECT_EQ(run->original_size, cv::Size(200, 150));
    ASSERT_EQ(run->runs.size(), 2u);
    for (const auto& r : run->runs) {
      EXPECT_EQ(r.update_ms.size(), 19u) << r.tracker;  // every frame after the first
      EXPECT_EQ(r.frames.size(), 20u);
      const auto s = ev::score(r.frames);
      EXPECT_EQ(s.scored_frames, 20u);
      // Both keep a plain sliding target; at scale 0.5 a box is still in 200x150 pixels.
      EXPECT_GE(s.precision20, 0.9) << r.tracker << " at scale " << scale;
      const auto& last = r.frames.back();
      ASSERT_TRUE(last.reported) << r.tracker;
      EXPECT_LT(ev::centre_error_px(last.box, ev::testing::synthetic_truth(19)), 6.0) << r.tracker << " " << scale;
    }
    ASSERT_EQ(run->snapshots.size(), 2u);
    EXPECT_EQ(run->snapshots.back().frame_index, 19u);
    EXPECT_EQ(run->snapshots.back().image.size(), cv::Size(200, 150));
  }
}

TEST(Runner, MaxFramesStopsEarlyAndLeavesTheRestUnscored) {
  skytrack::test::TempDir root;
  const auto sequence = synthetic_slide(root, 10);
  ev::RunOptions options;
  options.max_frames = 4;
  const auto run = ev::run_sequence(sequence, {"kcf"}, options, {});
  ASSERT_TRUE(run);
  EXPECT_EQ(ev::score(run->runs[0].frames).scored_frames, 4u);
  EXPECT_EQ(run->runs[0].update_ms.size(), 3u);
}

// --occlude-frames: the target's box is painted over for that many frames, which are then unscored. The
// default preset reports a box in every frame of the sliding target in plain view; hidden for 20 frames,
// it coasts, then goes LOST (lost_after_misses: 10 frame periods) and reports none.
TEST(Runner, AnOcclusionHidesTheTargetForItsFramesAndLeavesThemUnscored) {
  skytrack::test::TempDir root;
  const auto sequence = synthetic_slide(root, 40);
  for (const std::size_t hidden : {std::size_t{0}, std::size_t{20}}) {
    SCOPED_TRACE(hidden);
    ev::RunOptions options;
    options.occlude_frames = hidden;
    options.occlude_at = 0.3;  // frames 12..31
    const auto run = ev::run_sequence(sequence, {"skytrack"}, options, {});
    ASSERT_TRUE(run) << run.error().message();
    const auto& frames = run->runs[0].frames;
    EXPECT_EQ(ev::score(frames).scored_frames, 40u - hidden);
    std::size_t reported_while_hidden = 0;
    for (std::size_t i = 12; i < 32; ++i) {
      EXPECT_EQ(frames[i].scored, hidden == 0) << "frame " << i;
      reported_while_hidden += frames[i].reported ? 1 : 0;
    }
    if (hidden == 0) {
      EXPECT_EQ(reported_while_hidden, 20u) << "the target in plain view";
    } else {
      EXPECT_LT(reported_while_hidden, 15u) << "the target was not hidden";
    }
  }
}

TEST(Runner, UnreadableFrameIsNamed) {
  skytrack::test::TempDir root;
  ev::testing::write_synthetic_sequence(root.path(), "Slide", 3);
  std::ofstream{root / "Slide/img/0002.png", std::ios::trunc} << "not a png";
  const auto sequence = ev::load_sequence(root / "Slide");
  ASSERT_TRUE(sequence);
  const auto run = ev::run_sequence(*sequence, {"mosse"}, {}, {});
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().code, ev::RunError::UnreadableFrame);
  EXPECT_NE(run.error().detail.find("0002.png"), std::string::npos);
}

TEST(Plots, CurvesAndFramesAreWrittenAsPng) {
  skytrack::test::TempDir root;
  const auto sequence = synthetic_slide(root, 8);
  ev::RunOptions options;
  options.snapshots = 2;
  const auto run = ev::run_sequence(sequence, {"mosse", "kcf"}, options, {});
  ASSERT_TRUE(run);
  ASSERT_TRUE(ev::write_plots(root / "plots", {*run}));
  for (const char* file : {"precision_Slide.png", "success_Slide.png", "precision_all.png", "success_all.png",
                           "frames/Slide_0004.png", "frames/Slide_0008.png"}) {
    const cv::Mat img = cv::imread((root / "plots" / file).string());
    EXPECT_FALSE(img.empty()) << file;
  }
  EXPECT_EQ(cv::imread((root / "plots/precision_all.png").string()).size(), cv::Size(800, 600));
  // Snapshots narrower than 640 px are enlarged by a whole factor: 200 → 800.
  EXPECT_EQ(cv::imread((root / "plots/frames/Slide_0008.png").string()).cols, 800);
}

TEST(Plots, MismatchedCurveIsRefused) {
  const auto img = ev::draw_curves({"t", "x", "y"}, {0.0, 1.0, 2.0}, {ev::Curve{"bad", {0.5, 0.5}, 0.5, 0}});
  ASSERT_FALSE(img);
  EXPECT_NE(img.error().find("bad"), std::string::npos);
}
