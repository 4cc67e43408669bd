#include <gtest/gtest.h>

#include "skytrack/shared/endpoint.hpp"

using skytrack::link::EndpointKind;
using skytrack::link::parse_endpoint;

TEST(Endpoint, UdpNamesHostAndPort) {
  const auto e = parse_endpoint("udp:127.0.0.1:14550");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ(e->kind, EndpointKind::udp);
  EXPECT_EQ(e->host, "127.0.0.1");
  EXPECT_EQ(e->port, 14550);
  EXPECT_EQ(e->local_port, 0);
  EXPECT_EQ(e->to_string(), "udp:127.0.0.1:14550");
}

TEST(Endpoint, UdpTakesALocalPort) {
  const auto e = parse_endpoint("udp:localhost:14550@14551");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ(e->host, "localhost");
  EXPECT_EQ(e->local_port, 14551);
  EXPECT_EQ(e->to_string(), "udp:localhost:14550@14551");
}

TEST(Endpoint, UdpinListensAndAcceptsPortZero) {
  const auto e = parse_endpoint("udpin:0.0.0.0:0");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ(e->kind, EndpointKind::udpin);
  EXPECT_EQ(e->port, 0);
}

TEST(Endpoint, SerialWithAndWithoutBaud) {
  const auto with = parse_endpoint("serial:/dev/ttyUSB0:115200");
  ASSERT_TRUE(with) << with.error().message;
  EXPECT_EQ(with->path, "/dev/ttyUSB0");
  EXPECT_EQ(with->baud, 115200U);
  const auto without = parse_endpoint("serial:/dev/ttyS1");
  ASSERT_TRUE(without) << without.error().message;
  EXPECT_EQ(without->path, "/dev/ttyS1");
  EXPECT_EQ(without->baud, 57600U);
}

TEST(Endpoint, PtyWithOptionalLink) {
  const auto bare = parse_endpoint("pty:");
  ASSERT_TRUE(bare);
  EXPECT_EQ(bare->kind, EndpointKind::pty);
  EXPECT_TRUE(bare->path.empty());
  const auto linked = parse_endpoint("pty:/tmp/gimbal");
  ASSERT_TRUE(linked);
  EXPECT_EQ(linked->path, "/tmp/gimbal");
}

struct BadEndpoint {
  const char* text;
  const char* says;
};

class EndpointErrors : public ::testing::TestWithParam<BadEndpoint> {};

TEST_P(EndpointErrors, NameWhatIsWrong) {
  const auto e = parse_endpoint(GetParam().text);
  ASSERT_FALSE(e) << GetParam().text;
  EXPECT_NE(e.error().message.find(GetParam().says), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find(GetParam().text), std::string::npos) << e.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Endpoint, EndpointErrors,
    ::testing::Values(BadEndpoint{"udp:127.0.0.1", "missing ':PORT'"}, BadEndpoint{"udp:127.0.0.1:0", "port '0'"},
                      BadEndpoint{"udp:127.0.0.1:70000", "port '70000'"}, BadEndpoint{"udp::14550", "empty host"},
                      BadEndpoint{"udp:1.2.3.4:x", "port 'x'"}, BadEndpoint{"udp:h:1@0", "local port '0'"},
                      BadEndpoint{"udpin:0.0.0.0:-1", "port '-1'"}, BadEndpoint{"serial:/dev/ttyS0:12345", "baud rate 12345"},
                      BadEndpoint{"serial:/dev/ttyS0:fast", "baud rate 'fast'"}, BadEndpoint{"serial:", "empty device path"},
                      BadEndpoint{"tcp:1.2.3.4:5", "unknown kind 'tcp'"}, BadEndpoint{"/dev/ttyUSB0", "no kind"}));
