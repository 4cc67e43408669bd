// skytrack-mav as its users run it: encode JSON lines to frames, dump them back, from files, tlogs, stdin,
// a UDP port and a pseudo-terminal, and clear errors on bad input.
#include <gtest/gtest.h>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/shared/serial.hpp>
#include <skytrack/test/paths.hpp>
#include <skytrack/test/ports.hpp>
#include <skytrack/test/process.hpp>
#include <skytrack/test/transport_wait.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace skytrack::protocol {
namespace {

using namespace std::chrono_literals;

const std::string lines =
    R"({"name":"HEARTBEAT","header":{"sysid":1,"compid":154,"seq":0},"fields":{"type":26,"autopilot":8,"system_status":4}})"
    "\n"
    R"({"name":"GIMBAL_MANAGER_SET_PITCHYAW","header":{"sysid":255,"compid":190,"seq":7},"fields":{"target_system":1,"target_component":154,"pitch":-0.5,"yaw":null,"yaw_rate":0.25}})"
    "\n"
    R"({"name":"SKYTRACK_TRACK_SELECTION","fields":{"request_id":3,"frame_id":4000000000,"x":10,"y":20,"width":36,"height":22}})"
    "\n"
    R"({"name":"STATUSTEXT","fields":{"severity":6,"text":"hello"}})"
    "\n";

std::string mav() { return test::program("skytrack-mav").string(); }

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in{text};
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream{p, std::ios::binary} << bytes;
}

TEST(SkytrackMav, EncodeThenDumpRoundTrips) {
  const auto enc = test::run({mav(), "encode"}, 30s, lines);
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  const auto frames = decode_frame({reinterpret_cast<const std::uint8_t*>(enc.out.data()), enc.out.size()});
  ASSERT_TRUE(frames.has_value());
  EXPECT_EQ(frames->as<msg::Heartbeat>()->mavlink_version, 3);

  test::TempDir dir;
  write_file(dir / "stream.bin", "garbage" + enc.out);
  const auto dump = test::run({mav(), "dump", (dir / "stream.bin").string()}, 30s);
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  const auto out = split_lines(dump.out);
  ASSERT_EQ(out.size(), 4U) << dump.out;
  EXPECT_NE(out[0].find(R"("name":"HEARTBEAT")"), std::string::npos);
  EXPECT_NE(out[0].find(R"("sysid":1,"compid":154,"seq":0)"), std::string::npos);
  EXPECT_NE(out[1].find(R"("pitch":-0.5,"yaw":null)"), std::string::npos) << out[1];
  EXPECT_NE(out[2].find(R"("frame_id":4000000000)"), std::string::npos) << out[2];
  EXPECT_NE(out[3].find(R"("text":"hello")"), std::string::npos) << out[3];
  EXPECT_NE(dump.err.find("4 frames"), std::string::npos) << dump.err;
  EXPECT_NE(dump.err.find("7 garbage bytes"), std::string::npos) << dump.err;

  const auto again = test::run({mav(), "encode"}, 30s, dump.out);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, enc.out) << "dump | encode must give back the same bytes";
}

TEST(SkytrackMav, SignsWithAKeyFileAndTheFramesVerify) {
  test::TempDir dir;
  const auto key = SigningKey::from_passphrase("tool");
  ASSERT_TRUE(key.save(dir / "k.key").has_value());
  const auto enc = test::run({mav(), "encode", "--key", (dir / "k.key").string(), "--link-id", "5", "--timestamp",
                              "31561920000000"},
                             30s, lines);
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  StreamParser parser;
  std::vector<Frame> frames;
  parser.feed({reinterpret_cast<const std::uint8_t*>(enc.out.data()), enc.out.size()},
              [&](const Frame& f) { frames.push_back(f); });
  ASSERT_EQ(frames.size(), 4U);
  FakeClock clock{WallTime{std::chrono::seconds{1735689600}} - 1h};
  Verifier verifier{key, SigningPolicy::require_signed, clock};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(frames[i].is_signed());
    EXPECT_EQ(frames[i].signature->link_id, 5);
    EXPECT_EQ(frames[i].signature->timestamp, 31561920000000ULL + i);
    EXPECT_TRUE(verifier.check(frames[i]).has_value());
  }
  write_file(dir / "signed.bin", enc.out);
  const auto dump = test::run({mav(), "dump", (dir / "signed.bin").string()}, 30s);
  EXPECT_NE(dump.out.find(R"("signed":true,"link_id":5,"timestamp":31561920000000)"), std::string::npos) << dump.out;
}

TEST(SkytrackMav, TlogRecordsCarryTheirTimeAndNoSignature) {
  test::TempDir dir;
  const auto key = SigningKey::from_passphrase("tool");
  ASSERT_TRUE(key.save(dir / "k.key").has_value());
  const std::string timed =
      R"({"name":"HEARTBEAT","header":{"time_usec":1767225600000000},"fields":{"type":6}})"
      "\n";
  const auto enc = test::run({mav(), "encode", "--tlog", "--key", (dir / "k.key").string()}, 30s, timed);
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  write_file(dir / "s.tlog", enc.out);
  const auto dump = test::run({mav(), "dump", (dir / "s.tlog").string()}, 30s);
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  EXPECT_NE(dump.out.find(R"("signed":false,"time_usec":1767225600000000)"), std::string::npos) << dump.out;
  EXPECT_NE(dump.err.find("1 tlog records"), std::string::npos) << dump.err;
}

