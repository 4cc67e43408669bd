// The README's main job, exactly as a user runs it: ./demo on the embedded default (simulated camera and
// gimbal, skytrack-link at 57600 bit/s with loss, the ground station's demo mission).
#include <gtest/gtest.h>

#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack::test;

TEST(EndToEnd, TheReadmeDemoRunsTheMissionAndLeavesTheSessionFolder) {
  TempDir out;
  const auto r = run({"/usr/bin/env", "DEMO_REBUILD=0", "SKYTRACK_BUILD_DIR=" + bin_dir().parent_path().string(),
                      (source_dir() / "demo").string(), "--out", out.path().string(),
                      "--seed", "6060"},
                     300s);
  std::cout << r.out << "\n";
  ASSERT_FALSE(r.timed_out) << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("demo summary"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "session" / "session.tlog"));
  EXPECT_TRUE(std::filesystem::exists(out / "session" / "telemetry.csv"));
  bool any_png = false;
  if (std::filesystem::exists(out / "session" / "frames")) {
    for (const auto& e : std::filesystem::directory_iterator(out / "session" / "frames"))
      any_png = any_png || e.path().extension() == ".png";
  }
  EXPECT_TRUE(any_png) << "no frame with the track box drawn";
}
