// skytrack-link as a real process between UDP sockets and ptys on 127.0.0.1. Speed is only ever
// checked as a lower bound (the emulated bit rate); upper bounds depend on the machine's load.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <iostream>
#include <regex>
#include <thread>
#include <utility>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/messages.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/shared/serial.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/counters.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/test/transport_wait.hpp"

using namespace std::chrono_literals;
using skytrack::test::read_exactly;
using skytrack::test::read_some;
using skytrack::test::write_all;
using skytrack::test::link_counter;
using skytrack::test::Process;

namespace skytrack::link {

namespace {

constexpr std::uint32_t kLoopback = 0x7F000001;
constexpr std::uint64_t kSeed = 4242;

std::vector<std::uint8_t> frame(std::uint16_t seq, std::uint8_t payload_len = 36) {
  std::vector<std::uint8_t> f{0xFD, payload_len, 0, 0, static_cast<std::uint8_t>(seq & 0xFF), 1, 100, 0, 0, 0};
  for (int i = 0; i < payload_len; ++i) f.push_back(static_cast<std::uint8_t>(i * 7));
  f[10] = static_cast<std::uint8_t>(seq >> 8);  // keep a 16-bit sequence in the payload
  f[11] = static_cast<std::uint8_t>(seq & 0xFF);
  f.push_back(0x55);
  f.push_back(0xAA);
  return f;
}
std::uint16_t seq_of(const std::vector<std::uint8_t>& f) { return static_cast<std::uint16_t>((f[10] << 8) | f[11]); }

// The emulator between a UDP client (which talks to A) and a UDP server (B), all on free ports.
struct UdpRig {
  skytrack::test::TempDir dir{"skytrack-link-test"};
  std::uint16_t a_port = skytrack::test::free_udp_port();
  std::unique_ptr<UdpTransport> client;  // sends to A
  std::unique_ptr<UdpTransport> server;  // B sends here
  std::unique_ptr<Process> link;

  explicit UdpRig(std::vector<std::string> extra) {
    auto s = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 1 << 20});
    auto c = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, a_port}, 1 << 20});
    EXPECT_TRUE(s && c);
    server = std::move(*s);
    client = std::move(*c);
    std::vector<std::string> argv{skytrack::test::program("skytrack-link").string(),
                                  "-a", "udpin:127.0.0.1:" + std::to_string(a_port),
                                  "-b", "udp:127.0.0.1:" + std::to_string(server->local_address().port),
                                  "--seed", std::to_string(kSeed),
                                  // The fault-model tests push synthetic frames (no valid checksum), which
                                  // the default return path drops as a stranger's (test_link_return_path.cpp).
                                  "--return-path", "any"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    std::cout << "seed=" << kSeed << '\n';
    link = std::make_unique<Process>("skytrack-link", argv, dir.path());
    EXPECT_TRUE(link->wait_for_output("skytrack-link ready", 20s)) << link->stderr_text();
  }
};

// Reads datagrams until `count` came or nothing arrives for `quiet`.
std::vector<std::vector<std::uint8_t>> receive(UdpTransport& t, std::size_t count, std::chrono::milliseconds quiet) {
  std::vector<std::vector<std::uint8_t>> got;
  while (got.size() < count) {
    auto d = read_some(t, quiet);
    if (d.empty()) break;
    got.push_back(std::move(d));
  }
  return got;
}

}  // namespace

TEST(SkytrackLink, RelaysUdpBothWaysWithEveryByteWhenFaultsAreOff) {
  UdpRig rig{{}};
  // In windows of 20, each sent once the previous one arrived: a descheduled emulator must not
  // overflow its socket buffer (that would be the kernel's loss, not the emulator's).
  std::vector<std::vector<std::uint8_t>> got;
  for (std::uint16_t w = 0; w < 200; w += 20) {
    for (std::uint16_t i = w; i < w + 20; ++i) ASSERT_TRUE(rig.client->write(frame(i)));
    const auto part = receive(*rig.server, 20, 5000ms);
    got.insert(got.end(), part.begin(), part.end());
  }
  ASSERT_EQ(got.size(), 200U);
  for (std::uint16_t i = 0; i < 200; ++i) ASSERT_EQ(got[i], frame(i)) << i;

  // The reply goes back to whoever sent to A.
  const auto link_b = rig.server->last_source();
  ASSERT_TRUE(link_b);
  ASSERT_TRUE(rig.server->send_to(frame(999), *link_b));
  EXPECT_EQ(read_some(*rig.client, 5000ms), frame(999));

  rig.link->signal(SIGINT);
  ASSERT_TRUE(rig.link->wait(10s));
  const std::string out = rig.link->stdout_text();
  EXPECT_NE(out.find("skytrack-link seed=4242"), std::string::npos) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "delivered_frames"), 200U) << out;
  EXPECT_EQ(link_counter(out, "b_to_a", "delivered_frames"), 1U) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "dropped"), 0U) << out;
}

