// A regression floor for the default preset ("skytrack", Params::defaults()) on the real sequences in
// ../shared/data/sequences: skytrack-eval runs it single-threaded and its precision at 20 px (in
// original-resolution pixels) on each sequence must not fall below the floor set from measurements.
// A floor, not a goal: the goal figures are in the eval report. Every frame of each sequence is evaluated
// (the default preset runs at a few ms a frame; decoding the JPEGs costs about as much).

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/process.hpp"

using namespace std::chrono_literals;

namespace {

constexpr int kMaxFrames = 0;  // all

// Measured with this test's command (all frames, full resolution, one thread), 2026-12-15, with 2x2 block
// ZNCC and weak peaks at the prediction: Car1 1.0000, Car4 1.0000, CarChase2 1.0000 (also CSRT's figures).
// Before them (2026-12-14): 1.0000 / 0.9954 / 0.9983. The floors catch the loss of a few dozen frames.
const std::map<std::string, double> kFloors{
    {"Car1", 0.98},
    {"Car4", 0.98},
    {"CarChase2", 0.98},
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in{line};
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

}  // namespace

TEST(EvalTracking, DefaultPresetKeepsItsPrecisionOnEachSequence) {
  SKYTRACK_REQUIRE_DATA(sequences, "sequences");
  skytrack::test::TempDir dir;
  const auto csv = dir / "results.csv";
  const auto r = skytrack::test::run({skytrack::test::program("skytrack-eval").string(), "--dataset",
                                      sequences.string(), "--trackers", "skytrack", "--threads", "1",
                                      "--max-frames", std::to_string(kMaxFrames), "--out", csv.string()},
                                     840s);
  ASSERT_FALSE(r.timed_out) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;

  std::map<std::string, double> precision;
  std::ifstream in{csv};
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_EQ(line, "tracker,sequence,frames,precision20,success_auc,lost_fraction,reacquisitions,ms_median,ms_mean");
  while (std::getline(in, line)) {
    const auto f = split(line);
    ASSERT_EQ(f.size(), 9u) << line;
    if (f[0] == "skytrack" && f[1] != "mean") precision[f[1]] = std::stod(f[3]);
  }
  for (const auto& [sequence, floor] : kFloors) {
    if (!std::filesystem::is_directory(sequences / sequence)) {
      std::cout << sequence << " is not in " << sequences << ": not checked\n";
      continue;
    }
    ASSERT_TRUE(precision.contains(sequence)) << sequence << " missing from " << csv;
    EXPECT_GE(precision[sequence], floor) << sequence << ": precision@20px of the default preset fell below its floor";
  }
}
