// Ground truth in both layouts, every separator, unscored frames, and the folder checks.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "skytrack/eval/dataset.hpp"
#include "skytrack/test/paths.hpp"

namespace ev = skytrack::eval;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream{file, std::ios::binary} << text;
}

// The frames of ground truth `text`, which must parse in the TLP layout (none when it does not).
std::vector<ev::GroundTruthFrame> tlp_frames(const std::string& text) {
  const auto truth = ev::parse_ground_truth(text, "gt");
  if (!truth) {
    ADD_FAILURE() << truth.error().message();
    return {};
  }
  EXPECT_EQ(truth->layout, ev::Layout::Tlp);
  return truth->frames;
}

// A sequence folder with `frames` small images and the given ground truth.
fs::path make_sequence(const fs::path& root, const std::string& name, int frames, const std::string& truth) {
  const fs::path dir = root / name;
  fs::create_directories(dir / "img");
  for (int i = 1; i <= frames; ++i) {
    char file[32];
    std::snprintf(file, sizeof file, "%04d.jpg", i);
    cv::imwrite((dir / "img" / file).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(i, 2 * i, 3 * i)));
  }
  write(dir / "groundtruth_rect.txt", truth);
  return dir;
}

}  // namespace

TEST(GroundTruth, OtbWithCommasTabsSpacesAndCrlf) {
  const auto truth = ev::parse_ground_truth("1,2,3,4\r\n5\t6\t7\t8\n9 10  11 12\n13, 14,\t15 ,16\n", "gt");
  ASSERT_TRUE(truth) << truth.error().message();
  EXPECT_EQ(truth->layout, ev::Layout::Otb);
  ASSERT_EQ(truth->frames.size(), 4u);
  EXPECT_EQ(truth->frames[0].box, cv::Rect2d(1, 2, 3, 4));
  EXPECT_EQ(truth->frames[1].box, cv::Rect2d(5, 6, 7, 8));
  EXPECT_EQ(truth->frames[2].box, cv::Rect2d(9, 10, 11, 12));
  EXPECT_EQ(truth->frames[3].box, cv::Rect2d(13, 14, 15, 16));
  for (const auto& f : truth->frames) EXPECT_TRUE(f.scored);
}

TEST(GroundTruth, OtbDecimalsAndTrailingBlankLines) {
  const auto truth = ev::parse_ground_truth("1.5,2.25,30,40\n\n\n", "gt");
  ASSERT_TRUE(truth) << truth.error().message();
  ASSERT_EQ(truth->frames.size(), 1u);
  EXPECT_DOUBLE_EQ(truth->frames[0].box.x, 1.5);
  EXPECT_DOUBLE_EQ(truth->frames[0].box.y, 2.25);
}

TEST(GroundTruth, OtbEmptyAndNanBoxesAreNotScored) {
  const auto truth = ev::parse_ground_truth("1,2,3,4\n0,0,0,0\nNaN,NaN,NaN,NaN\n5,6,0,8\n5,6,7,-1\n", "gt");
  ASSERT_TRUE(truth) << truth.error().message();
  ASSERT_EQ(truth->frames.size(), 5u);
  EXPECT_TRUE(truth->frames[0].scored);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_FALSE(truth->frames[i].scored) << "frame " << i;
}

TEST(GroundTruth, TlpLayoutOccludedFramesAreNotScored) {
  const auto frames = tlp_frames("1,539,253,355,255,0\n2,534,249,357,256,1\n3,530,245,358,257,0");
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[0].scored);
  EXPECT_EQ(frames[0].box, cv::Rect2d(539, 253, 355, 255));
  EXPECT_FALSE(frames[1].scored);
  EXPECT_TRUE(frames[2].scored);
  EXPECT_EQ(frames[2].box, cv::Rect2d(530, 245, 358, 257));
}

TEST(GroundTruth, TlpWithTabsAndSpacesAndEmptyBox) {
  const auto frames = tlp_frames("1\t10\t20\t30\t40\t0\n2 10 20 0 0 0\n");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].scored);
  EXPECT_FALSE(frames[1].scored);
}

TEST(GroundTruth, TlpSkippedFrameNumbersLeaveUnscoredFrames) {
  const auto frames = tlp_frames("1,1,1,5,5,0\n4,2,2,5,5,0\n");
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(frames[0].scored);
  EXPECT_FALSE(frames[1].scored);
  EXPECT_FALSE(frames[2].scored);
  EXPECT_TRUE(frames[3].scored);
  EXPECT_EQ(frames[3].box, cv::Rect2d(2, 2, 5, 5));
}

