// The real ground station (skytrack-gcs run MISSION.yaml, a process) against the real payload through
// skytrack-link, for issue 11:
//  - item 2: two ground-station processes in a row each upload a different template, and the payload
//    applies both (a second process counting transfer ids from the same start got the first one's
//    COMPLETE and nothing was applied);
//  - item 1: while a stranger floods the pass-through port and the payload's own uplink port with
//    garbage and unsigned frames at 50 datagrams/s each, a mission with a template upload and commands
//    passes every step within 1.5x its time on the clean link (measured first, in the same test), and
//    the stranger receives nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <random>
#include <regex>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/shared/udp.hpp"
#include "system.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

struct Step {
  std::string what;
  bool ok = false;
  double seconds = 0;
};

struct MissionRun {
  RunResult result;
  std::vector<Step> steps;
};

// One `skytrack-gcs run` process with the System's key and links; its steps as it printed them.
MissionRun run_mission(System& sys, const std::string& name, const std::string& steps_yaml) {
  const auto mission = sys.dir() / (name + ".yaml");
  std::ofstream{mission} << "name: " << name << "\nsteps:\n" << steps_yaml;
  MissionRun r;
  r.result = run({program("skytrack-gcs").string(), "--config", (source_dir() / "config" / "gcs.yaml").string(),
                  "--downlink", "udpin:127.0.0.1:" + std::to_string(sys.ground_down_port()), "--uplink",
                  "udp:127.0.0.1:" + std::to_string(sys.ground_up_target()), "--key", sys.key_path().string(),
                  "--session", (sys.dir() / ("session-" + name)).string(), "run", mission.string()},
                 120s);
  std::cout << r.result.out;
  const std::regex line{R"(\[\d+/\d+\] (.*): (ok|FAILED) \(([0-9.]+) s\))"};
  for (auto it = std::sregex_iterator(r.result.out.begin(), r.result.out.end(), line); it != std::sregex_iterator();
       ++it) {
    r.steps.push_back({(*it)[1].str(), (*it)[2].str() == "ok", std::stod((*it)[3].str())});
  }
  return r;
}

// A stranger on 127.0.0.1: sends garbage and unsigned frames (claiming to be the ground station) to each
// port at `per_second` datagrams/s, and counts every byte anyone sends back to it.
class Flood {
 public:
  Flood(const std::vector<std::uint16_t>& ports, double per_second, std::uint32_t seed) {
    for (const auto port : ports) {
      link::UdpOptions o;
      o.bind = *link::resolve_ipv4("127.0.0.1", 0);
      o.remote = *link::resolve_ipv4("127.0.0.1", port);
      sockets_.push_back(std::move(*link::UdpTransport::open(o)));
    }
    std::cout << "flood seed=" << seed << "\n";
    thread_ = std::jthread{[this, per_second, seed](std::stop_token stop) { run(stop, per_second, seed); }};
  }
  ~Flood() { stop(); }
  void stop() {
    if (thread_.joinable()) {
      thread_.request_stop();
      thread_.join();
    }
  }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t received_bytes() const { return received_; }

