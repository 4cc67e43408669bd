// read_file() and why_not_writable(): what start-up code uses so that a bad path is a message naming
// it, never an exception or a blocked open.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "skytrack/shared/file.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack {
namespace {

TEST(ReadFile, ReadsARegularFile) {
  test::TempDir dir;
  std::ofstream{dir / "a.txt"} << "hello\n";
  const auto text = read_file(dir / "a.txt");
  ASSERT_TRUE(text) << text.error().message();
  EXPECT_EQ(*text, "hello\n");
}

TEST(ReadFile, RefusesWhatIsNotARegularFileByPath) {
  test::TempDir dir;
  auto r = read_file(dir.path());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message(), dir.path().string() + ": is a directory, not a file");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  r = read_file(dir / "fifo");  // would block an std::ifstream until a writer came
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "is a FIFO, not a regular file");
  r = read_file(dir / "none");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "no such file");
}

TEST(ReadFile, AReadErrorIsNamed) {
  // A regular file whose read fails (at offset 0 nothing is mapped), for root too, unlike chmod 000.
  const auto r = read_file("/proc/self/mem");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message(), "/proc/self/mem: Input/output error");
}

TEST(ReadFile, TheSizeIsBoundedBeforeReading) {
  test::TempDir dir;
  std::ofstream{dir / "big"} << std::string(5000, 'x');
  const auto r = read_file(dir / "big", 4096);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().reason, "is 5000 bytes, more than the limit of 4096");
}

TEST(WhyNotWritable, NamesWhatStopsTheWrite) {
  test::TempDir dir;
  EXPECT_EQ(why_not_writable(dir / "new.state"), "");
  EXPECT_EQ(why_not_writable(dir.path()), "is a directory, not a file");
  EXPECT_EQ(why_not_writable(dir / "no" / "x.state"), "its folder " + (dir / "no").string() + ": No such file or directory");
  std::ofstream{dir / "plain"} << "x";
  EXPECT_EQ(why_not_writable(dir / "plain" / "x.state"), "its folder " + (dir / "plain").string() + " is not a directory");
}

}  // namespace
}  // namespace skytrack