TEST(SkytrackLink, NeverDeliversFasterThanTheConfiguredBitRate) {
  UdpRig rig{{"--rate-bps", "57600"}};
  // 60 frames of 48 bytes = 2880 bytes = 28800 bits: at 57600 bit/s at least 0.5 s less one frame.
  const auto start = std::chrono::steady_clock::now();
  for (std::uint16_t i = 0; i < 60; ++i) ASSERT_TRUE(rig.client->write(frame(i)));
  const auto got = receive(*rig.server, 60, 5000ms);
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(got.size(), 60U);
  EXPECT_GE(elapsed_s, (2880.0 - 48.0) * 10.0 / 57600.0);
  for (std::uint16_t i = 0; i < 60; ++i) EXPECT_EQ(seq_of(got[i]), i);
}

TEST(SkytrackLink, AnOutageDropsItsWindowAndTrafficResumesAfter) {
  // The emulator's clock starts just before it prints "ready", which the test sees a little later:
  // the window starts late enough for that delay, and the test sends well past its end.
  UdpRig rig{{"--outage", "1.5:2.3"}};
  std::vector<double> sent_at;
  const auto start = std::chrono::steady_clock::now();
  std::uint16_t n = 0;
  while (std::chrono::steady_clock::now() - start < 3200ms) {
    ASSERT_TRUE(rig.client->write(frame(n++)));
    sent_at.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::this_thread::sleep_for(20ms);
  }
  const auto got = receive(*rig.server, n, 2000ms);
  rig.link->signal(SIGTERM);
  ASSERT_TRUE(rig.link->wait(10s));
  const std::string out = rig.link->stdout_text();

  // Exactly one contiguous run is missing, the rest arrived in order, and the counters agree.
  ASSERT_FALSE(got.empty());
  std::vector<std::uint16_t> seqs;
  for (const auto& g : got) seqs.push_back(seq_of(g));
  std::size_t gap_at = 0;
  int gaps = 0;
  for (std::size_t k = 1; k < seqs.size(); ++k) {
    if (seqs[k] != seqs[k - 1] + 1) {
      ++gaps;
      gap_at = k;
    }
  }
  ASSERT_EQ(gaps, 1) << "frames must be lost only in the outage";
  EXPECT_EQ(seqs.front(), 0);
  EXPECT_EQ(seqs.back(), n - 1);  // resumed and kept going after the window
  const double gap_s = sent_at[seqs[gap_at]] - sent_at[seqs[gap_at - 1]];
  EXPECT_GE(gap_s, 0.8 - 0.05) << "the window is 0.8 s of emulator time";
  EXPECT_GT(link_counter(out, "a_to_b", "dropped_outage"), 0U) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "dropped_outage"), static_cast<std::uint64_t>(n) - got.size()) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "dropped"), link_counter(out, "a_to_b", "dropped_outage")) << out;
}

TEST(SkytrackLink, PrintsItsCountersOnSigusr1) {
  UdpRig rig{{"--loss-pct", "0"}};
  for (std::uint16_t i = 0; i < 10; ++i) ASSERT_TRUE(rig.client->write(frame(i)));
  ASSERT_EQ(receive(*rig.server, 10, 5000ms).size(), 10U);
  rig.link->signal(SIGUSR1);
  ASSERT_TRUE(rig.link->wait_for_output("counters b_to_a:", 10s));
  EXPECT_TRUE(rig.link->running());  // SIGUSR1 does not stop it
  const std::string out = rig.link->stdout_text();
  EXPECT_EQ(link_counter(out, "a_to_b", "frames_in"), 10U) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "delivered_frames"), 10U) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "bytes_in"), 480U) << out;
}

