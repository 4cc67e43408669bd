#pragma once
// What the ground station's loopback tests share: the scripted payload peer on free UDP ports, the
// skytrack-gcs command line pointed at it, and reading the peer's log of what it received.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"

namespace skytrack::gcs::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in{p};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class PeerHarness {
 public:
  explicit PeerHarness(std::vector<std::string> peer_args = {}) : down_{skytrack::test::free_udp_port()},
                                                                  up_{skytrack::test::free_udp_port()} {
    std::vector<std::string> argv{skytrack::test::program("gcs_payload_peer").string(), "--downlink-port",
                                  std::to_string(down_), "--uplink-port", std::to_string(up_), "--log",
                                  log().string()};
    argv.insert(argv.end(), peer_args.begin(), peer_args.end());
    peer_ = std::make_unique<skytrack::test::Process>("peer", argv, dir_.path());
    for (int i = 0; i < 200 && slurp(log()).find("READY") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds{25});
    }
  }
  [[nodiscard]] std::filesystem::path log() const { return dir_ / "peer.log"; }
  [[nodiscard]] std::string peer_log() const { return slurp(log()); }
  [[nodiscard]] const skytrack::test::TempDir& dir() const { return dir_; }
  // The skytrack-gcs arguments that point it at this peer, with its session in <dir>/session.
  [[nodiscard]] std::vector<std::string> gcs_args() const {
    return {skytrack::test::program("skytrack-gcs").string(), "--config",
            (skytrack::test::source_dir() / "config" / "gcs.yaml").string(), "--downlink",
            "udpin:127.0.0.1:" + std::to_string(down_), "--uplink", "udp:127.0.0.1:" + std::to_string(up_),
            "--session", (dir_ / "session").string()};
  }
  // Polls the peer's log until `needle` appears.
  bool wait_for_log(const std::string& needle, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (peer_log().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds{50});
    }
    return peer_log().find(needle) != std::string::npos;
  }

 private:
  skytrack::test::TempDir dir_{"skytrack-gcs-loopback"};
  std::uint16_t down_, up_;
  std::unique_ptr<skytrack::test::Process> peer_;
};

}  // namespace skytrack::gcs::test
