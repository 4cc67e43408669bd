// The skytrack-eval program itself: bad input gives a clear message and a non-zero exit; a good run
// writes the CSV, the boxes, the plots, the table and progress. Runs the real binary on a synthetic
// sequence written to a temporary folder (no shared data needed).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/process.hpp"
#include "synthetic.hpp"

using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

skytrack::test::RunResult eval(const std::vector<std::string>& args) {
  std::vector<std::string> argv;
  argv.reserve(args.size() + 1);
  argv.push_back(skytrack::test::program("skytrack-eval").string());
  for (const auto& a : args) argv.push_back(a);
  return skytrack::test::run(argv, 120s);
}

std::vector<std::string> read_lines(const fs::path& file) {
  std::ifstream in{file};
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(EvalCli, MissingDatasetDirectory) {
  skytrack::test::TempDir dir;
  const auto r = eval({"--dataset", (dir / "nope").string(), "--trackers", "kcf", "--out", (dir / "r.csv").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing directory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "r.csv"));
}

TEST(EvalCli, DatasetWithoutSequences) {
  skytrack::test::TempDir dir;
  fs::create_directories(dir / "data/empty_folder");
  const auto r = eval({"--dataset", (dir / "data").string(), "--trackers", "kcf", "--out", (dir / "r.csv").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no sequences"), std::string::npos) << r.err;
}

TEST(EvalCli, BadGroundTruthLineNamesFileAndLine) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "Seq", 3);
  std::ofstream{dir / "data/Seq/groundtruth_rect.txt", std::ios::trunc} << "1,2,3,4\n1,2,three,4\n1,2,3,4\n";
  const auto r = eval({"--dataset", (dir / "data").string(), "--trackers", "kcf", "--out", (dir / "r.csv").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("Seq/groundtruth_rect.txt line 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'three'"), std::string::npos) << r.err;
}

TEST(EvalCli, UnknownTrackerAndUnknownSequence) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "Seq", 3);
  const auto t = eval({"--dataset", (dir / "data").string(), "--trackers", "kcf,tld", "--out", (dir / "r.csv").string()});
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.err.find("unknown tracker: 'tld'"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("csrt"), std::string::npos) << t.err;  // the known names are listed
  const auto s = eval({"--dataset", (dir / "data").string(), "--sequences", "Other", "--trackers", "kcf", "--out",
                       (dir / "r.csv").string()});
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_NE(s.err.find("unknown sequence: 'Other'"), std::string::npos) << s.err;
}

TEST(EvalCli, BadUsageIsRefused) {
  skytrack::test::TempDir dir;
  const auto scale = eval({"--dataset", dir.path().string(), "--out", (dir / "r.csv").string(), "--scale", "0"});
  EXPECT_NE(scale.exit_code, 0);
  const auto no_out = eval({"--dataset", dir.path().string()});
  EXPECT_EQ(no_out.exit_code, 1);
  EXPECT_NE(no_out.err.find("--out"), std::string::npos) << no_out.err;
}

