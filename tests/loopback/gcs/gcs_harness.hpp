#pragma once
// What the ground station's loopback tests share: the real skytrack-payload on free UDP ports
// (PayloadHarness), the scripted payload peer for a payload that misbehaves (PeerHarness: drops commands,
// does not sign its downlink; its log says what it received), the skytrack-gcs command line pointed at
// either, and a tmux terminal to run the console in.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"

namespace skytrack::gcs::test {

using skytrack::test::slurp;

// How many received frames a session folder holds (frames/*.jpg).
inline std::size_t jpegs_in(const std::filesystem::path& frames_folder) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(frames_folder, ec)) n += e.path().extension() == ".jpg";
  return n;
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
  // Where the ground station listens for telemetry (what the peer sends to).
  [[nodiscard]] std::uint16_t downlink_port() const { return down_; }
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

// The real skytrack-payload (simulated camera and gimbal) on free UDP ports, signing with a key of its
// own folder, and the skytrack-gcs command line pointed at it with the same key — what the ground
// station's tests run against unless they need a payload that misbehaves (PeerHarness).
//   start_delay: the payload starts that much later (in a thread of the harness), like a late aircraft.
//   deaf_uplink: the ground station's uplink goes to a port nobody reads, so the payload's heartbeats
//                arrive and nothing the ground sends does.
struct PayloadOptions {
  bool start = true;  // false: nothing answers on the ports
  std::chrono::milliseconds start_delay{0};
  bool deaf_uplink = false;
};

class PayloadHarness {
 public:
  explicit PayloadHarness(PayloadOptions o = {}) : options_{std::move(o)}, down_{skytrack::test::free_udp_port()},
                                                   up_{skytrack::test::free_udp_port()} {
    const auto gcs = skytrack::test::program("skytrack-gcs").string();
    const auto kg = skytrack::test::run({gcs, "keygen", "--out", key().string()}, std::chrono::seconds{30});
    EXPECT_EQ(kg.exit_code, 0) << kg.err;
    std::ofstream{dir_ / "payload.yaml"} << "camera: { uri: \"sim:\" }\n"
                                         << "gimbal: { backend: sim }\n"
                                         << "links:\n"
                                         << "  downlink: \"udp:127.0.0.1:" << down_ << "\"\n"
                                         << "  uplink: \"udpin:127.0.0.1:" << up_ << "\"\n"
                                         << "signing: { key_file: \"" << key().string() << "\", state_file: \""
                                         << (dir_ / "payload.signing").string() << "\" }\n"
                                         << "stats: { print_interval_s: 0 }\n";
    if (!options_.start) return;
    if (options_.start_delay.count() == 0) {
      start();
    } else {
      starter_ = std::jthread{[this](std::stop_token stop) {
        const auto at = std::chrono::steady_clock::now() + options_.start_delay;
        while (!stop.stop_requested() && std::chrono::steady_clock::now() < at) {
          std::this_thread::sleep_for(std::chrono::milliseconds{20});
        }
        if (!stop.stop_requested()) start();
      }};
    }
  }
  ~PayloadHarness() {
    starter_ = {};  // joins: no start after this
    const std::scoped_lock lock{mutex_};
    if (payload_ && payload_->running()) payload_->stop();
  }
  PayloadHarness(const PayloadHarness&) = delete;
  PayloadHarness& operator=(const PayloadHarness&) = delete;