TEST(SkytrackLink, BridgesAPtyToUdpBinaryClean) {
  skytrack::test::TempDir dir{"skytrack-link-pty"};
  const auto pty_link = (dir / "a.pty").string();
  auto server = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 1 << 20});
  ASSERT_TRUE(server);
  Process link{"skytrack-link",
               {skytrack::test::program("skytrack-link").string(), "-a", "pty:" + pty_link, "-b",
                "udp:127.0.0.1:" + std::to_string((*server)->local_address().port), "--framing", "raw"},
               dir.path()};
  ASSERT_TRUE(link.wait_for_output("skytrack-link ready", 20s)) << link.stderr_text();
  EXPECT_NE(link.stdout_text().find(" pty=/dev/pts/"), std::string::npos) << link.stdout_text();
  auto port = open_serial(pty_link, 57600);
  ASSERT_TRUE(port) << port.error().message();

  std::vector<std::uint8_t> data;
  for (int r = 0; r < 16; ++r) {
    for (int b = 0; b < 256; ++b) data.push_back(static_cast<std::uint8_t>(b ^ r));
  }
  ASSERT_TRUE(write_all(**port, data, 10000ms));
  std::vector<std::uint8_t> got;
  while (got.size() < data.size()) {
    const auto d = read_some(**server, 5000ms);
    if (d.empty()) break;
    got.insert(got.end(), d.begin(), d.end());
  }
  EXPECT_EQ(got, data);

  // And back: UDP -> pty.
  ASSERT_TRUE((*server)->last_source());
  for (std::size_t off = 0; off < data.size(); off += 512) {
    ASSERT_TRUE((*server)->send_to(std::span<const std::uint8_t>{data}.subspan(off, 512), *(*server)->last_source()));
  }
  EXPECT_EQ(read_exactly(**port, data.size(), 10000ms), data);
}

TEST(SkytrackLink, KeepsRelayingASerialPortThatWentIdle) {
  // The emulator opens the serial device itself (the aircraft side of a real pass-through); a
  // drained port reads 0 bytes, which must not end the relay.
  skytrack::test::TempDir dir{"skytrack-link-serial"};
  auto device = PtyPair::open();  // the test holds the "cable"'s far end
  ASSERT_TRUE(device) << device.error().message();
  auto server = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 1 << 20});
  ASSERT_TRUE(server);
  Process link{"skytrack-link",
               {skytrack::test::program("skytrack-link").string(), "-a", "serial:" + device->slave_path() + ":57600",
                "-b", "udp:127.0.0.1:" + std::to_string((*server)->local_address().port), "--framing", "raw"},
               dir.path()};
  ASSERT_TRUE(link.wait_for_output("skytrack-link ready", 20s)) << link.stderr_text();
  for (const std::uint8_t burst : {0x11, 0x22}) {
    const std::vector<std::uint8_t> data(64, burst);
    ASSERT_TRUE(write_all(device->master(), data, 5000ms));
    std::vector<std::uint8_t> got;
    while (got.size() < data.size()) {
      const auto d = read_some(**server, 5000ms);
      if (d.empty()) break;
      got.insert(got.end(), d.begin(), d.end());
    }
    EXPECT_EQ(got, data) << "burst " << int{burst} << "\n" << link.stderr_text();
    std::this_thread::sleep_for(200ms);  // the relay drains the port and finds it empty
  }
  EXPECT_FALSE(link.wait(0ms)) << "skytrack-link stopped:\n" << link.stderr_text();
}

TEST(SkytrackLink, RefusesBadFlagsNamingThem) {
  const auto bin = skytrack::test::program("skytrack-link").string();
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases{
      {{"--bogus"}, "--bogus"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--loss-pct", "150"}, "--loss-pct"},
      {{"-a", "tcp:1.2.3.4:5", "-b", "udp:127.0.0.1:9"}, "a: endpoint 'tcp:1.2.3.4:5'"},
      {{"-a", "udpin:127.0.0.1:0"}, "b: missing"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--outage", "5"}, "--outage: '5'"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--rate-bps", "fast"}, "--rate-bps"},
      {{"--config", "/nonexistent.yaml"}, "/nonexistent.yaml"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--return-path", "last"}, "--return-path"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--key", "/nonexistent.key"},
       "key_file /nonexistent.key: key file not found"},
      {{"-a", "udpin:127.0.0.1:0", "-b", "udp:127.0.0.1:9", "--return-path", "any", "--key", "/nonexistent.key"},
       "key_file: is used only with return_path: authenticated"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv{bin};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = skytrack::test::run(argv, 20s);
    EXPECT_EQ(r.exit_code, 2) << c.says << "\n" << r.err;
    EXPECT_NE((r.out + r.err).find(c.says), std::string::npos) << "want '" << c.says << "' in:\n" << r.out << r.err;
  }
  const auto help = skytrack::test::run({bin, "--help"}, 20s);
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--config", "--seed", "--rate-bps", "--loss-pct", "--outage", "--poll-ms", "--dup-pct"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  }
}

