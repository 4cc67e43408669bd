// Integration on real SocketCAN: the host kernel has no AF_CAN, so gimbal_vcan_check runs on vcan0
// inside a QEMU guest booting Debian's kernel (qemu_vcan.sh). Skips, saying why, where QEMU, busybox
// or the kernel package is unavailable, or the guest cannot boot in time.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include <skytrack/test/paths.hpp>
#include <skytrack/test/process.hpp>

namespace {

TEST(CanopenOnVcanInQemu, DriverAndSimulatedDrivesOverRealSocketCan) {
  const auto script = skytrack::test::source_dir() / "tests/loopback/gimbal/qemu_vcan.sh";
  const auto program = skytrack::test::program("gimbal_vcan_check");
  ASSERT_TRUE(std::filesystem::exists(program)) << program;
  const auto r = skytrack::test::run({"/bin/bash", script.string(), program.string(), SKYTRACK_GIMBAL_QEMU_CACHE, "100"},
                                     std::chrono::seconds{115});
  if (r.exit_code == 77) GTEST_SKIP() << r.out;
  ASSERT_FALSE(r.timed_out) << r.out << r.err;
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
  std::cout << r.out;
}

}  // namespace