TEST(SkytrackMav, ReadsStdin) {
  const auto enc = test::run({mav(), "encode"}, 30s, lines);
  const auto dump = test::run({mav(), "dump", "-"}, 30s, enc.out);
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  EXPECT_EQ(split_lines(dump.out).size(), 4U);
}

TEST(SkytrackMav, ReadsUdpUntilInterrupted) {
  test::TempDir dir;
  const auto port = test::free_udp_port();
  test::Process dump{"dump", {mav(), "dump", "udpin:127.0.0.1:" + std::to_string(port)}, dir.path()};
  const auto enc = test::run({mav(), "encode"}, 30s, lines);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // The dump may not have bound yet: send until the first message shows up.
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    (void)::sendto(fd, enc.out.data(), enc.out.size(), 0, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    seen = dump.wait_for_output("STATUSTEXT", 100ms);
  }
  ::close(fd);
  ASSERT_TRUE(seen) << dump.stderr_text();
  dump.signal(SIGINT);
  const auto code = dump.wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  EXPECT_TRUE(std::regex_search(dump.stderr_text(), std::regex{R"(skytrack-mav: [1-9]\d* frames \()"}))
      << "summary on SIGINT: " << dump.stderr_text();
}

TEST(SkytrackMav, ReadsASerialDevice) {
  auto device = link::PtyPair::open();  // the test holds the far end of the "cable"
  ASSERT_TRUE(device) << device.error().message();
  test::TempDir dir;
  test::Process dump{"dump", {mav(), "dump", device->slave_path(), "--baud", "57600", "--count", "4"}, dir.path()};
  const auto enc = test::run({mav(), "encode"}, 30s, lines);
  ASSERT_TRUE(dump.wait_for_output("reading serial", 20s)) << dump.stderr_text();  // configured raw
  ASSERT_TRUE(test::write_all(device->master(), as_bytes(enc.out), 10s));
  const auto code = dump.wait(20s);
  ASSERT_TRUE(code.has_value()) << dump.stderr_text();
  EXPECT_EQ(*code, 0);
  EXPECT_EQ(split_lines(dump.stdout_text()).size(), 4U) << dump.stderr_text();
}

TEST(SkytrackMav, ReadsASerialEndpointUntilTheDeviceGoesAway) {
  auto device = link::PtyPair::open();
  ASSERT_TRUE(device) << device.error().message();
  test::TempDir dir;
  test::Process dump{"dump", {mav(), "dump", "serial:" + device->slave_path() + ":115200"}, dir.path()};
  const auto enc = test::run({mav(), "encode"}, 30s, lines);
  ASSERT_TRUE(dump.wait_for_output("reading serial", 20s)) << dump.stderr_text();
  ASSERT_TRUE(test::write_all(device->master(), as_bytes(enc.out), 10s));
  ASSERT_TRUE(dump.wait_for_output("STATUSTEXT", 20s)) << dump.stderr_text();
  device->master().close();  // unplugged: an error naming the device, not an endless idle
  const auto code = dump.wait(20s);
  ASSERT_TRUE(code.has_value()) << dump.stderr_text();
  EXPECT_EQ(*code, 1);
  EXPECT_EQ(split_lines(dump.stdout_text()).size(), 4U) << dump.stderr_text();
  EXPECT_NE(dump.stderr_text().find(device->slave_path() + " 115200: end of file: closed"), std::string::npos)
      << dump.stderr_text();
}

TEST(SkytrackMav, BadInputNamesTheLine) {
  const auto r1 = test::run({mav(), "encode"}, 30s, lines + "{\"name\":\"HEARTBEAT\",\"fields\":{\"typo\":1}}\n");
  EXPECT_NE(r1.exit_code, 0);
  EXPECT_NE(r1.err.find("line 5: HEARTBEAT has no field typo"), std::string::npos) << r1.err;
  const auto r2 = test::run({mav(), "encode"}, 30s, "{not json\n");
  EXPECT_NE(r2.err.find("line 1: not valid JSON"), std::string::npos) << r2.err;
  const auto r3 = test::run({mav(), "encode"}, 30s, "{\"name\":\"NO_SUCH\"}\n");
  EXPECT_NE(r3.err.find("line 1: unknown message NO_SUCH"), std::string::npos) << r3.err;
  const auto r4 = test::run({mav(), "encode"}, 30s, "{\"name\":\"HEARTBEAT\",\"fields\":{\"type\":300}}\n");
  EXPECT_NE(r4.err.find("HEARTBEAT.type value out of range"), std::string::npos) << r4.err;
  const auto r5 = test::run({mav(), "dump", "/nonexistent/file.bin"}, 30s);
  EXPECT_NE(r5.exit_code, 0);
  EXPECT_NE(r5.err.find("cannot open"), std::string::npos) << r5.err;
  const auto r6 = test::run({mav(), "encode", "--key", "/nonexistent/k"}, 30s, lines);
  EXPECT_NE(r6.exit_code, 0);
  EXPECT_NE(r6.err.find("key file not found"), std::string::npos) << r6.err;
}

}  // namespace
}  // namespace skytrack::protocol