TEST(SkytrackLink, ABadConfigFileIsNamedWithItsLine) {
  skytrack::test::TempDir dir;
  const auto file = dir / "link.yaml";
  {
    std::ofstream out{file};
    out << "a: udpin:127.0.0.1:0\nb: udp:127.0.0.1:9\nlink:\n  loss:\n    random_pct: 250\n";
  }
  const auto r = skytrack::test::run({skytrack::test::program("skytrack-link").string(), "--config", file.string()}, 20s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("link.yaml:5: link.loss.random_pct: must be in [0, 100]"), std::string::npos) << r.err;
}

TEST(SkytrackLink, LosesDuplicatesAndReordersWholeFramesOfAByteStream) {
  skytrack::test::TempDir dir{"skytrack-link-frames"};
  const auto pty_link = (dir / "a.pty").string();
  auto server = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 1 << 20});
  ASSERT_TRUE(server);
  std::cout << "seed=" << kSeed << '\n';
  Process link{"skytrack-link",
               {skytrack::test::program("skytrack-link").string(), "-a", "pty:" + pty_link, "-b",
                "udp:127.0.0.1:" + std::to_string((*server)->local_address().port), "--seed", std::to_string(kSeed),
                "--loss-pct", "30", "--dup-pct", "5", "--reorder-pct", "5"},
               dir.path()};
  ASSERT_TRUE(link.wait_for_output("skytrack-link ready", 20s)) << link.stderr_text();
  auto port = open_serial(pty_link, 57600);
  ASSERT_TRUE(port) << port.error().message();

  // 300 distinct frames of varied length, written as one byte stream in odd-sized pieces.
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<std::uint8_t> stream;
  for (std::uint16_t i = 0; i < 300; ++i) {
    frames.push_back(frame(i, static_cast<std::uint8_t>(2 + (i * 13) % 200)));
    stream.insert(stream.end(), frames.back().begin(), frames.back().end());
  }
  for (std::size_t off = 0; off < stream.size(); off += 333) {
    ASSERT_TRUE(write_all(**port, std::span<const std::uint8_t>{stream}.subspan(off, std::min<std::size_t>(333, stream.size() - off)), 10000ms));
  }
  std::vector<std::vector<std::uint8_t>> got;
  while (true) {
    auto d = read_some(**server, 1500ms);
    if (d.empty()) break;
    got.push_back(std::move(d));
  }
  link.signal(SIGTERM);
  ASSERT_TRUE(link.wait(10s));
  const std::string out = link.stdout_text();

  // Each datagram is exactly one whole frame that was sent: loss never cuts a frame.
  std::vector<int> times_seen(300, 0);
  for (const auto& g : got) {
    ASSERT_GE(g.size(), 12U);
    const auto seq = seq_of(g);
    ASSERT_LT(seq, 300);
    EXPECT_EQ(g, frames[seq]);
    ++times_seen[seq];
  }
  const auto in = link_counter(out, "a_to_b", "frames_in");
  EXPECT_EQ(in, 300U) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "delivered_frames"), got.size()) << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "dropped_random_loss") + got.size() - link_counter(out, "a_to_b", "duplicated"), 300U) << out;
  const double lost = static_cast<double>(link_counter(out, "a_to_b", "dropped_random_loss")) / 300.0;
  EXPECT_NEAR(lost, 0.30, 0.10);
  EXPECT_GT(link_counter(out, "a_to_b", "duplicated"), 0U) << out;
  EXPECT_GT(link_counter(out, "a_to_b", "reordered"), 0U) << out;
}

