// A regression floor for the default preset ("skytrack", Params::defaults()) on every real sequence in
// ../shared/data/sequences: skytrack-eval runs it single-threaded on the first kMaxFrames frames of each
// (so CI stays short) and its precision at 20 px and success AUC (original-resolution pixels) on each
// must not fall below the floors set from measurements. A floor, not a goal: the goal figures (all
// frames, cross-validated, beside CSRT) are in the README. Without ../shared/data the test skips; under
// CI (the environment sets CI) a missing data folder or sequence is a failure, not a skip.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/process.hpp"

using namespace std::chrono_literals;

namespace {

constexpr int kMaxFrames = 60;

struct Floor {
  double precision20;
  double success_auc;
};

// Measured with this test's command (first 60 frames, full resolution, one thread), 2026-12-17, the
// cross-validated default preset (precision20 / AUC): Car1 1.00/0.91, Car4 1.00/0.89, CarChase2 1.00/0.88,
// DTB70_Animal3 0.45/0.38, DTB70_BMX3 0.10/0.43, DTB70_MountainBike6 1.00/0.67, OTB_Crossing 1.00/0.79,
// UAV123_10fps_truck4_1 1.00/0.53, truck4_2 1.00/0.72, wakeboard4 1.00/0.67, wakeboard7 1.00/0.64,
// UAVDT_S0310 0.27/0.24, UAVDT_S0601 1.00/0.77. The floors sit about 0.1 below: they catch the loss of
// several of the 60 frames, not noise (the tracker is deterministic).
const std::map<std::string, Floor> kFloors{
    {"Car1", {0.95, 0.80}},
    {"Car4", {0.95, 0.80}},
    {"CarChase2", {0.95, 0.78}},
    {"DTB70_Animal3", {0.35, 0.28}},
    {"DTB70_BMX3", {0.05, 0.33}},
    {"DTB70_MountainBike6", {0.90, 0.57}},
    {"OTB_Crossing", {0.95, 0.69}},
    {"UAV123_10fps_truck4_1", {0.90, 0.43}},
    {"UAV123_10fps_truck4_2", {0.90, 0.62}},
    {"UAV123_10fps_wakeboard4", {0.90, 0.57}},
    {"UAV123_10fps_wakeboard7", {0.90, 0.54}},
    {"UAVDT_S0310", {0.17, 0.14}},
    {"UAVDT_S0601", {0.90, 0.67}},
};

bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0' && std::string_view{ci} != "0" && std::string_view{ci} != "false";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in{line};
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

}  // namespace

TEST(EvalTracking, DefaultPresetKeepsItsFiguresOnTheFirstFramesOfEverySequence) {
  const auto data = skytrack::test::shared_data("sequences");
  if (!data) {
    if (under_ci()) FAIL() << "../shared/data/sequences is missing, and CI is set: the eval floors cannot run";
    GTEST_SKIP() << "skipped: sequences not found under ../shared/data";
  }
  const std::filesystem::path& sequences = *data;
  skytrack::test::TempDir dir;
  const auto csv = dir / "results.csv";
  const auto r = skytrack::test::run({skytrack::test::program("skytrack-eval").string(), "--dataset",
                                      sequences.string(), "--trackers", "skytrack", "--threads", "1",
                                      "--max-frames", std::to_string(kMaxFrames), "--out", csv.string()},
                                     300s);
  ASSERT_FALSE(r.timed_out) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;

  std::map<std::string, Floor> got;
  std::ifstream in{csv};
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_EQ(line, "tracker,sequence,frames,precision20,success_auc,lost_fraction,reacquisitions,ms_median,ms_mean");
  while (std::getline(in, line)) {
    const auto f = split(line);
    ASSERT_EQ(f.size(), 9u) << line;
    if (f[0] == "skytrack" && f[1] != "mean") got[f[1]] = {std::stod(f[3]), std::stod(f[4])};
  }
  for (const auto& [sequence, floor] : kFloors) {
    SCOPED_TRACE(sequence);
    if (!std::filesystem::is_directory(sequences / sequence)) {
      if (under_ci()) ADD_FAILURE() << sequence << " is not in " << sequences << " (CI is set)";
      else std::cout << sequence << " is not in " << sequences << ": not checked\n";
      continue;
    }
    ASSERT_TRUE(got.contains(sequence)) << sequence << " missing from " << csv;
    EXPECT_GE(got[sequence].precision20, floor.precision20) << "precision@20px of the default preset fell below its floor";
    EXPECT_GE(got[sequence].success_auc, floor.success_auc) << "success AUC of the default preset fell below its floor";
  }
  // A sequence the floors do not name is one nobody measured: say so, so its floor gets added.
  for (const auto& [sequence, figures] : got) {
    EXPECT_TRUE(kFloors.contains(sequence)) << sequence << " has no floor in this test";
  }
}
