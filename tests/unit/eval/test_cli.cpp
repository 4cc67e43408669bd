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

// skytrack-eval on dir/data with `args`, its results to dir/r.csv, is refused: exit code 1 and an error
// that names each of `wanted`.
::testing::AssertionResult refused(const skytrack::test::TempDir& dir, const std::vector<std::string>& args,
                                   const std::vector<std::string>& wanted) {
  std::vector<std::string> argv{"--dataset", (dir / "data").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--out", (dir / "r.csv").string()});
  const auto r = eval(argv);
  if (r.exit_code != 1) return ::testing::AssertionFailure() << "exit code " << r.exit_code << ", not 1:\n" << r.err;
  for (const auto& w : wanted) {
    if (r.err.find(w) == std::string::npos) return ::testing::AssertionFailure() << "'" << w << "' is not in:\n" << r.err;
  }
  return ::testing::AssertionSuccess();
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
  EXPECT_TRUE(refused(dir, {"--trackers", "kcf"}, {"no sequences"}));
}

TEST(EvalCli, BadGroundTruthLineNamesFileAndLine) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "Seq", 3);
  std::ofstream{dir / "data/Seq/groundtruth_rect.txt", std::ios::trunc} << "1,2,3,4\n1,2,three,4\n1,2,3,4\n";
  EXPECT_TRUE(refused(dir, {"--trackers", "kcf"}, {"Seq/groundtruth_rect.txt line 2", "'three'"}));
}

TEST(EvalCli, UnknownTrackerAndUnknownSequence) {
  skytrack::test::TempDir dir;
  skytrack::eval::testing::write_synthetic_sequence(dir / "data", "Seq", 3);
  // The known names are listed with the unknown one.
  EXPECT_TRUE(refused(dir, {"--trackers", "kcf,tld"}, {"unknown tracker: 'tld'", "csrt"}));
  EXPECT_TRUE(refused(dir, {"--sequences", "Other", "--trackers", "kcf"}, {"unknown sequence: 'Other'"}));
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
  EXPECT_TRUE(refused(dir, {"--trackers", "mosse", "--fps-of", "SlideC=fast"}, {"--fps-of 'SlideC=fast'"}));
  EXPECT_TRUE(refused(dir, {"--trackers", "mosse", "--fps-of", "Other=10"}, {"'Other', which is not being evaluated"}));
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

  EXPECT_TRUE(refused(dir, {"--cross-validate"}, {"--cross-validate needs at least one --grid"}));
  EXPECT_TRUE(refused(dir, {"--grid", "kalman_sigma=1,2"}, {"--grid needs --cross-validate"}));
  EXPECT_TRUE(refused(dir, {"--cross-validate", "--grid", "speed=1,2"}, {"'speed' is not an overridable field"}));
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
