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
  EXPECT_EQ(csv[0], "tracker,sequence,frames,precision20,success_auc,lost_fraction,ms_median,ms_mean");
  EXPECT_EQ(csv[1].rfind("kcf,SlideA,12,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("kcf,SlideB,10,", 0), 0u) << csv[2];
  EXPECT_EQ(csv[3].rfind("kcf,mean,22,", 0), 0u) << csv[3];
  EXPECT_EQ(csv[6].rfind("mosse,mean,22,", 0), 0u) << csv[6];
  for (const auto& line : csv) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 7) << line;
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