struct BadLine {
  std::string text;
  std::string expected_in_message;
};

class GroundTruthBadLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(GroundTruthBadLine, NamesFileAndLine) {
  const auto truth = ev::parse_ground_truth(GetParam().text, "Seq/groundtruth_rect.txt");
  ASSERT_FALSE(truth);
  EXPECT_EQ(truth.error().code, ev::DatasetError::BadGroundTruthLine);
  EXPECT_NE(truth.error().detail.find("Seq/groundtruth_rect.txt"), std::string::npos) << truth.error().detail;
  EXPECT_NE(truth.error().detail.find(GetParam().expected_in_message), std::string::npos) << truth.error().detail;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GroundTruthBadLine,
    ::testing::Values(BadLine{"1,2,3\n", "line 1: 3 fields"},
                      BadLine{"1,2,3,4\n1,2,x,4\n", "line 2: field 3 'x' is not a number"},
                      BadLine{"1,2,3,4\n1,2,3,4,5,0\n", "line 2: 6 fields"},
                      BadLine{"1,2,3,4\n\n1,2,3,4\n", "line 3: follows a blank line"},
                      BadLine{"1,2,,4\n", "line 1: field 3 '' is not a number"},
                      BadLine{"1,0,0,5,5,0\n1,0,0,5,5,0\n", "line 2: frame number"},
                      BadLine{"1.5,0,0,5,5,0\n", "line 1: frame number"},
                      BadLine{"1,0,0,5,5,2\n", "line 1: occluded flag '2'"},
                      BadLine{"1,2,inf,4\n", "field 3 'inf'"}, BadLine{"", "no ground-truth lines"}));

TEST(Dataset, LoadsOtbAndTlpSequencesSortedByName) {
  skytrack::test::TempDir root;
  make_sequence(root.path(), "B_tlp", 3, "1,1,1,10,10,1\n2,2,2,10,10,0\n3,3,3,10,10,0\n");
  make_sequence(root.path(), "A_otb", 2, "1 2 10 10\n3 4 10 10\n");
  fs::create_directories(root / "not_a_sequence");
  const auto all = ev::load_dataset(root.path(), {});
  ASSERT_TRUE(all) << all.error().message();
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].name, "A_otb");
  EXPECT_EQ((*all)[0].layout, ev::Layout::Otb);
  EXPECT_EQ((*all)[0].frame_paths.size(), 2u);
  EXPECT_EQ((*all)[0].first_frame, 0u);
  EXPECT_EQ((*all)[1].name, "B_tlp");
  EXPECT_EQ((*all)[1].layout, ev::Layout::Tlp);
  EXPECT_EQ((*all)[1].first_frame, 1u);  // frame 1 is occluded: trackers start from frame 2
  EXPECT_TRUE((*all)[1].warnings.empty());
}

TEST(Dataset, SelectsNamedSequencesAndRejectsUnknownOnes) {
  skytrack::test::TempDir root;
  make_sequence(root.path(), "One", 1, "1,1,5,5\n");
  make_sequence(root.path(), "Two", 1, "1,1,5,5\n");
  const auto two = ev::load_dataset(root.path(), {"Two"});
  ASSERT_TRUE(two) << two.error().message();
  ASSERT_EQ(two->size(), 1u);
  EXPECT_EQ((*two)[0].name, "Two");
  const auto bad = ev::load_dataset(root.path(), {"Three"});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ev::DatasetError::UnknownSequence);
  EXPECT_NE(bad.error().detail.find("Three"), std::string::npos);
  EXPECT_NE(bad.error().detail.find("One, Two"), std::string::npos) << bad.error().detail;
}

TEST(Dataset, AFolderThatIsOneSequenceIsLoadedAsSuch) {
  skytrack::test::TempDir root;
  const auto dir = make_sequence(root.path(), "Solo", 2, "1,1,5,5\n1,1,5,5\n");
  const auto one = ev::load_dataset(dir, {});
  ASSERT_TRUE(one) << one.error().message();
  ASSERT_EQ(one->size(), 1u);
  EXPECT_EQ((*one)[0].name, "Solo");
}

