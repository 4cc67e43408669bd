#include <gtest/gtest.h>

#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/transport_wait.hpp"

using namespace std::chrono_literals;
using skytrack::test::read_some;

namespace skytrack::link {

namespace {
constexpr std::uint32_t kLoopback = 0x7F000001;

std::unique_ptr<UdpTransport> open_udp(UdpOptions options) {
  auto t = UdpTransport::open(options);
  EXPECT_TRUE(t) << t.error().message();
  return t ? std::move(*t) : nullptr;
}
}  // namespace

TEST(UdpTransport, SendsToAFixedRemoteAndTheListenerRepliesToTheSenderItAdopted) {
  const auto listen_port = skytrack::test::free_udp_port();
  auto listener = open_udp(UdpOptions{UdpAddress{kLoopback, listen_port}, std::nullopt, 0});
  auto sender = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, listen_port}, 0});
  ASSERT_TRUE(listener && sender);

  const std::vector<std::uint8_t> ping{0xFD, 0x00, 0x01, 0xFF};
  ASSERT_TRUE(sender->write(ping));
  EXPECT_EQ(read_some(*listener, 5000ms), ping);
  ASSERT_TRUE(listener->last_source());
  EXPECT_EQ(listener->last_source()->port, sender->local_address().port);
  EXPECT_FALSE(listener->source_is_peer());  // heard, not adopted
  ASSERT_TRUE(listener->adopt_source());
  EXPECT_TRUE(listener->source_is_peer());

  const std::vector<std::uint8_t> pong{1, 2, 3};
  ASSERT_TRUE(listener->write(pong));
  EXPECT_EQ(read_some(*sender, 5000ms), pong);
}

// Issue 11: one datagram from anyone used to redirect every answer. Now only adopt_source() moves them.
TEST(UdpTransport, AStrangersDatagramDoesNotChangeWhereAnswersGo) {
  const auto listen_port = skytrack::test::free_udp_port();
  auto listener = open_udp(UdpOptions{UdpAddress{kLoopback, listen_port}, std::nullopt, 0});
  auto peer = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, listen_port}, 0});
  auto stranger = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, listen_port}, 0});
  ASSERT_TRUE(listener && peer && stranger);
  ASSERT_TRUE(peer->write(std::vector<std::uint8_t>{1}));
  EXPECT_FALSE(read_some(*listener, 5000ms).empty());
  ASSERT_TRUE(listener->adopt_source());
  ASSERT_TRUE(stranger->write(std::vector<std::uint8_t>{2}));
  EXPECT_FALSE(read_some(*listener, 5000ms).empty());
  EXPECT_EQ(listener->last_source()->port, stranger->local_address().port);
  EXPECT_FALSE(listener->source_is_peer());

  ASSERT_TRUE(listener->write(std::vector<std::uint8_t>{3}));
  EXPECT_EQ(read_some(*peer, 5000ms), std::vector<std::uint8_t>{3});
  EXPECT_TRUE(read_some(*stranger, 300ms).empty());
  EXPECT_EQ(listener->peer_changes(), 1U);
}

TEST(UdpTransport, AFixedRemoteStaysFixedWhateverArrives) {
  const auto listen_port = skytrack::test::free_udp_port();
  auto remote = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 0});
  ASSERT_TRUE(remote);
  auto fixed = open_udp(UdpOptions{UdpAddress{kLoopback, listen_port}, remote->local_address(), 0});
  auto stranger = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, listen_port}, 0});
  ASSERT_TRUE(fixed && stranger);
  ASSERT_TRUE(stranger->write(std::vector<std::uint8_t>{2}));
  EXPECT_FALSE(read_some(*fixed, 5000ms).empty());
  EXPECT_FALSE(fixed->source_is_peer());
  EXPECT_FALSE(fixed->adopt_source());
  ASSERT_TRUE(fixed->write(std::vector<std::uint8_t>{3}));
  EXPECT_EQ(read_some(*remote, 5000ms), std::vector<std::uint8_t>{3});
  EXPECT_TRUE(read_some(*stranger, 300ms).empty());
}

TEST(UdpTransport, AListenerWithNoSenderYetSaysNoPeer) {
  auto listener = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 0});
  ASSERT_TRUE(listener);
  const std::vector<std::uint8_t> data{1};
  const auto r = listener->write(data);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, LinkErrc::no_peer);
}

TEST(UdpTransport, ReadReturnsZeroWhenNothingIsWaiting) {
  auto listener = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 0});
  ASSERT_TRUE(listener);
  std::vector<std::uint8_t> buffer(100);
  const auto r = listener->read(buffer);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, 0U);
}

TEST(UdpTransport, BindingAPortInUseNamesAddressAndErrno) {
  auto first = open_udp(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 0});
  ASSERT_TRUE(first);
  auto second = UdpTransport::open(UdpOptions{first->local_address(), std::nullopt, 0});
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().code, LinkErrc::configure_failed);
  EXPECT_NE(second.error().message().find(first->local_address().to_string()), std::string::npos);
  EXPECT_NE(second.error().message().find("in use"), std::string::npos) << second.error().message();
}

TEST(UdpTransport, EndpointStringsOpenBothRoles) {
  const auto port = skytrack::test::free_udp_port();
  auto in_spec = parse_endpoint("udpin:127.0.0.1:" + std::to_string(port));
  auto out_spec = parse_endpoint("udp:localhost:" + std::to_string(port));
  ASSERT_TRUE(in_spec && out_spec);
  auto in = open_endpoint(*in_spec);
  auto out = open_endpoint(*out_spec);
  ASSERT_TRUE(in) << in.error().message();
  ASSERT_TRUE(out) << out.error().message();
  const std::vector<std::uint8_t> data(1200, 0xA5);
  ASSERT_TRUE(out->transport().write(data));
  EXPECT_EQ(read_some(in->transport(), 5000ms), data);
  EXPECT_TRUE(in->transport().is_datagram());
}

TEST(UdpTransport, AnUnknownHostIsAResolveError) {
  auto spec = parse_endpoint("udp:no-such-host.invalid:5");
  ASSERT_TRUE(spec);
  auto ep = open_endpoint(*spec);
  ASSERT_FALSE(ep);
  EXPECT_EQ(ep.error().code, LinkErrc::resolve_failed);
  EXPECT_NE(ep.error().message().find("no-such-host.invalid"), std::string::npos);
}

}  // namespace skytrack::link
