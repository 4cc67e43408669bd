#include <gtest/gtest.h>

#include <filesystem>

#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/serial.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/transport_wait.hpp"

using namespace std::chrono_literals;
using skytrack::test::read_exactly;
using skytrack::test::write_all;

namespace skytrack::link {

namespace {
std::vector<std::uint8_t> every_byte_value(int repeats) {
  std::vector<std::uint8_t> v;
  for (int r = 0; r < repeats; ++r) {
    for (int b = 0; b < 256; ++b) v.push_back(static_cast<std::uint8_t>(b));
  }
  return v;
}
}  // namespace

TEST(PtyPair, IsBinaryCleanBothWays) {
  auto pair = PtyPair::open();
  ASSERT_TRUE(pair) << pair.error().message();
  EXPECT_TRUE(pair->slave_path().starts_with("/dev/pts/")) << pair->slave_path();
  // Every byte value, including XON/XOFF, CR/LF, ^C, ^D, ^Z and 0xFF, must cross untouched.
  const auto data = every_byte_value(8);
  ASSERT_TRUE(write_all(pair->master(), data, 10000ms));
  EXPECT_EQ(read_exactly(pair->slave(), data.size(), 10000ms), data);
  ASSERT_TRUE(write_all(pair->slave(), data, 10000ms));
  EXPECT_EQ(read_exactly(pair->master(), data.size(), 10000ms), data);
}

TEST(PtyPair, TheSlavePathOpensAsASerialPort) {
  auto pair = PtyPair::open();
  ASSERT_TRUE(pair) << pair.error().message();
  auto port = open_serial(pair->slave_path(), 57600);
  ASSERT_TRUE(port) << port.error().message();
  const auto data = every_byte_value(2);
  ASSERT_TRUE(write_all(**port, data, 10000ms));
  EXPECT_EQ(read_exactly(pair->master(), data.size(), 10000ms), data);
}

TEST(PtyPair, MasterReportsClosedWhenTheSlaveIsGone) {
  auto pair = PtyPair::open();
  ASSERT_TRUE(pair);
  pair->slave().close();
  std::vector<std::uint8_t> buffer(16);
  const auto r = pair->master().read(buffer);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, LinkErrc::closed);
}

TEST(SerialPort, WithNothingWaitingReadsNothingRatherThanClosed) {
  // A raw tty reads 0 bytes when idle; taking that for end of file stopped every reader that drains
  // a serial port until it is empty (skytrack-link, the payload's uplink).
  auto pair = PtyPair::open();
  ASSERT_TRUE(pair) << pair.error().message();
  auto port = open_serial(pair->slave_path(), 57600);
  ASSERT_TRUE(port) << port.error().message();
  std::vector<std::uint8_t> buffer(16);
  for (int i = 0; i < 3; ++i) {
    const auto r = (*port)->read(buffer);
    ASSERT_TRUE(r) << r.error().message();
    EXPECT_EQ(*r, 0U);
  }
  const std::vector<std::uint8_t> hello{0x55, 0x00, 0xFD};
  ASSERT_TRUE(write_all(pair->master(), hello, 5000ms));
  EXPECT_EQ(read_exactly(**port, hello.size(), 5000ms), hello);
  const auto drained = (*port)->read(buffer);
  ASSERT_TRUE(drained) << drained.error().message();
  EXPECT_EQ(*drained, 0U);
}

TEST(SerialPort, ReportsClosedWhenTheOtherEndHangsUp) {
  auto pair = PtyPair::open();
  ASSERT_TRUE(pair) << pair.error().message();
  auto port = open_serial(pair->slave_path(), 57600);
  ASSERT_TRUE(port) << port.error().message();
  pair->master().close();  // the "cable" is pulled
  std::vector<std::uint8_t> buffer(16);
  const auto r = (*port)->read(buffer);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, LinkErrc::closed);
  EXPECT_NE(r.error().message().find(pair->slave_path()), std::string::npos) << r.error().message();
}

TEST(SerialPort, MissingDeviceAndBadBaudAreNamed) {
  const auto missing = open_serial("/dev/does-not-exist", 57600);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message().find("/dev/does-not-exist"), std::string::npos);
  EXPECT_NE(missing.error().message().find("No such file"), std::string::npos) << missing.error().message();
  const auto bad = open_serial("/dev/null", 12345);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, LinkErrc::invalid_argument);
  EXPECT_NE(bad.error().message().find("12345"), std::string::npos);
}

TEST(PtyEndpoint, MakesASymlinkToItsSlaveAndRemovesIt) {
  skytrack::test::TempDir dir;
  const auto link_path = (dir / "gimbal.pty").string();
  {
    auto spec = parse_endpoint("pty:" + link_path);
    ASSERT_TRUE(spec);
    auto ep = open_endpoint(*spec);
    ASSERT_TRUE(ep) << ep.error().message();
    EXPECT_EQ(std::filesystem::read_symlink(link_path).string(), ep->pty_path());
    auto client = open_serial(link_path, 115200);
    ASSERT_TRUE(client) << client.error().message();
    const std::vector<std::uint8_t> hello{0xFD, 0x11, 0x00, 0x0A};
    ASSERT_TRUE(write_all(**client, hello, 5000ms));
    EXPECT_EQ(read_exactly(ep->transport(), hello.size(), 5000ms), hello);
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link_path)));
}

}  // namespace skytrack::link