TEST(EvalCli, RunWritesCsvBoxesPlotsTableAndProgress) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideA", 12, 1);
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideB", 10, 2);
  const auto r = eval({"--dataset", (dir / "data").string(), "--trackers", "kcf,mosse", "--scale", "0.5", "--out",
                       (dir / "out/results.csv").string(), "--boxes-out", (dir / "boxes").string(), "--plots",
                       (dir / "plots").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = read_lines(dir / "out/results.csv");
  ASSERT_EQ(csv.size(), 1u + 2u * 3u);  // header, then per tracker: 2 sequences and the mean
  EXPECT_EQ(csv[0], "tracker,sequence,frames,precision20,success_auc,lost_fraction,reacquisitions,ms_median,ms_mean");
  EXPECT_EQ(csv[1].rfind("kcf,SlideA,12,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("kcf,SlideB,10,", 0), 0u) << csv[2];
  EXPECT_EQ(csv[3].rfind("kcf,mean,22,", 0), 0u) << csv[3];
  EXPECT_EQ(csv[6].rfind("mosse,mean,22,", 0), 0u) << csv[6];
  for (const auto& line : csv) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 8) << line;
  // KCF follows the slide: its precision is printed first in the row.
  EXPECT_EQ(csv[1].substr(0, 21), "kcf,SlideA,12,1.0000,");

  const auto boxes = read_lines(dir / "boxes/kcf/SlideA.txt");
  ASSERT_EQ(boxes.size(), 12u);
  EXPECT_EQ(boxes[0], "30.00,40.00,40.00,40.00");  // the init box, back in original pixels
  EXPECT_TRUE(fs::is_regular_file(dir / "boxes/mosse/SlideB.txt"));
  EXPECT_EQ(read_lines(dir / "boxes/mosse/SlideB.txt").size(), 10u);

  for (const char* f : {"precision_all.png", "success_all.png", "precision_SlideA.png", "success_SlideB.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "plots" / f)) << f;
  }
  EXPECT_FALSE(fs::is_empty(dir / "plots/frames"));

  EXPECT_NE(r.out.find("original-resolution pixels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kcf      SlideA"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[1/2] SlideA: 12/12 frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2] SlideB: 10/10 frames"), std::string::npos) << r.err;
}

TEST(EvalCli, ListTrackersNamesOpenCvsOnes) {
  const auto r = eval({"--list-trackers"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"csrt", "kcf", "mosse", "mil"}) EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

// Each sequence's frame rate: the name's "_10fps_" word, else --fps, and --fps-of over both; the
// progress says which, and a bad or stray --fps-of is refused by name.
TEST(EvalCli, FrameRatePerSequence) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "Slide_10fps_a", 4, 1);
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideB", 4, 2);
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideC", 4, 3);
  const auto r = eval({"--dataset", (dir / "data").string(), "--trackers", "mosse", "--fps", "25", "--fps-of",
                       "SlideC=12.5", "--out", (dir / "r.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("Slide_10fps_a: 10 fps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("SlideB: 25 fps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("SlideC: 12.5 fps"), std::string::npos) << r.err;
  const auto bad = eval({"--dataset", (dir / "data").string(), "--trackers", "mosse", "--fps-of", "SlideC=fast",
                         "--out", (dir / "r.csv").string()});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--fps-of 'SlideC=fast'"), std::string::npos) << bad.err;
  const auto stray = eval({"--dataset", (dir / "data").string(), "--trackers", "mosse", "--fps-of", "Other=10",
                           "--out", (dir / "r.csv").string()});
  EXPECT_EQ(stray.exit_code, 1);
  EXPECT_NE(stray.err.find("'Other', which is not being evaluated"), std::string::npos) << stray.err;
}

// --cross-validate runs the grid's points (and --trackers beside them) and prints each sequence's figures
// with the point chosen on the other sequence; --cv-out has them as CSV.
TEST(EvalCli, CrossValidateRunsTheGridAndScoresEachSequenceWithoutItself) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideA", 8, 1);
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideB", 8, 2);
  const auto r = eval({"--dataset", (dir / "data").string(), "--cross-validate", "--grid", "kalman_sigma=0.4,4",
                       "--grid", "lost_after_misses=5,10", "--trackers", "mosse", "--out", (dir / "r.csv").string(),
                       "--cv-out", (dir / "cv.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("cross-validation over 4 grid points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cross-validated mean: precision20"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fit on all (skytrack:kalman_sigma="), std::string::npos) << r.out;
  const auto csv = read_lines(dir / "r.csv");
  ASSERT_EQ(csv.size(), 1u + 5u * 3u);  // 4 grid points and mosse, 2 sequences and a mean each
  EXPECT_EQ(csv[1].rfind("skytrack:kalman_sigma=0.4:lost_after_misses=5,SlideA,", 0), 0u) << csv[1];
  const auto cv = read_lines(dir / "cv.csv");
  ASSERT_EQ(cv.size(), 5u);
  EXPECT_EQ(cv[0], "sequence,chosen,precision20,success_auc");
  EXPECT_EQ(cv[1].rfind("SlideA,skytrack:", 0), 0u) << cv[1];
  EXPECT_EQ(cv[3].rfind("cross-validated mean,,", 0), 0u) << cv[3];

  const auto no_grid = eval({"--dataset", (dir / "data").string(), "--cross-validate", "--out", (dir / "r.csv").string()});
  EXPECT_EQ(no_grid.exit_code, 1);
  EXPECT_NE(no_grid.err.find("--cross-validate needs at least one --grid"), std::string::npos) << no_grid.err;
  const auto stray = eval({"--dataset", (dir / "data").string(), "--grid", "kalman_sigma=1,2", "--out",
                           (dir / "r.csv").string()});
  EXPECT_EQ(stray.exit_code, 1);
  EXPECT_NE(stray.err.find("--grid needs --cross-validate"), std::string::npos) << stray.err;
  const auto bad_field = eval({"--dataset", (dir / "data").string(), "--cross-validate", "--grid", "speed=1,2",
                               "--out", (dir / "r.csv").string()});
  EXPECT_EQ(bad_field.exit_code, 1);
  EXPECT_NE(bad_field.err.find("'speed' is not an overridable field"), std::string::npos) << bad_field.err;
}

TEST(EvalCli, CpuClockIsSaidInTheTable) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "SlideA", 4, 1);
  const auto r = eval({"--dataset", (dir / "data").string(), "--trackers", "mosse", "--clock", "cpu", "--out",
                       (dir / "r.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(thread CPU time)"), std::string::npos) << r.out;
  EXPECT_NE(eval({"--dataset", (dir / "data").string(), "--clock", "sundial", "--out", (dir / "r.csv").string()}).exit_code, 0);
}
