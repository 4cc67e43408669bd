#include <gtest/gtest.h>

#include <csignal>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"

using namespace std::chrono_literals;

TEST(TestSupport, RunReportsExitCodeAndOutput) {
  const auto ok = skytrack::test::run({"/bin/sh", "-c", "cat; echo err >&2; exit 3"}, 5s, "hello");
  EXPECT_EQ(ok.exit_code, 3);
  EXPECT_EQ(ok.out, "hello");
  EXPECT_EQ(ok.err, "err\n");
  EXPECT_FALSE(ok.timed_out);
}

TEST(TestSupport, RunKillsWhatOverrunsItsTimeout) {
  const auto slow = skytrack::test::run({"/bin/sleep", "30"}, 200ms);
  EXPECT_TRUE(slow.timed_out);
  EXPECT_EQ(slow.exit_code, 128 + SIGKILL);
}

TEST(TestSupport, ProcessIsStoppedAndItsOutputKept) {
  skytrack::test::TempDir dir;
  skytrack::test::Process p{"sleeper", {"/bin/sh", "-c", "echo started; exec sleep 30"}, dir.path()};
  EXPECT_TRUE(p.wait_for_output("started", 5s));
  EXPECT_TRUE(p.running());
  EXPECT_EQ(p.stop(), 128 + SIGTERM);
  EXPECT_FALSE(p.running());
}

TEST(TestSupport, FreePortsAreDistinct) {
  const auto a = skytrack::test::free_udp_port();
  const auto b = skytrack::test::free_udp_port();
  EXPECT_NE(a, 0);
  EXPECT_NE(a, b);
}