  [[nodiscard]] const skytrack::test::TempDir& dir() const { return dir_; }
  [[nodiscard]] std::filesystem::path key() const { return dir_ / "skytrack.key"; }
  // Until the payload has opened its links (it then heartbeats at once): a test whose mission step
  // must fail at a short timeout for another reason than a payload still starting up (a loaded machine
  // takes seconds to make the simulated ground).
  [[nodiscard]] bool wait_until_up(std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (payload_log().find("uplink udp") != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds{50});
    }
    return false;
  }
  // What the payload logged (its events: "event: template accepted", refusals, ...).
  [[nodiscard]] std::string payload_log() const {
    const std::scoped_lock lock{mutex_};
    return payload_ ? payload_->stderr_text() : std::string{};
  }
  [[nodiscard]] std::vector<std::string> gcs_args() const {
    const auto uplink = options_.deaf_uplink ? skytrack::test::free_udp_port() : up_;
    return {skytrack::test::program("skytrack-gcs").string(), "--config",
            (skytrack::test::source_dir() / "config" / "gcs.yaml").string(), "--downlink",
            "udpin:127.0.0.1:" + std::to_string(down_), "--uplink", "udp:127.0.0.1:" + std::to_string(uplink),
            "--key", key().string(), "--session", (dir_ / "session").string()};
  }

 private:
  void start() {
    const std::scoped_lock lock{mutex_};
    payload_ = std::make_unique<skytrack::test::Process>(
        "payload",
        std::vector<std::string>{skytrack::test::program("skytrack-payload").string(), "--config",
                                 (dir_ / "payload.yaml").string()},
        dir_.path());
  }
  skytrack::test::TempDir dir_{"skytrack-gcs-payload"};
  PayloadOptions options_;
  std::uint16_t down_, up_;
  mutable std::mutex mutex_;  // payload_: a delayed start happens on starter_
  std::unique_ptr<skytrack::test::Process> payload_;
  std::jthread starter_;
};

// skytrack-gcs's console without a joystick, pointed at `harness` (a PayloadHarness or a PeerHarness),
// with `options` of the console's own after it.
template <class Harness>
std::vector<std::string> console_argv(const Harness& harness, const std::vector<std::string>& options = {}) {
  auto argv = harness.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick"});
  argv.insert(argv.end(), options.begin(), options.end());
  return argv;
}

// A 100x30 terminal: tmux on a private socket; keys with send-keys, the screen with capture-pane.
class Tmux {
 public:
  explicit Tmux(const std::vector<std::string>& command, std::vector<std::string> env = {})
      : socket_{"skytrack-gcs-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++)} {
    std::vector<std::string> argv{"/usr/bin/tmux", "-L", socket_, "new-session", "-d", "-x", "100", "-y", "30"};
    for (const auto& e : env) {
      argv.push_back("-e");
      argv.push_back(e);
    }
    std::string cmd;
    for (const auto& a : command) cmd += "'" + a + "' ";
    argv.push_back(cmd + "; sleep 30");  // keep the pane (and its last screen) after an exit
    auto r = skytrack::test::run(argv, std::chrono::seconds{20});
    started_ = r.exit_code == 0;
    EXPECT_TRUE(started_) << r.err;
  }
  ~Tmux() { (void)skytrack::test::run({"/usr/bin/tmux", "-L", socket_, "kill-server"}, std::chrono::seconds{20}); }
  Tmux(const Tmux&) = delete;
  Tmux& operator=(const Tmux&) = delete;
  [[nodiscard]] std::string screen() const {
    return skytrack::test::run({"/usr/bin/tmux", "-L", socket_, "capture-pane", "-p", "-t", "0"},
                               std::chrono::seconds{20})
        .out;
  }
  void keys(const std::vector<std::string>& keys) const {
    std::vector<std::string> argv{"/usr/bin/tmux", "-L", socket_, "send-keys", "-t", "0"};
    argv.insert(argv.end(), keys.begin(), keys.end());
    (void)skytrack::test::run(argv, std::chrono::seconds{20});
  }
  bool wait_for(const std::string& needle, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (screen().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds{100});
    }
    return false;
  }
  // Waits until the program in the pane has exited (the pane runs the trailing `sleep`).
  bool wait_exit(std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      const auto r = skytrack::test::run(
          {"/usr/bin/tmux", "-L", socket_, "display-message", "-p", "-t", "0", "#{pane_current_command}"},
          std::chrono::seconds{20});
      if (r.out.rfind("sleep", 0) == 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds{100});
    }
    return false;
  }

 private:
  static inline int counter_ = 0;
  std::string socket_;
  bool started_ = false;
};

}  // namespace skytrack::gcs::test