TEST(Dataset, MissingDirectoryAndNoSequencesAreErrors) {
  skytrack::test::TempDir root;
  const auto missing = ev::load_dataset(root / "nope", {});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ev::DatasetError::MissingDirectory);
  EXPECT_NE(missing.error().detail.find("nope"), std::string::npos);
  const auto empty = ev::load_dataset(root.path(), {});
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().code, ev::DatasetError::NoSequences);
}

TEST(Dataset, BadGroundTruthInASequenceNamesTheFile) {
  skytrack::test::TempDir root;
  make_sequence(root.path(), "Broken", 2, "1,1,5,5\n1;1;5;5\n");
  const auto bad = ev::load_dataset(root.path(), {});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ev::DatasetError::BadGroundTruthLine);
  EXPECT_NE(bad.error().detail.find("Broken/groundtruth_rect.txt line 2"), std::string::npos) << bad.error().detail;
}

TEST(Dataset, SequenceWithoutImagesOrWithoutScoredFrameIsAnError) {
  skytrack::test::TempDir root;
  make_sequence(root.path(), "NoImages", 0, "1,1,5,5\n");
  const auto no_images = ev::load_sequence(root / "NoImages");
  ASSERT_FALSE(no_images);
  EXPECT_EQ(no_images.error().code, ev::DatasetError::NoFrames);
  make_sequence(root.path(), "AllHidden", 2, "1,1,1,5,5,1\n2,1,1,5,5,1\n");
  const auto hidden = ev::load_sequence(root / "AllHidden");
  ASSERT_FALSE(hidden);
  EXPECT_EQ(hidden.error().code, ev::DatasetError::NoScoredFrame);
}

TEST(Dataset, CountMismatchKeepsTheShorterAndWarns) {
  skytrack::test::TempDir root;
  make_sequence(root.path(), "Short", 3, "1,1,5,5\n1,1,5,5\n");
  const auto s = ev::load_sequence(root / "Short");
  ASSERT_TRUE(s) << s.error().message();
  EXPECT_EQ(s->frame_paths.size(), 2u);
  EXPECT_EQ(s->truth.size(), 2u);
  ASSERT_EQ(s->warnings.size(), 1u);
  EXPECT_NE(s->warnings[0].find("3 images but ground truth for 2"), std::string::npos) << s->warnings[0];
}

TEST(Dataset, FrameRateComesFromAWordOfTheName) {
  EXPECT_EQ(ev::frame_rate_from_name("UAV123_10fps_truck4_1"), 10.0);
  EXPECT_EQ(ev::frame_rate_from_name("clip-25fps"), 25.0);
  EXPECT_EQ(ev::frame_rate_from_name("29.97fps_x"), 29.97);
  EXPECT_EQ(ev::frame_rate_from_name("Car4"), std::nullopt);
  EXPECT_EQ(ev::frame_rate_from_name("fps_only"), std::nullopt);      // no number
  EXPECT_EQ(ev::frame_rate_from_name("x_0fps"), std::nullopt);        // not a rate
  EXPECT_EQ(ev::frame_rate_from_name("x_5000fps"), std::nullopt);     // beyond 1000
  EXPECT_EQ(ev::frame_rate_from_name("x_10fpsish"), std::nullopt);    // not the whole word
}

// UAV123 marks frames where the target is absent with NaN,NaN,NaN,NaN: unscored, also at the start (the
// tracker then starts on the first frame with a box) — and the folder name gives the 10 fps rate.
TEST(Dataset, Uav123NanLinesAreUnscoredAndTheRateComesFromTheName) {
  skytrack::test::TempDir dir;
  make_sequence(dir.path(), "UAV123_10fps_person", 5, "NaN,NaN,NaN,NaN\n1,2,3,4\nNaN,NaN,NaN,NaN\n5,6,7,8\nnan,nan,nan,nan\n");
  const auto s = ev::load_sequence(dir / "UAV123_10fps_person");
  ASSERT_TRUE(s) << s.error().message();
  EXPECT_EQ(s->first_frame, 1u);
  ASSERT_EQ(s->truth.size(), 5u);
  EXPECT_FALSE(s->truth[0].scored);
  EXPECT_TRUE(s->truth[1].scored);
  EXPECT_FALSE(s->truth[2].scored);
  EXPECT_TRUE(s->truth[3].scored);
  EXPECT_FALSE(s->truth[4].scored);
  EXPECT_EQ(s->fps, 10.0);
}