 private:
  void run(const std::stop_token& stop, double per_second, std::uint32_t seed) {
    std::mt19937 rng{seed};
    protocol::Encoder spoof{255, 190};  // the ground station's ids, unsigned
    const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>{1.0 / per_second});
    auto next = std::chrono::steady_clock::now();
    for (std::uint64_t n = 0; !stop.stop_requested(); ++n) {
      for (auto& s : sockets_) {
        const auto d = n % 2 == 0 ? garbage(rng) : frame(spoof, n / 2, rng);
        if (s->write(d)) ++sent_;
        std::array<std::uint8_t, 2048> buf{};
        for (auto got = s->read(buf); got && *got > 0; got = s->read(buf)) received_ += *got;
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  static std::vector<std::uint8_t> garbage(std::mt19937& rng) {
    std::vector<std::uint8_t> g(20 + rng() % 250);
    for (auto& b : g) b = static_cast<std::uint8_t>(rng());
    if (rng() % 2) g[0] = protocol::magic_v2;
    return g;
  }
  // What an attacker would like the payload to do: stop, turn, detune, take its template, think it has a GCS.
  static std::vector<std::uint8_t> frame(protocol::Encoder& e, std::uint64_t i, std::mt19937& rng) {
    protocol::EncodedFrame f;
    switch (i % 5) {
      case 0: {
        msg::CommandLong c{};
        c.target_system = 1;
        c.target_component = 100;
        c.command = static_cast<std::uint16_t>(protocol::MavCmd::CAMERA_STOP_TRACKING);
        f = e.encode(c);
        break;
      }
      case 1: {
        msg::GimbalManagerSetManualControl m{};
        m.target_system = 1;
        m.yaw_rate = 1.0F;
        f = e.encode(m);
        break;
      }
      case 2: {
        msg::ParamSet p{};
        p.target_system = 1;
        p.target_component = 100;
        protocol::wire::set_text(p.param_id, "GMB_KP");
        f = e.encode(p);
        break;
      }
      case 3: {
        msg::SkytrackTemplateBegin b{};
        b.target_system = 1;
        b.target_component = 100;
        b.transfer_id = static_cast<std::uint16_t>(rng());
        b.width = b.height = 16;
        b.byte_count = 256;
        b.chunk_size = 200;
        b.chunk_count = 2;
        f = e.encode(b);
        break;
      }
      default: {
        msg::Heartbeat hb{};
        hb.type = static_cast<std::uint8_t>(protocol::MavType::GCS);
        f = e.encode(hb);
      }
    }
    return {f.bytes.begin(), f.bytes.begin() + static_cast<std::ptrdiff_t>(f.size)};
  }

  std::vector<std::unique_ptr<link::UdpTransport>> sockets_;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> received_{0};
  std::jthread thread_;
};

std::string car_template() { return (source_dir() / "config" / "missions" / "templates" / "car.pgm").string(); }

}  // namespace

TEST(GroundStationProcess, TwoProcessesInARowEachHaveTheirOwnTemplateApplied) {
  SystemOptions o;
  o.seed = 1121;
  o.uplink_flags = {"--rate-bps", "57600"};
  System sys{o};
  // The second template: the middle of the car, so it tracks the same target at another size.
  const cv::Mat car = cv::imread(car_template(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(car.empty());
  const auto middle = (sys.dir() / "car-middle.png").string();
  ASSERT_TRUE(cv::imwrite(middle, car(cv::Rect{4, 3, 28, 16})));
  const auto mission = [](const std::string& path) {
    return "  - wait_for_payload: {timeout_s: 30}\n  - upload_template: {path: " + path + ", timeout_s: 30}\n"
           "  - wait_for_state: {state: TRACKING, timeout_s: 30}\n  - stop_tracking\n"
           "  - wait_for_state: {state: IDLE, timeout_s: 10}\n";
  };
  const auto first = run_mission(sys, "first", mission(car_template()));
  ASSERT_EQ(first.result.exit_code, 0) << first.result.err;
  const auto second = run_mission(sys, "second", mission(middle));
  EXPECT_EQ(second.result.exit_code, 0) << "the second station's template was not applied:\n" << second.result.err;
  sys.payload().signal(SIGINT);
  ASSERT_TRUE(sys.payload().wait(15s));
  const auto log = sys.payload().stderr_text();
  EXPECT_NE(log.find("36x22 (upload)"), std::string::npos) << log;
  EXPECT_NE(log.find("28x16 (upload)"), std::string::npos) << "the payload never took the second template:\n" << log;
}

TEST(GroundStationProcess, AFloodOfGarbageAndUnsignedFramesTakesNoAnswerAndSlowsNoStep) {
  SystemOptions o;
  o.seed = 1111;
  // Latency makes each step a round trip or more, so step times are the link's rather than scheduling
  // noise; heartbeats at 10 Hz make finding the payload a round trip too.
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "100"};
  o.link_verifies = true;
  o.extra_yaml = "telemetry: { heartbeat_hz: 10 }\n";
  System sys{o};
  const std::string steps = "  - wait_for_payload: {timeout_s: 20}\n"
                            "  - upload_template: {path: " + car_template() + ", timeout_s: 20}\n"
                            "  - stop_tracking: {timeout_s: 8}\n"
                            "  - point_gimbal: {pitch_deg: -20, yaw_deg: 5, timeout_s: 8}\n"
                            "  - set_param: {name: GMB_KP, value: 3.5, timeout_s: 8}\n"
                            "  - start_tracking: {rectangle: [0.4, 0.4, 0.6, 0.6], timeout_s: 8}\n"
                            "  - stop_tracking: {timeout_s: 8}\n";
  // The payload's start-up is not a step's time: a first station only waits for it.
  ASSERT_EQ(run_mission(sys, "warm-up", "  - wait_for_payload: {timeout_s: 30}\n").result.exit_code, 0);
  const auto clean = run_mission(sys, "clean", steps);
  ASSERT_EQ(clean.result.exit_code, 0) << clean.result.err;
  ASSERT_EQ(clean.steps.size(), 7U);

  Flood flood{{sys.ground_up_target(), sys.payload_uplink_port()}, 50.0, 1111};
  std::this_thread::sleep_for(1s);  // the flood is on before the ground station starts
  const auto attacked = run_mission(sys, "attacked", steps);
  flood.stop();
  ASSERT_EQ(attacked.result.exit_code, 0) << attacked.result.err;
  ASSERT_EQ(attacked.steps.size(), clean.steps.size());
  for (std::size_t i = 0; i < clean.steps.size(); ++i) {
    std::cout << "step " << i + 1 << " " << clean.steps[i].what << ": clean " << clean.steps[i].seconds
              << " s, attacked " << attacked.steps[i].seconds << " s (x"
              << attacked.steps[i].seconds / clean.steps[i].seconds << ")\n";
    EXPECT_LE(attacked.steps[i].seconds, 1.5 * clean.steps[i].seconds) << clean.steps[i].what;
  }
  std::cout << "flood: " << flood.sent() << " datagrams sent, " << flood.received_bytes() << " bytes received\n";
  EXPECT_GT(flood.sent(), 200U);
  EXPECT_EQ(flood.received_bytes(), 0U) << "answers went to the stranger";

  sys.payload().signal(SIGINT);
  ASSERT_TRUE(sys.payload().wait(15s));
  const auto log = sys.payload().stderr_text();
  const std::regex strangers{R"(uplink: [^;]* (\d+) datagrams from strangers)"};
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, strangers)) << log;
  std::cout << "payload: " << m[1] << " uplink datagrams from strangers\n";
  EXPECT_GT(std::stoul(m[1]), 100U);  // the direct half of the flood, counted and ignored
}
