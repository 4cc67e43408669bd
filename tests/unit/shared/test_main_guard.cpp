// guarded_main(): an exception nobody caught is reported by type and message with a non-zero exit, in
// main's thread and in any other.
#include <gtest/gtest.h>

#include <ios>
#include <thread>

#include "skytrack/shared/main_guard.hpp"

namespace skytrack {
namespace {

TEST(GuardedMain, AnUncaughtExceptionIsNamedAndTheExitIsNonZero) {
  testing::internal::CaptureStderr();
  const int code = guarded_main("prog", []() -> int { throw std::ios_base::failure("underflow error reading the file"); });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kExitUnexpected);
  EXPECT_NE(err.find("prog: unexpected error: std::ios_base::failure"), std::string::npos) << err;
  EXPECT_NE(err.find("underflow error reading the file"), std::string::npos) << err;
}

TEST(GuardedMain, TheBodysExitCodeIsKept) {
  EXPECT_EQ(guarded_main("prog", [] { return 3; }), 3);
}

TEST(GuardedMainDeathTest, AnExceptionLeavingAnotherThreadIsNamedNotAborted) {
  EXPECT_EXIT(
      {
        (void)guarded_main("prog", [] {
          std::thread t{[] { throw std::runtime_error("frame thread failed"); }};
          t.join();
          return 0;
        });
      },
      testing::ExitedWithCode(kExitUnexpected), "prog: fatal: std::runtime_error: frame thread failed");
}

}  // namespace
}  // namespace skytrack