TEST(SkytrackLink, FaultFlagsCanTargetOneDirectionAndCountersCanBePeriodic) {
  skytrack::test::TempDir dir{"skytrack-link-direction"};
  const auto a_port = skytrack::test::free_udp_port();
  const auto b_local = skytrack::test::free_udp_port();  // B sends from this port (udp:HOST:PORT@LPORT)
  auto client = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, UdpAddress{kLoopback, a_port}, 0});
  auto server = UdpTransport::open(UdpOptions{UdpAddress{kLoopback, 0}, std::nullopt, 0});
  ASSERT_TRUE(client && server);
  std::cout << "seed=" << kSeed << '\n';
  Process link{"skytrack-link",
               {skytrack::test::program("skytrack-link").string(), "-a", "udpin:127.0.0.1:" + std::to_string(a_port),
                "-b", "udp:127.0.0.1:" + std::to_string((*server)->local_address().port) + "@" + std::to_string(b_local),
                "--direction", "a_to_b", "--loss-pct", "100", "--stats-interval-s", "0.2", "--seed", std::to_string(kSeed),
                "--return-path", "any"},  // synthetic frames (see UdpRig)
               dir.path()};
  ASSERT_TRUE(link.wait_for_output("skytrack-link ready", 20s)) << link.stderr_text();
  for (std::uint16_t i = 0; i < 5; ++i) ASSERT_TRUE((*client)->write(frame(i)));
  EXPECT_TRUE(read_some(**server, 1000ms).empty());  // a_to_b loses everything
  ASSERT_TRUE((*server)->send_to(frame(77), UdpAddress{kLoopback, b_local}));
  EXPECT_EQ(read_some(**client, 5000ms), frame(77));  // b_to_a is untouched
  ASSERT_TRUE(link.wait_for_output("dropped_random_loss=5", 10s)) << link.stdout_text();
  link.signal(SIGTERM);
  ASSERT_TRUE(link.wait(10s));
  const std::string out = link.stdout_text();
  EXPECT_EQ(link_counter(out, "b_to_a", "delivered_frames"), 1U) << out;
  std::size_t periodic = 0;
  for (auto at = out.find("counters a_to_b:"); at != std::string::npos; at = out.find("counters a_to_b:", at + 1)) ++periodic;
  EXPECT_GE(periodic, 2U) << out;  // at least one periodic print, plus the one at exit
}

// The serial mode: bytes are lost, changed and added inside frames, so what arrives is frames cut in the
// middle and glued to the next one; the project's own MAVLink parser takes the stream apart again and
// finds every frame the link let through untouched, in order, and no other.
TEST(SkytrackLink, SerialModeCutsAndMergesFramesAndTheParserResynchronises) {
  UdpRig rig{{"--framing", "bytes", "--loss-pct", "0.3", "--corrupt-pct", "0.1", "--insert-pct", "0.1",
              "--burst-good-to-bad-pct", "0.05", "--burst-bad-to-good-pct", "10", "--burst-loss-in-bad-pct", "100"}};
  constexpr int kFrames = 400;
  protocol::Encoder enc{1, 100};
  protocol::StreamParser parser;
  std::vector<int> decoded;  // param1 of every COMMAND_LONG the parser found
  const auto take = [&](const std::vector<std::vector<std::uint8_t>>& datagrams) {
    for (const auto& d : datagrams) {
      parser.feed(d, [&](const protocol::Frame& f) {
        if (const auto c = f.as<protocol::msg::CommandLong>()) decoded.push_back(static_cast<int>(c->param1));
      });
    }
  };
  for (int w = 0; w < kFrames; w += 20) {  // windows of 20, as above: no loss in the kernel's buffers
    for (int i = w; i < w + 20; ++i) {
      protocol::msg::CommandLong c{};
      c.command = std::to_underlying(protocol::MavCmd::USER_1);
      c.param1 = static_cast<float>(i);
      ASSERT_TRUE(rig.client->write(enc.encode(c).span()));
    }
    take(receive(*rig.server, 1000, 150ms));
  }
  rig.link->signal(SIGINT);
  ASSERT_TRUE(rig.link->wait(10s));
  const std::string out = rig.link->stdout_text();
  std::cout << out;
  EXPECT_EQ(link_counter(out, "a_to_b", "frames_in"), static_cast<std::uint64_t>(kFrames)) << out;
  const auto damaged = link_counter(out, "a_to_b", "damaged_frames");
  EXPECT_GT(damaged, 20U) << out;
  EXPECT_GT(link_counter(out, "a_to_b", "inserted"), 0U) << out;
  EXPECT_GT(link_counter(out, "a_to_b", "corrupted"), 0U) << out;
  EXPECT_GT(link_counter(out, "a_to_b", "dropped_burst_loss"), 0U) << out;
  // The parser saw the damage (checksums failed on cut and merged frames) and recovered from it.
  EXPECT_GT(parser.stats().bad_crc + parser.stats().garbage_bytes, 0U);
  EXPECT_EQ(decoded.size(), link_counter(out, "a_to_b", "delivered_frames")) << "every untouched frame, no other";
  EXPECT_EQ(decoded.size() + damaged, static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(std::is_sorted(decoded.begin(), decoded.end()));
  EXPECT_EQ(std::adjacent_find(decoded.begin(), decoded.end()), decoded.end()) << "none twice";
}

}  // namespace skytrack::link
